// The butterfly-like flapping wing-body model (paper section 2.1, eqs. (1)-(2); DESIGN.md
// section 2): the body rod along x, the right wing (wing 0, z > 0) placed by
// R_z(alpha_f(t)) R_x(theta_f(t)), the left wing (wing 1) its mirror image in the x-y plane.
#pragma once

#include "winglbm/kinematics/pose.hpp"

namespace winglbm::kinematics {

struct FlappingParams {
  double alpha_m_deg = 90.0;  // maximum angle of attack
  double theta_m_deg = 45.0;  // flapping amplitude, half the stroke
  double gamma_deg = 90.0;    // phase shift of alpha_f
  double period = 1000.0;     // T_f in fine steps
};

class FlappingKinematics final : public Kinematics {
 public:
  // Throws std::invalid_argument unless period > 0 and the angles are finite.
  explicit FlappingKinematics(const FlappingParams& params);

  const FlappingParams& params() const { return params_; }

  // Angles in radians, t in fine steps; the _dot forms are d/dt per fine step.
  double alpha_f(double t) const;  // eq. (1)
  double alpha_f_dot(double t) const;
  double theta_f(double t) const;  // eq. (2)
  double theta_f_dot(double t) const;

  // Wing 0 (right, z > 0): A = R_z(alpha_f) R_x(theta_f). Wing 1 (left): diag(1, 1, -1) A.
  Pose wing_pose(int wing, double t) const override;
  Vec3 rod_axis() const override { return Vec3::UnitX(); }

 private:
  FlappingParams params_;
  double omega_;    // 2 pi / T_f
  double alpha_m_;  // radians
  double theta_m_;
  double gamma_;
};

}  // namespace winglbm::kinematics
