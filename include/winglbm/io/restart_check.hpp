// Whether a run may continue from a checkpoint written under another configuration: output
// cadence, time.periods, the rank grid, the case name and the population storage
// (lattice.streaming: checkpoints hold f in canonical order) may change; anything physical
// (flow, grid, kinematics, body, immersed boundary, boundaries, precision) may not.
#pragma once

#include "winglbm/io/config.hpp"

namespace winglbm {

// Throws ConfigError naming the first key that differs, with both values.
void check_restart_compatible(const Config& checkpoint, const Config& now);

}  // namespace winglbm
