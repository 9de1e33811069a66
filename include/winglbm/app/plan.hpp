// Resolving a run before anything is allocated: the derived physics, the grid levels, their
// split over the ranks and the memory they will need. Every input error surfaces here, on
// every rank, so that `winglbm check` and `winglbm run` refuse the same inputs.
#pragma once

#include <cstdint>
#include <string>

#include "winglbm/grid/box.hpp"
#include "winglbm/io/config.hpp"
#include "winglbm/io/derived.hpp"
#include "winglbm/lbm/level.hpp"

namespace winglbm {

struct RunPlan {
  Config config;
  Derived derived;
  LevelSpec level;  // the single uniform level (the two-level grid comes with issue #3)
  int ranks = 1;
  std::int64_t cells = 0;               // nodes of the level
  std::int64_t max_cells_per_rank = 0;  // the largest box
  std::size_t bytes_per_rank = 0;       // populations (two copies) of the largest box
};

// Throws ConfigError for any input the solver cannot run.
RunPlan plan_run(const Config& config, int ranks);

// A human-readable account of the plan for `winglbm check` and the start of a run.
std::string describe(const RunPlan& plan);

}  // namespace winglbm
