// Butterfly-like flapping kinematics, eqs. (1)-(2), with the frames and rotation order of
// DESIGN.md section 2. Velocities are the analytic derivatives of the poses.
#include "winglbm/kinematics/flapping.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "winglbm/kinematics/rotations.hpp"

namespace winglbm::kinematics {

FlappingKinematics::FlappingKinematics(const FlappingParams& params)
    : params_(params),
      omega_(2.0 * kPi / params.period),
      alpha_m_(radians(params.alpha_m_deg)),
      theta_m_(radians(params.theta_m_deg)),
      gamma_(radians(params.gamma_deg)) {
  if (!(params.period > 0.0) || !std::isfinite(params.period))
    throw std::invalid_argument("flapping period must be positive, got " +
                                std::to_string(params.period));
  if (!std::isfinite(alpha_m_) || !std::isfinite(theta_m_) || !std::isfinite(gamma_))
    throw std::invalid_argument("flapping angles must be finite");
}

// eq. (1); gamma / 180 deg * pi is gamma in radians.
double FlappingKinematics::alpha_f(double t) const {
  return 0.5 * alpha_m_ * (1.0 + std::cos(omega_ * t + gamma_));
}
double FlappingKinematics::alpha_f_dot(double t) const {
  return -0.5 * alpha_m_ * omega_ * std::sin(omega_ * t + gamma_);
}

// eq. (2): theta_f falls from +theta_m to -theta_m in 0 < t < T/2, the downstroke.
double FlappingKinematics::theta_f(double t) const { return theta_m_ * std::cos(omega_ * t); }
double FlappingKinematics::theta_f_dot(double t) const {
  return -theta_m_ * omega_ * std::sin(omega_ * t);
}

Pose FlappingKinematics::wing_pose(int wing, double t) const {
  if (wing != 0 && wing != 1)
    throw std::out_of_range("flapping model has wings 0 and 1, asked for " + std::to_string(wing));
  const double a = alpha_f(t), th = theta_f(t);
  const Mat3 Rz = rot_z(a), Rx = rot_x(th);
  Pose p;
  // Attack after flap: R_z acts on the already flapped wing, so at alpha = 90 deg the flap
  // hinge (x) stands vertical and theta sweeps the wing fore and aft.
  p.A = Rz * Rx;
  p.A_dot = alpha_f_dot(t) * rot_z_derivative(a) * Rx + theta_f_dot(t) * Rz * rot_x_derivative(th);
  if (wing == 1) {
    // The left wing is the mirror image in the x-y plane: z -> -z.
    p.A.row(2) *= -1.0;
    p.A_dot.row(2) *= -1.0;
  }
  return p;
}

}  // namespace winglbm::kinematics
