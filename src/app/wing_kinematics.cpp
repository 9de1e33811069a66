// Maps the input's [case], [revolving], [flapping] and [time] keys onto the kinematics.
#include "winglbm/app/wing_kinematics.hpp"

#include <string>

#include "winglbm/kinematics/flapping.hpp"
#include "winglbm/kinematics/revolving.hpp"
#include "winglbm/kinematics/translating.hpp"

namespace winglbm::kinematics {

std::unique_ptr<Kinematics> make_wing_kinematics(const Config& config) {
  const double T = config.time.period_steps;
  switch (config.case_.model) {
    case Model::revolving:
      return std::make_unique<RevolvingKinematics>(RevolvingParams{config.revolving.alpha_deg, T});
    case Model::flapping:
      return std::make_unique<FlappingKinematics>(FlappingParams{
          config.flapping.alpha_m_deg, config.flapping.theta_m_deg, config.flapping.gamma_deg, T});
    case Model::sphere:  // moves with the body state alone (free fall)
      return std::make_unique<TranslatingKinematics>(Vec3::Zero(), Vec3::Zero());
    case Model::translating:
    case Model::none:
      break;
  }
  throw ConfigError(std::string("case.model = \"") + to_string(config.case_.model) +
                    "\" has no wing kinematics (expected \"revolving\" or \"flapping\")");
}

}  // namespace winglbm::kinematics
