// Whether a run's flow is still sound: every population finite, the mass they carry, and the
// fastest node's speed (the local Mach number |u| sqrt(3) of the lattice, which precedes most
// blow-ups when it passes 0.3). Checked on every rank over the nodes it owns, leaving out the
// nodes under a finer level (lbm/row_health.hpp), then agreed. Either as a pass of its own
// over the populations (flow_health), or taken by the next step's sweeps as they read each
// row (health_covers for Simulation::measure_health_in_next_advance, then agreed_health of
// Simulation::swept_health after that advance): the same answer to the last bit.
#pragma once

#include <mpi.h>

#include <string>
#include <vector>

#include "winglbm/grid/box.hpp"
#include "winglbm/io/field_file.hpp"
#include "winglbm/lbm/row_health.hpp"

namespace winglbm {

struct NodePlace {
  std::string level;     // "coarse", "fine"
  Index3 node{0, 0, 0};  // global node index on that level
};

struct FlowHealth {
  bool finite = true;
  NodePlace first_non_finite;  // the lowest rank's first such node (none under a finer level)
  double mass = 0;             // sum of every population of every level over all ranks, the
                               // nodes under a finer level left out
  double max_speed = 0;        // max |u| over all nodes (lattice units, the same on each level)
  NodePlace fastest;           // likewise
  double max_mach() const;
};

// Per level, this rank's nodes under a finer level (levels coarse to fine, as levels_as_swept).
template <class T>
std::vector<std::vector<AxisCover>> health_covers(const std::vector<LevelView<T>>& levels);

// The check as a pass of its own. Collective over `comm`: every rank gets the same answer.
template <class T>
FlowHealth flow_health(const std::vector<LevelView<T>>& levels, MPI_Comm comm);

// The answer from each level's summary on this rank (`mine`, in the order of `levels`).
// Collective over `comm`.
template <class T>
FlowHealth agreed_health(const std::vector<LevelView<T>>& levels,
                         const std::vector<RowHealth::Summary>& mine, MPI_Comm comm);

std::string to_string(const NodePlace& place);  // "fine level, node (x, y, z)"

}  // namespace winglbm
