// The halo exchange overlapped with the interior sweep (Level::step): the rows that feed the
// messages are swept first, the rest while the messages fly. Reference: the same level stepped
// in the old order (Level::set_overlap(false): every row, then the exchange). Every node's
// update is independent of the order and no slot has two writers, so every population must be
// bitwise equal after each step, on every rank grid of 1 to 4 ranks (across x splits nothing
// overlaps; on one rank, or with ranks along x only, a periodic x's self-copies follow the
// sweep row by row after a pull and after an in-place push, plane by plane after a two-array
// push, instead of a pass after it),
// with walls, edges and periodic faces, body force, both streamings (the push and the pull
// halo), double and float. The fine level's after_plane hook must still see the
// planes once each, in order.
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
void compare_orders(const Case& c, Streaming streaming) {
  const int rank = test::world_rank();
  for (const Index3& grid : test::rank_grids(test::world_size())) {
    const std::string where = c.name + ", rank grid " + std::to_string(grid[0]) + "x" +
                              std::to_string(grid[1]) + "x" + std::to_string(grid[2]) +
                              (streaming == Streaming::aa ? ", in place" : ", two arrays");
    Level<T> overlapped(MPI_COMM_WORLD, test::level_case_spec(c, grid, streaming));
    Level<T> reference(MPI_COMM_WORLD, test::level_case_spec(c, grid, streaming));
    reference.set_overlap(false);
    test::set_wavy_state(overlapped);
    test::set_wavy_state(reference);
    const int planes = overlapped.populations().interior()[2];
    for (int step = 1; step <= 9; ++step) {
      if (streaming == Streaming::two_array) {
        std::vector<int> seen;
        overlapped.step([&](int z) { seen.push_back(z); });
        reference.step();
        std::vector<int> expected(planes);
        for (int z = 0; z < planes; ++z) expected[z] = z;
        EXPECT_EQ(seen, expected) << where << ", step " << step;
      } else {
        overlapped.step();
        reference.step();
      }
      if (step != 1 && step != 2 && step != 9) continue;
      const auto a = test::gather_populations(overlapped);
      const auto b = test::gather_populations(reference);
      if (rank == 0) {
        EXPECT_EQ(test::bitwise_differing(a, b), 0u) << where << ", step " << step;
        EXPECT_EQ(a.size(), std::size_t(d3q15::Q) * c.nodes[0] * c.nodes[1] * c.nodes[2]);
      }
    }
  }
}

}  // namespace

const std::vector<Case>& cases() {
  static const std::vector<Case> all{
      // the paper's boundaries: x periodic, walls on the y and z faces and their edges
      {"walled", {12, 11, 13}, {true, false, false}, CollisionKind::bgk},
      {"periodic", {12, 10, 9}, {true, true, true}, CollisionKind::mrt},
      {"z periodic", {10, 9, 12}, {false, false, true}, CollisionKind::trt},
  };
  return all;
}

TEST(HaloOverlap, SameBitsAsTheOldOrderDouble) {
  for (const Case& c : cases())
    for (Streaming s : {Streaming::two_array, Streaming::aa}) compare_orders<double>(c, s);
}

TEST(HaloOverlap, SameBitsAsTheOldOrderFloat) {
  for (const Case& c : cases())
    for (Streaming s : {Streaming::two_array, Streaming::aa}) compare_orders<float>(c, s);
}
