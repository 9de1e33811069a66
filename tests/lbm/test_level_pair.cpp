// Level::step_pair (two in-place steps in one pass, src/lbm/level_pair.cpp) against its
// definition: the same level stepped twice by Level::step, the order the rest of the suite
// checks against analytic solutions and the two-array sweep. Every node's update reads the
// same values in either order (the slot argument at the top of level_pair.cpp), so every
// population must be bitwise equal after each pair: on every rank grid of 1 to 4 ranks (those
// with ranks along x fall back to two steps, those along y and z pair, with the rows next to
// the halo stepped after the pass), with walls, edges and periodic faces (a periodic x
// on one rank: the row copies; a periodic z on one rank: this rank's own halo), body force,
// the three operators, tiles of 1, 3 and 16 rows, double and float; and in two halves around
// held planes (Level::begin_pair / finish_pair, the two-level grid's coarse step), the held
// rows between the halves bitwise the reference's after its first step.
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "support/gather.hpp"
#include "support/level_cases.hpp"
#include "support/mpi_world.hpp"
#include "winglbm/lbm/level.hpp"

using namespace winglbm;

namespace {

using Case = test::LevelCase;

template <class T>
void compare_with_two_steps(const Case& c, int tile) {
  const int rank = test::world_rank();
  for (const Index3& grid : test::rank_grids(test::world_size())) {
    const std::string where = c.name + ", rank grid " + std::to_string(grid[0]) + "x" +
                              std::to_string(grid[1]) + "x" + std::to_string(grid[2]) +
                              ", tiles of " + std::to_string(tile) + " rows";
    Level<T> paired(MPI_COMM_WORLD, test::level_case_spec(c, grid, Streaming::aa));
    Level<T> reference(MPI_COMM_WORLD, test::level_case_spec(c, grid, Streaming::aa));
    paired.set_pair_tile_rows(tile);
    test::set_wavy_state(paired);
    test::set_wavy_state(reference);
    // Where the pass must be taken (so that a silent fallback to two steps cannot pass): no
    // ranks along x, and at least four rows and planes on every rank.
    const bool pairs = grid[0] == 1 && c.nodes[1] / grid[1] >= 4 && c.nodes[2] / grid[2] >= 4;
    EXPECT_EQ(paired.can_step_pair(), pairs) << where;
    // Pairs 2 and 4 in halves around held rows (a block in the middle of each rank's box): the
    // held rows between the halves are the reference's after its first step.
    const Index3 box = paired.populations().interior();
    const int ny = box[1], nz = box[2];
    std::vector<char> held(std::size_t(ny) * nz, 0);  // a block of rows in the middle
    for (int z = nz / 2 - 1; z <= nz / 2; ++z)
      for (int y = ny / 3; y < 2 * ny / 3; ++y) held[std::size_t(z) * ny + y] = 1;
    for (int pair = 1; pair <= 4; ++pair) {
      if (pair % 2 == 1 || !pairs) {
        paired.step_pair();
        reference.step();
      } else {
        paired.begin_pair(held);
        reference.step();
        const Index3 n = paired.populations().interior();
        std::size_t off = 0;
        for (int z = 0; z < n[2]; ++z)
          for (int y = 0; y < n[1]; ++y)
            for (int x = 0; x < n[0] && held[std::size_t(z) * ny + y]; ++x)
              for (int i = 0; i < d3q15::Q; ++i) {
                const T a = paired.population(i, x, y, z), b = reference.population(i, x, y, z);
                off += std::memcmp(&a, &b, sizeof(T)) != 0;
              }
        EXPECT_EQ(off, 0u) << where << ", held rows after the first half of pair " << pair;
        paired.finish_pair();
      }
      reference.step();
      EXPECT_EQ(paired.parity(), Parity::canonical) << where;
      const auto a = test::gather_populations(paired);
      const auto b = test::gather_populations(reference);
      if (rank == 0) {
        EXPECT_EQ(test::bitwise_differing(a, b), 0u) << where << ", pair " << pair;
        EXPECT_EQ(a.size(), std::size_t(d3q15::Q) * c.nodes[0] * c.nodes[1] * c.nodes[2]);
      }
    }
  }
}

const std::vector<Case>& cases() {
  static const std::vector<Case> all{
      // the paper's coarse level: x periodic, walls on the y and z faces and their edges
      // (17 and 16 planes: four or more on each of 4 ranks along z)
      {"walled", {12, 11, 17}, {true, false, false}, CollisionKind::bgk},
      {"walls everywhere", {9, 10, 12}, {false, false, false}, CollisionKind::trt},
      {"z periodic", {10, 9, 16}, {false, false, true}, CollisionKind::mrt},
      {"x and z periodic", {16, 7, 12}, {true, false, true}, CollisionKind::bgk},
      {"periodic", {12, 10, 9}, {true, true, true}, CollisionKind::bgk},
      // y halos: 2 and 4 ranks along y (and 2 x 2 in y and z) with walls in z
      {"y split", {10, 17, 9}, {true, false, false}, CollisionKind::trt},
  };
  return all;
}

}  // namespace

TEST(LevelPair, SameBitsAsTwoStepsDouble) {
  for (const Case& c : cases())
    for (int tile : {1, 3, 16}) compare_with_two_steps<double>(c, tile);
}

TEST(LevelPair, SameBitsAsTwoStepsFloat) {
  for (const Case& c : cases())
    for (int tile : {3, 16}) compare_with_two_steps<float>(c, tile);
}

// A step asked for the kinetic energy must be a step of its own: the pair falls back.
TEST(LevelPair, FallsBackWhenTheNextStepMeasures) {
  Case c = cases()[0];
  c.nodes[2] = 4 * test::world_size();  // four planes per rank
  LevelSpec spec = test::level_case_spec(c, {1, 1, test::world_size()}, Streaming::aa);
  Level<double> level(MPI_COMM_WORLD, spec);
  test::set_wavy_state(level);
  EXPECT_TRUE(level.can_step_pair());
  level.measure_energy_in_next_step();
  EXPECT_FALSE(level.can_step_pair());
  level.step();
  EXPECT_FALSE(level.can_step_pair());  // swapped after one step
  level.step();
  EXPECT_TRUE(level.can_step_pair());
}
