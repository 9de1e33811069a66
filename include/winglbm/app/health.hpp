// Whether a run's flow is still sound: every population finite, the mass they carry, and the
// fastest node's speed (the local Mach number |u| sqrt(3) of the lattice, which precedes most
// blow-ups when it passes 0.3). Checked on every rank over the nodes it owns, then agreed.
#pragma once

#include <mpi.h>

#include <string>
#include <vector>

#include "winglbm/grid/box.hpp"
#include "winglbm/io/field_file.hpp"

namespace winglbm {

struct NodePlace {
  std::string level;     // "coarse", "fine"
  Index3 node{0, 0, 0};  // global node index on that level
};

struct FlowHealth {
  bool finite = true;
  NodePlace first_non_finite;  // the lowest rank's first such node (none under a finer level)
  double mass = 0;             // sum of every population of every level over all ranks
  double max_speed = 0;        // max |u| over all nodes (lattice units, the same on each level)
  NodePlace fastest;           // likewise
  double max_mach() const;
};

// Collective over `comm`: every rank gets the same answer.
template <class T>
FlowHealth flow_health(const std::vector<LevelView<T>>& levels, MPI_Comm comm);

std::string to_string(const NodePlace& place);  // "fine level, node (x, y, z)"

}  // namespace winglbm
