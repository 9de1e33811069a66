// The translating verification sphere: pure translation, so only the body state moves.
#include "winglbm/kinematics/translating.hpp"

#include <stdexcept>

namespace winglbm::kinematics {

Pose TranslatingKinematics::wing_pose(int, double) const {
  throw std::logic_error("the translating sphere has no wings");
}

Vec3 TranslatingKinematics::rod_axis() const {
  const double n = velocity_.norm();
  return n > 0.0 ? Vec3(velocity_ / n) : Vec3(Vec3::UnitX());
}

}  // namespace winglbm::kinematics
