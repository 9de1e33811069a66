// The revolving-wing model (paper eq. (3), DESIGN.md section 2). Reference values are
// analytic: the tip speed omega L of a rigid rotation, the pitch geometry L sin(alpha_r), the
// half-period phase of the second wing, and the invariants of a rigid motion.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "winglbm/ib/lagrangian_points.hpp"
#include "winglbm/kinematics/revolving.hpp"
#include "winglbm/kinematics/rotations.hpp"

using namespace winglbm::kinematics;
using winglbm::ib::LagrangianPoints;
using winglbm::ib::make_wing_body_points;

namespace {

constexpr double T = 1000.0;
constexpr double L = 20.0;
const BodyState kCentre{Vec3(120.0, 72.5, 120.0), Vec3::Zero()};

Vec3 position(const Kinematics& k, int wing, double xi, double eta, double t) {
  return k.wing_pose(wing, t).position(Vec3(xi, 0, eta), kCentre);
}
Vec3 velocity(const Kinematics& k, int wing, double xi, double eta, double t) {
  return k.wing_pose(wing, t).velocity(Vec3(xi, 0, eta), kCentre);
}

}  // namespace

TEST(RevolvingKinematics, TipSpeedIsOmegaL) {
  // The mid-chord tip (xi, eta) = (0, L) is on the pitch axis, at radius L: speed omega L,
  // omega = 2 pi / T, the paper's U_tip,r (and DESIGN's U_ref = 2 pi L / T).
  const RevolvingKinematics k(RevolvingParams{45, T});
  EXPECT_DOUBLE_EQ(k.omega(), 2 * kPi / T);
  for (int wing : {0, 1})
    for (double t : {0.0, 0.5, 137.25, 500.0, 999.5}) {
      EXPECT_NEAR(velocity(k, wing, 0, L, t).norm(), 2 * kPi * L / T, 1e-15);
      EXPECT_NEAR(velocity(k, wing, 0, L, t).y(), 0.0, 1e-16);
    }
}

TEST(RevolvingKinematics, StartsOnPlusZMovingForwardAboutPlusY) {
  // Convention chosen here (the paper fixes no sense): wing 0 spans +z at t = 0 and moves
  // toward +x, its leading edge first, i.e. angular velocity +omega e_y.
  const RevolvingKinematics k(RevolvingParams{30, T});
  EXPECT_LT((position(k, 0, 0, L, 0) - kCentre.centre - Vec3(0, 0, L)).norm(), 1e-12);
  const Vec3 u = velocity(k, 0, 0, L, 0);
  EXPECT_NEAR(u.x(), 2 * kPi * L / T, 1e-15);
  // u = omega e_y x r for every point: a rigid rotation about the vertical rod.
  for (double t : {0.0, 200.5, 613.0})
    for (double xi : {-L / 2, 0.1, L / 2})
      for (double eta : {0.0, 7.0, L}) {
        const Vec3 r = position(k, 0, xi, eta, t) - kCentre.centre;
        const Vec3 expect = (k.omega() * Vec3::UnitY()).cross(r);
        EXPECT_LT((velocity(k, 0, xi, eta, t) - expect).norm(), 1e-15);
      }
}

TEST(RevolvingKinematics, LeadingEdgeIsHigherByLSinAlpha) {
  // Pitch about the mid-chord line: y(LE) - y(TE) = L sin(alpha_r) > 0 for alpha_r > 0, and
  // the leading edge faces the motion.
  for (double alpha : {10.0, 45.0, 80.0}) {
    const RevolvingKinematics k(RevolvingParams{alpha, T});
    for (int wing : {0, 1})
      for (double t : {0.0, 111.5, 420.0, 875.25})
        for (double eta : {0.5, 10.0, L}) {
          const Vec3 le = position(k, wing, L / 2, eta, t), te = position(k, wing, -L / 2, eta, t);
          EXPECT_NEAR(le.y() - te.y(), L * std::sin(alpha * kPi / 180), 1e-12);
          EXPECT_GT((le - te).dot(velocity(k, wing, 0, eta, t)), 0.0);
          // The mid-chord line stays in the plane of revolution.
          EXPECT_NEAR(position(k, wing, 0, eta, t).y(), kCentre.centre.y(), 1e-12);
        }
  }
}

TEST(RevolvingKinematics, SecondWingIsHalfARevolutionAhead) {
  const RevolvingKinematics k(RevolvingParams{45, T});
  for (double t : {0.0, 33.3, 700.5}) {
    const Pose p1 = k.wing_pose(1, t), p0 = k.wing_pose(0, t + T / 2);
    EXPECT_LT((p1.A - p0.A).norm(), 1e-14);
    EXPECT_LT((p1.A_dot - p0.A_dot).norm(), 1e-16);
    EXPECT_LT((k.wing_pose(0, t + T).A - k.wing_pose(0, t).A).norm(), 1e-13);  // periodic
  }
}

TEST(RevolvingKinematics, VelocityIsTheTimeDerivativeOfPosition) {
  const RevolvingKinematics k(RevolvingParams{45, T});
  const Vec3 c0(100, 60, 110), V(0.005, 0.0, -0.001);
  auto body = [&](double t) { return BodyState{c0 + V * t, V}; };
  const double h = 1e-2;
  LagrangianPoints a = make_wing_body_points(k, L, 1.0, true, 0.0, body(0));
  LagrangianPoints b = a, c = a;
  for (double t : {0.0, 0.5, 99.75, 500.0, 871.5}) {
    a.update(k, t, body(t));
    b.update(k, t + h, body(t + h));
    c.update(k, t - h, body(t - h));
    const Eigen::Matrix3Xd fd = (b.X - c.X) / (2 * h);
    const double scale = a.U.colwise().norm().maxCoeff();
    EXPECT_LT((fd - a.U).colwise().norm().maxCoeff(), 1e-8 * scale) << "t=" << t;
  }
}

TEST(RevolvingKinematics, WingsAreRigidAndTheRodIsVertical) {
  const RevolvingKinematics k(RevolvingParams{60, T});
  LagrangianPoints pts = make_wing_body_points(k, L, 1.0, true, 0.0, kCentre);
  ASSERT_EQ(pts.count(Part::rod), 20);
  for (double t : {0.0, 250.5, 901.0}) {
    pts.update(k, t, kCentre);
    for (Eigen::Index i = 0; i < pts.size(); i += 5)
      for (Eigen::Index j = i + 1; j < pts.size(); j += 11) {
        if (pts.part[i] != pts.part[j]) continue;
        const double d0 = (pts.local.col(i) - pts.local.col(j)).norm();
        EXPECT_NEAR((pts.X.col(i) - pts.X.col(j)).norm(), d0, 1e-12 * L);
      }
    for (Eigen::Index i = 0; i < pts.size(); ++i)
      if (pts.part[i] == Part::rod) {
        EXPECT_NEAR(pts.X(0, i), kCentre.centre.x(), 1e-12);
        EXPECT_NEAR(pts.X(2, i), kCentre.centre.z(), 1e-12);
      }
  }
}

TEST(RevolvingKinematics, RefusesABadPeriod) {
  EXPECT_THROW(RevolvingKinematics(RevolvingParams{45, -1.0}), std::invalid_argument);
  EXPECT_THROW(RevolvingKinematics(RevolvingParams{45, T}).wing_pose(-1, 0.0), std::out_of_range);
}
