// The revolving-wing model (paper section 2.2, eq. (3); DESIGN.md section 2): the body rod
// along y, the revolution axis; wing k spans radially at theta_r = omega t + k pi in the
// x-z plane, chord tangential, pitched about its radial mid-chord line by alpha_r so that the
// leading edge rises.
#pragma once

#include "winglbm/kinematics/pose.hpp"

namespace winglbm::kinematics {

struct RevolvingParams {
  double alpha_r_deg = 45.0;  // angle of attack, constant
  double period = 1000.0;     // T_r = 2 pi / omega, in fine steps
};

// Wing k: A = R_y(theta_r) R_z(alpha_r). At theta_r = 0 wing 0 spans +z (the right side, as
// the flapping model's right wing) and moves toward +x, its leading edge first; the angular
// velocity is +omega e_y. The root mid-point (xi, eta) = (0, 0) is on the revolution axis, so
// the mid-chord tip moves at omega L, the paper's U_tip,r.
class RevolvingKinematics final : public Kinematics {
 public:
  // Throws std::invalid_argument unless period > 0 and alpha_r is finite.
  explicit RevolvingKinematics(const RevolvingParams& params);

  const RevolvingParams& params() const { return params_; }
  double omega() const { return omega_; }      // 2 pi / T_r per fine step
  double alpha_r() const { return alpha_r_; }  // radians
  double theta_r(int wing, double t) const;    // eq. (3), plus pi for wing 1

  Pose wing_pose(int wing, double t) const override;
  Vec3 rod_axis() const override { return Vec3::UnitY(); }

 private:
  RevolvingParams params_;
  double omega_;
  double alpha_r_;
};

}  // namespace winglbm::kinematics
