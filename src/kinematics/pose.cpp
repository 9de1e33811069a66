// Names of the model parts, for messages and output.
#include "winglbm/kinematics/pose.hpp"

namespace winglbm::kinematics {

const char* to_string(Part p) {
  switch (p) {
    case Part::wing0:
      return "wing0";
    case Part::wing1:
      return "wing1";
    case Part::rod:
      return "rod";
    case Part::sphere:
      return "sphere";
  }
  return "unknown";
}

}  // namespace winglbm::kinematics
