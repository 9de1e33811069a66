// Resolving a run before anything is allocated: the derived physics, the grid levels, their
// split over the ranks and the memory they will need. Every input error surfaces here, on
// every rank, so that `winglbm check` and `winglbm run` refuse the same inputs.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "winglbm/app/calibration.hpp"
#include "winglbm/app/derived.hpp"
#include "winglbm/grid/box.hpp"
#include "winglbm/io/config.hpp"
#include "winglbm/lbm/level.hpp"
#include "winglbm/refinement/two_level_grid.hpp"

namespace winglbm {

// One level as `check` reports it.
struct LevelPlan {
  std::string name;  // "fine" (uniform), "coarse", "fine"
  LevelSpec spec;
  int spacing = 1;         // in fine cells
  Index3 origin{0, 0, 0};  // domain fine position of node 0
  std::int64_t cells = 0;  // nodes of the level
  std::int64_t min_cells_per_rank = 0, max_cells_per_rank = 0;
};

// Free flight (body.free): the body's mass and gravity in lattice units (paper section 3.2,
// DESIGN.md section 1) and how far the fine block can follow it.
struct FreeFlightPlan {
  double N_M = 0, Fr = 0;
  bool Fr_derived = false;  // body.Fr = 0: from Re for air and L = 18.1 mm
  double mass = 0;          // M = N_M L^3 (rho = 1)
  double gravity = 0;       // G = U_ref^2 / (Fr^2 L), 0 with body.gravity = false
  double virtual_mass = 0;  // the falling sphere's stabilising virtual mass (free_body.hpp)
  long long release_step = 0;
  double weight_mN = 0;  // M G for air and L = 18.1 mm
  // Fine cells the body centre may travel down/up each axis before the block (or, on one
  // level, the wings) would reach a wall; a negative value: unlimited (periodic axis).
  std::array<double, 3> travel_lo{0, 0, 0}, travel_hi{0, 0, 0};
};

struct RunPlan {
  Config config;
  Derived derived;
  LevelSpec level;                        // grid.fine_L = 0: the one uniform fine level
  std::optional<TwoLevelSpec> two_level;  // grid.fine_L > 0: coarse level and fine block
  Index3 domain_nodes{0, 0, 0};  // nodes of the domain at the fine spacing (W; W + 1 walled)
  std::optional<FreeFlightPlan> free_flight;
  std::vector<LevelPlan> levels;
  int ranks = 1;
  std::int64_t cells = 0;                     // nodes of all levels
  double updates_per_fine_step = 0;           // lattice updates per fine step, all levels
  std::int64_t max_cells_per_rank = 0;        // nodes of all levels on the most loaded rank
  std::size_t bytes_per_rank = 0;             // populations (two copies per level, one in place),
                                              // interface buffers and, in place with a block that
                                              // follows the body, the block shift's temporary fine
                                              // array, on the most loaded rank
  std::size_t field_file_bytes_per_rank = 0;  // what writing a field file adds while it lasts
                                              // (io/level_io.hpp), the most over ranks and levels
  std::int64_t ib_points = 0;  // Lagrangian points of the immersed boundary (0: none)
};

// Throws ConfigError for any input the solver cannot run.
RunPlan plan_run(const Config& config, int ranks);

// Whether `winglbm run` can make the coarse level's steps two per pass (Level::can_step_pair,
// run.cpp), and if not why: "" when it can (app/plan_report.cpp).
std::string why_no_coarse_pairs(const RunPlan& plan);
// Whether the fine block follows a moving body (free flight or a prescribed velocity): then
// the coarse steps pair only while the body is near the block's centre (run.cpp).
bool block_follows_body(const RunPlan& plan);

// A human-readable account of the plan for `winglbm check` and the start of a run
// (app/plan_report.cpp), its time estimate at the per-rank rate `rate` (app/calibration.hpp).
std::string describe(const RunPlan& plan, const EstimateRate& rate);
// The same as one JSON object (`winglbm check --json`, for scripts such as
// jobs/slurm_sizing.py): every number of describe(), unrounded.
std::string describe_json(const RunPlan& plan, const EstimateRate& rate);

}  // namespace winglbm
