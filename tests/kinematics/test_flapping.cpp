// The butterfly-like flapping model (paper eqs. (1)-(2), DESIGN.md section 2). Reference
// values are analytic: eqs. (1)-(2) and their derivatives evaluated by hand at the quarter
// periods, the paper's description of the motion (section 2.1.2, figure 1c), and the
// geometric invariants of a rigid, mirror-symmetric motion.
#include <gtest/gtest.h>

#include <cmath>

#include "winglbm/ib/lagrangian_points.hpp"
#include "winglbm/kinematics/flapping.hpp"
#include "winglbm/kinematics/rotations.hpp"

using namespace winglbm::kinematics;
using winglbm::ib::LagrangianPoints;
using winglbm::ib::make_wing_body_points;

namespace {

constexpr double T = 1000.0;
constexpr double L = 20.0;

FlappingKinematics paper_motion() { return FlappingKinematics(FlappingParams{90, 45, 90, T}); }

const BodyState kCentre{Vec3(120.0, 72.5, 120.0), Vec3::Zero()};

// The wing point (xi, 0, eta) of wing k: position and velocity.
Vec3 position(const Kinematics& k, int wing, double xi, double eta, double t,
              const BodyState& b = kCentre) {
  return k.wing_pose(wing, t).position(Vec3(xi, 0, eta), b);
}
Vec3 velocity(const Kinematics& k, int wing, double xi, double eta, double t,
              const BodyState& b = kCentre) {
  return k.wing_pose(wing, t).velocity(Vec3(xi, 0, eta), b);
}

}  // namespace

TEST(FlappingKinematics, RotationSensesAreDesigns) {
  // R_x takes the span (+z) upward, R_z takes the leading edge (+x) upward.
  EXPECT_GT((rot_x(0.3) * Vec3::UnitZ()).y(), 0.0);
  EXPECT_GT((rot_z(0.3) * Vec3::UnitX()).y(), 0.0);
  EXPECT_NEAR((rot_x(0.3) * Vec3::UnitZ() - Vec3(0, std::sin(0.3), std::cos(0.3))).norm(), 0,
              1e-15);
  // The derivative matrices are d/dangle (central difference, O(h^2) ~ 1e-12).
  const double h = 1e-6, a = 0.7;
  EXPECT_LT((rot_x_derivative(a) - (rot_x(a + h) - rot_x(a - h)) / (2 * h)).norm(), 1e-9);
  EXPECT_LT((rot_z_derivative(a) - (rot_z(a + h) - rot_z(a - h)) / (2 * h)).norm(), 1e-9);
  EXPECT_LT((rot_y_derivative(a) - (rot_y(a + h) - rot_y(a - h)) / (2 * h)).norm(), 1e-9);
}

TEST(FlappingKinematics, AnglesFollowEquationsOneAndTwo) {
  const auto k = paper_motion();
  const double deg = kPi / 180.0, w = 2 * kPi / T;
  // gamma = 90 deg: alpha_f = 45 deg (1 - sin(2 pi t / T)), theta_f = 45 deg cos(2 pi t / T).
  EXPECT_NEAR(k.alpha_f(0), 45 * deg, 1e-15);
  EXPECT_NEAR(k.alpha_f(T / 4), 0.0, 1e-15);  // alpha_f vanishes in the downstroke
  EXPECT_NEAR(k.alpha_f(3 * T / 4), 90 * deg, 1e-14);
  EXPECT_NEAR(k.theta_f(0), 45 * deg, 1e-15);
  EXPECT_NEAR(k.theta_f(T / 2), -45 * deg, 1e-15);
  EXPECT_NEAR(k.alpha_f_dot(0), -45 * deg * w, 1e-15);
  EXPECT_NEAR(k.theta_f_dot(T / 4), -45 * deg * w, 1e-15);
}

