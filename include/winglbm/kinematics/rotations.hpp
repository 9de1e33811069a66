// The three elementary rotations of the wing kinematics and their derivatives d/dangle, with
// the senses DESIGN.md section 2 prescribes. The signs are the whole difference between a
// wing that flaps down and one that flaps up, so they live in one place and are tested.
#pragma once

#include <cmath>

#include "winglbm/kinematics/pose.hpp"

namespace winglbm::kinematics {

// R_x(theta) takes the span (+z) upward for theta > 0: (0, 0, 1) -> (0, sin, cos). In the
// right-handed sense this is a rotation by -theta about +x.
inline Mat3 rot_x(double theta) {
  const double c = std::cos(theta), s = std::sin(theta);
  Mat3 r;
  r << 1, 0, 0, 0, c, s, 0, -s, c;
  return r;
}
inline Mat3 rot_x_derivative(double theta) {
  const double c = std::cos(theta), s = std::sin(theta);
  Mat3 r;
  r << 0, 0, 0, 0, -s, c, 0, -c, -s;
  return r;
}

// R_z(alpha) takes the leading edge (+x) upward for alpha > 0: (1, 0, 0) -> (cos, sin, 0),
// the right-handed rotation about +z.
inline Mat3 rot_z(double alpha) {
  const double c = std::cos(alpha), s = std::sin(alpha);
  Mat3 r;
  r << c, -s, 0, s, c, 0, 0, 0, 1;
  return r;
}
inline Mat3 rot_z_derivative(double alpha) {
  const double c = std::cos(alpha), s = std::sin(alpha);
  Mat3 r;
  r << -s, -c, 0, c, -s, 0, 0, 0, 0;
  return r;
}

// R_y(theta), the right-handed rotation about +y (up): (0, 0, 1) -> (sin, 0, cos), so a
// point on +z moves toward +x (forward) as theta grows.
inline Mat3 rot_y(double theta) {
  const double c = std::cos(theta), s = std::sin(theta);
  Mat3 r;
  r << c, 0, s, 0, 1, 0, -s, 0, c;
  return r;
}
inline Mat3 rot_y_derivative(double theta) {
  const double c = std::cos(theta), s = std::sin(theta);
  Mat3 r;
  r << -s, 0, c, 0, 0, 0, -c, 0, -s;
  return r;
}

inline constexpr double kPi = 3.14159265358979323846;
inline double radians(double degrees) { return degrees * kPi / 180.0; }

}  // namespace winglbm::kinematics
