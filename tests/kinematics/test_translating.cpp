// The translating verification sphere and the kinematics factory. References: the closed
// form of uniform motion, and the input keys of DESIGN.md section 5.
#include <gtest/gtest.h>

#include "winglbm/app/wing_kinematics.hpp"
#include "winglbm/ib/lagrangian_points.hpp"
#include "winglbm/kinematics/flapping.hpp"
#include "winglbm/kinematics/revolving.hpp"
#include "winglbm/kinematics/translating.hpp"

using namespace winglbm::kinematics;

TEST(TranslatingKinematics, EveryPointMovesWithTheBody) {
  const TranslatingKinematics k(Vec3(50, 60, 70), Vec3(-0.02, 0, 0.01));
  auto pts = winglbm::ib::make_sphere_points(8.0, 1.0);
  for (double t : {0.0, 10.5, 400.0}) {
    const BodyState b = k.body(t);
    EXPECT_LT((b.centre - Vec3(50 - 0.02 * t, 60, 70 + 0.01 * t)).norm(), 1e-12);
    pts.update(k, t, b);
    for (Eigen::Index i = 0; i < pts.size(); ++i) {
      EXPECT_LT((pts.X.col(i) - b.centre - pts.local.col(i)).norm(), 1e-12);
      EXPECT_EQ(pts.U.col(i), k.velocity());
    }
  }
  EXPECT_FALSE(k.has_wings());
  EXPECT_THROW(k.wing_pose(0, 0.0), std::logic_error);
}

TEST(KinematicsFromConfig, BuildsTheModelTheInputNames) {
  winglbm::Config c;
  c.time.period_steps = 6000;
  c.case_.model = winglbm::Model::revolving;
  c.revolving.alpha_deg = 30;
  auto r = make_wing_kinematics(c);
  const auto* rev = dynamic_cast<const RevolvingKinematics*>(r.get());
  ASSERT_NE(rev, nullptr);
  EXPECT_DOUBLE_EQ(rev->params().alpha_r_deg, 30);
  EXPECT_DOUBLE_EQ(rev->params().period, 6000);

  c.case_.model = winglbm::Model::flapping;
  c.flapping.gamma_deg = 120;
  auto f = make_wing_kinematics(c);
  const auto* flap = dynamic_cast<const FlappingKinematics*>(f.get());
  ASSERT_NE(flap, nullptr);
  EXPECT_DOUBLE_EQ(flap->params().gamma_deg, 120);
  EXPECT_EQ(flap->rod_axis(), Vec3::UnitX());

  c.case_.model = winglbm::Model::translating;
  EXPECT_THROW(make_wing_kinematics(c), winglbm::ConfigError);
}
