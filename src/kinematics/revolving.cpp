// Revolving-wing kinematics, eq. (3): constant angular velocity about the vertical body rod,
// constant angle of attack.
#include "winglbm/kinematics/revolving.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "winglbm/kinematics/rotations.hpp"

namespace winglbm::kinematics {

RevolvingKinematics::RevolvingKinematics(const RevolvingParams& params)
    : params_(params), omega_(2.0 * kPi / params.period), alpha_r_(radians(params.alpha_r_deg)) {
  if (!(params.period > 0.0) || !std::isfinite(params.period))
    throw std::invalid_argument("revolving period must be positive, got " +
                                std::to_string(params.period));
  if (!std::isfinite(alpha_r_)) throw std::invalid_argument("alpha_r must be finite");
}

double RevolvingKinematics::theta_r(int wing, double t) const {
  return omega_ * t + (wing == 1 ? kPi : 0.0);  // eq. (3); the second wing is pi behind
}

Pose RevolvingKinematics::wing_pose(int wing, double t) const {
  if (wing != 0 && wing != 1)
    throw std::out_of_range("revolving model has wings 0 and 1, asked for " + std::to_string(wing));
  const double th = theta_r(wing, t);
  // Pitch first, about the wing's own span axis (z of the wing frame, through mid-chord),
  // then revolve: the pitch stays relative to the chord's tangential direction.
  const Mat3 pitch = rot_z(alpha_r_);
  Pose p;
  p.A = rot_y(th) * pitch;
  p.A_dot = omega_ * rot_y_derivative(th) * pitch;
  return p;
}

}  // namespace winglbm::kinematics
