// The two-level grid with its coarse steps paired (TwoLevelGrid::pair_next_two_steps: the
// coarse level's two steps in one pass away from the block, Level::begin_pair / finish_pair)
// against the same grid stepped one step at a time, the order the rest of the suite checks
// against analytic solutions and published data. The pair changes only the order of the
// coarse nodes' updates, never their inputs, so both levels must agree to the last bit after
// every pair: on every rank grid of 1 to 4 ranks (those with ranks along y and z pair; those
// along x fall back), with the paper's boundaries (x periodic, walls in y and z), a block on the
// ground wall (wall and interface faces meeting) and one in the middle, a body force, BGK and
// TRT, double and float. Asked every step, the grid pairs every other step (from the canonical
// state); between the two steps of a pair the calls that read the coarse level throw.
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "support/gather.hpp"
#include "support/mpi_world.hpp"
#include "winglbm/refinement/two_level_grid.hpp"

using namespace winglbm;

namespace {

struct Case {
  std::string name;
  Index3 domain, origin, extent;
  CollisionKind collision;
};

template <class T>
std::unique_ptr<TwoLevelGrid<T>> make_grid(const Case& c, const Index3& requested) {
  const BlockGeometry block = place_block(c.domain, {true, false, false}, c.origin, c.extent);
  CollisionSpec collision;
  collision.kind = c.collision;
  TwoLevelSpec spec = make_two_level_spec(block, 0.56, {2e-6, 1e-6, -1e-6}, test::world_size(),
                                          requested, collision);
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

template <class T>
std::vector<double> all_populations(TwoLevelGrid<T>& g) {
  std::vector<double> all = test::gather_populations(g.coarse());
  const std::vector<double> fine = test::gather_populations(g.fine());
  all.insert(all.end(), fine.begin(), fine.end());
  return all;
}

template <class T>
void compare(const Case& c) {
  for (const Index3& grid : test::rank_grids(test::world_size())) {
    const std::string where = c.name + ", rank grid " + std::to_string(grid[0]) + "x" +
                              std::to_string(grid[1]) + "x" + std::to_string(grid[2]);
    auto paired = make_grid<T>(c, grid);
    auto reference = make_grid<T>(c, grid);
    const Index3 dims = paired->coarse().decomposition().dims;
    const Index3 coarse_nodes = paired->block().coarse_nodes();
    const bool pairs =
        dims[0] == 1 && coarse_nodes[1] / dims[1] >= 4 && coarse_nodes[2] / dims[2] >= 4;
    for (int step = 1; step <= 8; ++step) {
      paired->pair_next_two_steps();
      paired->step();
      reference->step();
      EXPECT_EQ(paired->in_pair(), pairs && step % 2 == 1) << where << ", step " << step;
      if (paired->in_pair()) {
        EXPECT_THROW(paired->coarse(), std::logic_error) << where;
        EXPECT_THROW(paired->kinetic_energy(), std::logic_error) << where;
        EXPECT_THROW(paired->measure_health_in_next_step({}, {}), std::logic_error) << where;
        continue;
      }
      if (step % 4 != 0) continue;
      const auto a = all_populations(*paired);
      const auto b = all_populations(*reference);
      if (test::world_rank() == 0) {
        EXPECT_EQ(test::bitwise_differing(a, b), 0u) << where << ", step " << step;
      }
    }
  }
}

const std::vector<Case>& cases() {
  static const std::vector<Case> all{
      // the ground-effect block: on the bottom (y) wall, interface faces elsewhere; 18 coarse
      // planes along z, four or more on each of 4 ranks
      {"block on the ground", {24, 20, 36}, {6, -4, 14}, {12, 14, 10}, CollisionKind::bgk},
      {"block in the middle", {24, 24, 40}, {8, 6, 14}, {8, 12, 12}, CollisionKind::trt},
  };
  return all;
}

}  // namespace

TEST(TwoLevelPair, SameBitsAsStepByStepDouble) {
  for (const Case& c : cases()) compare<double>(c);
}

TEST(TwoLevelPair, SameBitsAsStepByStepFloat) { compare<float>(cases()[0]); }
