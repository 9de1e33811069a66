// Test support: the small two-level grids of the tests that compare two orders of the same
// steps bit for bit (the coarse pair): the paper's boundaries (x periodic, walls in y and z),
// tau_f = 0.56, in place, a wavy start.
#pragma once

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "support/gather.hpp"
#include "support/mpi_world.hpp"
#include "winglbm/refinement/two_level_grid.hpp"

namespace winglbm::test {

struct TwoLevelCase {
  std::string name;
  Index3 domain, origin, extent;
  CollisionKind collision;
};

// The two blocks of the bitwise comparisons: the ground-effect block, on the bottom (y) wall
// with interface faces elsewhere (wall and interface faces meeting; 18 coarse planes along z,
// four or more on each of 4 ranks), and one in the middle.
inline const std::vector<TwoLevelCase>& bitwise_two_level_cases() {
  static const std::vector<TwoLevelCase> all{
      {"block on the ground", {24, 20, 36}, {6, -4, 14}, {12, 14, 10}, CollisionKind::bgk},
      {"block in the middle", {24, 24, 40}, {8, 6, 14}, {8, 12, 12}, CollisionKind::trt},
  };
  return all;
}

template <class T>
std::unique_ptr<TwoLevelGrid<T>> make_wavy_two_level_grid(const Index3& domain,
                                                          const Index3& origin,
                                                          const Index3& extent, CollisionKind kind,
                                                          const std::array<double, 3>& body_force,
                                                          const Index3& requested) {
  const BlockGeometry block = place_block(domain, {true, false, false}, origin, extent);
  CollisionSpec collision;
  collision.kind = kind;
  TwoLevelSpec spec =
      make_two_level_spec(block, 0.56, body_force, world_size(), requested, collision);
  spec.coarse.streaming = spec.fine.streaming = Streaming::aa;
  auto grid = std::make_unique<TwoLevelGrid<T>>(MPI_COMM_WORLD, spec);
  grid->set_equilibrium([](int x, int y, int z) {
    const double k = 2 * M_PI / 24;
    return d3q15::Moments{1.0 / 3 + 1e-4 * std::cos(k * x),
                          0.03 * std::sin(k * x) * std::sin(0.15 * y),
                          0.02 * std::cos(k * x) * std::sin(0.16 * z), 0.02 * std::sin(0.2 * y)};
  });
  return grid;
}

// A case's grid on the requested rank grid, with the comparisons' small body force.
template <class T>
std::unique_ptr<TwoLevelGrid<T>> make_case_grid(const TwoLevelCase& c, const Index3& requested) {
  return make_wavy_two_level_grid<T>(c.domain, c.origin, c.extent, c.collision, {2e-6, 1e-6, -1e-6},
                                     requested);
}

// "name, rank grid AxBxC": where a comparison failed.
inline std::string case_where(const TwoLevelCase& c, const Index3& grid) {
  return c.name + ", rank grid " + std::to_string(grid[0]) + "x" + std::to_string(grid[1]) + "x" +
         std::to_string(grid[2]);
}

// Every population of both levels (rank 0: all of them; collective).
template <class T>
std::vector<double> all_populations(TwoLevelGrid<T>& g) {
  std::vector<double> all = gather_populations(g.coarse());
  const std::vector<double> fine = gather_populations(g.fine());
  all.insert(all.end(), fine.begin(), fine.end());
  return all;
}

// Expects (on rank 0) both grids' populations bitwise the same (collective).
template <class T>
void expect_same_bits(TwoLevelGrid<T>& a, TwoLevelGrid<T>& b, const std::string& where) {
  const auto x = all_populations(a), y = all_populations(b);
  if (world_rank() == 0) {
    EXPECT_EQ(bitwise_differing(x, y), 0u) << where;
  }
}

}  // namespace winglbm::test
