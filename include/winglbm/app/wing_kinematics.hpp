// The wing kinematics a run's input asks for: case.model with its section ([revolving] or
// [flapping]) and the period time.period_steps.
#pragma once

#include <memory>

#include "winglbm/io/config.hpp"
#include "winglbm/kinematics/pose.hpp"

namespace winglbm::kinematics {

// RevolvingKinematics or FlappingKinematics. The translating sphere's size and speed are
// not wing kinematics and are built by its own set-up; for it and for model "none" this
// throws ConfigError naming case.model.
std::unique_ptr<Kinematics> make_wing_kinematics(const Config& config);

}  // namespace winglbm::kinematics