TEST(FlappingKinematics, RightWingSpansPlusZAndFlapsUpForPositiveTheta) {
  // alpha_m = 0: at t = T/4 both angles are zero and the wing frame is the world frame.
  const FlappingKinematics k(FlappingParams{0, 45, 90, T});
  EXPECT_LT((position(k, 0, 0, L, T / 4) - (kCentre.centre + Vec3(0, 0, L))).norm(), 1e-12);
  EXPECT_LT((position(k, 0, L / 2, 0, T / 4) - (kCentre.centre + Vec3(L / 2, 0, 0))).norm(), 1e-12);
  EXPECT_LT((position(k, 1, 0, L, T / 4) - (kCentre.centre + Vec3(0, 0, -L))).norm(), 1e-12);
  // t = 0: theta_f = theta_m > 0, the top of the stroke, tip at height L sin(theta_m).
  EXPECT_NEAR(position(k, 0, 0, L, 0).y() - kCentre.centre.y(), L * std::sin(kPi / 4), 1e-12);
}

TEST(FlappingKinematics, MovesDownwardAtMidDownstroke) {
  // theta_f decreases in 0 < t < T/2, so t = T/4 is mid-downstroke: theta_f = 0,
  // theta_f' = -theta_m 2 pi / T, alpha_f = 0, alpha_f' = 0. The mid-span point
  // (xi, eta) = (0, L/2) then moves at (0, (L/2) theta_f', 0): straight down.
  const auto k = paper_motion();
  const double v = (L / 2) * (kPi / 4) * (2 * kPi / T);
  for (int wing : {0, 1}) {
    const Vec3 u = velocity(k, wing, 0, L / 2, T / 4);
    EXPECT_LT(u.y(), 0.0);
    EXPECT_LT((u - Vec3(0, -v, 0)).norm(), 1e-15) << "wing " << wing << ": " << u.transpose();
  }
}

TEST(FlappingKinematics, MovesBackwardAtMidUpstroke) {
  // t = 3T/4 is mid-upstroke: theta_f = 0, theta_f' = +theta_m 2 pi / T, alpha_f = 90 deg,
  // alpha_f' = 0. The hinge stands vertical and the mid-span point moves at
  // (-(L/2) theta_f', 0, 0): straight backward (paper figure 1c).
  const auto k = paper_motion();
  const double v = (L / 2) * (kPi / 4) * (2 * kPi / T);
  for (int wing : {0, 1}) {
    const Vec3 u = velocity(k, wing, 0, L / 2, 3 * T / 4);
    EXPECT_LT(u.x(), 0.0);
    EXPECT_LT((u - Vec3(-v, 0, 0)).norm(), 1e-15) << "wing " << wing << ": " << u.transpose();
    // The chord (leading edge direction) points straight up then.
    const Vec3 chord = k.wing_pose(wing, 3 * T / 4).A * Vec3::UnitX();
    EXPECT_LT((chord - Vec3::UnitY()).norm(), 1e-14);
  }
  // The same from the Lagrangian points: their mean is the mid-chord mid-span point.
  LagrangianPoints pts = make_wing_body_points(k, L, 1.0, true, 3 * T / 4, kCentre);
  Vec3 mean = Vec3::Zero();
  for (Eigen::Index i = 0; i < pts.size(); ++i)
    if (pts.part[i] == Part::wing0) mean += pts.U.col(i);
  mean /= static_cast<double>(pts.count(Part::wing0));
  EXPECT_LT((mean - Vec3(-v, 0, 0)).norm(), 1e-14);
}

