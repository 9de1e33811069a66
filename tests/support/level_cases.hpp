// Test support: the small level cases of the tests that compare two orders of the same steps
// bit for bit (the halo overlap, the pair): boundaries, operator, tau = 0.52 and a body force.
#pragma once

#include <array>
#include <string>

#include "winglbm/lbm/level.hpp"

namespace winglbm::test {

struct LevelCase {
  std::string name;
  Index3 nodes;
  std::array<bool, 3> periodic;
  CollisionKind collision;
};

inline LevelSpec level_case_spec(const LevelCase& c, const Index3& grid, Streaming streaming) {
  LevelSpec spec;
  spec.nodes = c.nodes;
  spec.periodic = c.periodic;
  spec.tau = 0.52;
  spec.collision.kind = c.collision;
  spec.body_force = {2e-5, 1e-5, -1e-5};
  spec.rank_grid = grid;
  spec.streaming = streaming;
  return spec;
}

}  // namespace winglbm::test
