// The verification body (case.model = "translating"): a rigid sphere moving at constant
// velocity through still fluid, to test the immersed boundary against published drag data
// without any wing kinematics. Its surface points come from ib::make_sphere_points.
#pragma once

#include "winglbm/kinematics/pose.hpp"

namespace winglbm::kinematics {

class TranslatingKinematics final : public Kinematics {
 public:
  TranslatingKinematics(const Vec3& start, const Vec3& velocity)
      : start_(start), velocity_(velocity) {}

  // Centre start + velocity t at time t (fine steps), and the constant velocity.
  BodyState body(double t) const { return BodyState{start_ + velocity_ * t, velocity_}; }
  const Vec3& velocity() const { return velocity_; }

  // The sphere has no wings: throws std::logic_error.
  Pose wing_pose(int wing, double t) const override;
  // No rod either; the direction of travel (x if the velocity is zero) for completeness.
  Vec3 rod_axis() const override;
  bool has_wings() const override { return false; }

 private:
  Vec3 start_;
  Vec3 velocity_;
};

}  // namespace winglbm::kinematics