TEST(FlappingKinematics, VelocityIsTheTimeDerivativeOfPosition) {
  // Closed-form velocity against a central difference of the closed-form position, with the
  // body translating (the free-flight hook), at whole, half and arbitrary fine steps.
  const Vec3 c0(100, 60, 110), V(0.01, -0.002, 0.003);
  const double h = 1e-2;
  auto body = [&](double t) { return BodyState{c0 + V * t, V}; };
  for (const FlappingParams& p : {FlappingParams{90, 45, 90, T}, FlappingParams{30, 60, 150, T},
                                  FlappingParams{0, 20, 0, T}}) {
    const FlappingKinematics kin(p);
    LagrangianPoints a = make_wing_body_points(kin, L, 1.0, true, 0.0, body(0));
    LagrangianPoints b = a, c = a;
    for (double t : {0.0, 17.5, 250.0, 333.25, 500.5, 749.999, 1234.5}) {
      a.update(kin, t, body(t));
      b.update(kin, t + h, body(t + h));
      c.update(kin, t - h, body(t - h));
      const Eigen::Matrix3Xd fd = (b.X - c.X) / (2 * h);
      const double scale = a.U.colwise().norm().maxCoeff();
      EXPECT_LT((fd - a.U).colwise().norm().maxCoeff(), 1e-8 * scale) << "t=" << t;
    }
  }
}

TEST(FlappingKinematics, WingsAreRigid) {
  const auto k = paper_motion();
  LagrangianPoints pts = make_wing_body_points(k, L, 1.0, false, 0.0, kCentre);
  const Eigen::Index n = pts.size();
  for (double t : {0.0, 123.4, 480.5, 777.0}) {
    pts.update(k, t, kCentre);
    for (Eigen::Index i = 0; i < n; i += 7)
      for (Eigen::Index j = i + 1; j < n; j += 13) {
        if (pts.part[i] != pts.part[j]) continue;
        const double d0 = (pts.local.col(i) - pts.local.col(j)).norm();
        EXPECT_NEAR((pts.X.col(i) - pts.X.col(j)).norm(), d0, 1e-12 * L);
      }
  }
}

TEST(FlappingKinematics, LeftWingIsTheMirrorImageOfTheRight) {
  // Mirror in the x-y plane through the body centre: z - z_c -> -(z - z_c), for positions
  // and for velocities relative to a body moving in that plane.
  const auto k = paper_motion();
  const BodyState b{kCentre.centre, Vec3(0.01, 0.002, 0.0)};
  const Eigen::Vector3d M(1, 1, -1);
  for (double t : {0.0, 100.5, 300.0, 650.25, 900.0}) {
    for (double xi : {-L / 2, 0.0, 0.3 * L})
      for (double eta : {0.0, 0.4 * L, L}) {
        const Vec3 r = position(k, 0, xi, eta, t, b) - b.centre;
        const Vec3 l = position(k, 1, xi, eta, t, b) - b.centre;
        EXPECT_LT((l - M.cwiseProduct(r)).norm(), 1e-12);
        const Vec3 ur = velocity(k, 0, xi, eta, t, b) - b.velocity;
        const Vec3 ul = velocity(k, 1, xi, eta, t, b) - b.velocity;
        EXPECT_LT((ul - M.cwiseProduct(ur)).norm(), 1e-15);
      }
    EXPECT_GT(position(k, 0, 0, L, t, b).z(), b.centre.z() - 1e-12);  // right wing: z >= z_c
  }
}

TEST(FlappingKinematics, RodLiesAlongX) {
  const auto k = paper_motion();
  LagrangianPoints pts = make_wing_body_points(k, L, 1.0, true, 123.0, kCentre);
  ASSERT_EQ(pts.count(Part::rod), 20);
  for (Eigen::Index i = 0; i < pts.size(); ++i) {
    if (pts.part[i] != Part::rod) continue;
    EXPECT_NEAR(pts.X(1, i), kCentre.centre.y(), 1e-12);
    EXPECT_NEAR(pts.X(2, i), kCentre.centre.z(), 1e-12);
    EXPECT_LE(std::abs(pts.X(0, i) - kCentre.centre.x()), L / 2);
    EXPECT_EQ(pts.U.col(i).norm(), 0.0);
  }
}

TEST(FlappingKinematics, RefusesABadPeriod) {
  EXPECT_THROW(FlappingKinematics(FlappingParams{90, 45, 90, 0.0}), std::invalid_argument);
  EXPECT_THROW(paper_motion().wing_pose(2, 0.0), std::out_of_range);
}
