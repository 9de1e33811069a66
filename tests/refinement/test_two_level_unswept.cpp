// The coarse sweeps leave the coarse nodes deep under the block (TwoLevelGrid::set_leave_unread,
// BlockGeometry::unread_coarse_box, Level::leave_unswept): nothing reads their swept values, so
// the grid must agree to the last bit with the same grid relaxing every coarse node, the
// sweep the rest of the suite checks against analytic solutions and published data. Both
// levels are compared whole after steps one at a time, paired coarse steps and a block shift,
// and the kinetic energy taken by the sweeps (which skip those nodes' moments) each step: on
// every rank grid of 1 to 4 ranks, with the paper's boundaries (x periodic, walls in y and z), a
// block on the ground wall and one in the middle (both long enough along x to leave whole lines),
// BGK and TRT, double and float.
#include <gtest/gtest.h>
#include <mpi.h>

#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "support/two_level_cases.hpp"

using namespace winglbm;

namespace {

using Case = test::TwoLevelCase;

// The coarse nodes left unswept over all ranks.
template <class T>
std::int64_t unswept_nodes(TwoLevelGrid<T>& grid) {
  std::int64_t n = grid.coarse().unswept().empty() ? 0 : grid.coarse().unswept().cells(), all = 0;
  MPI_Allreduce(&n, &all, 1, MPI_INT64_T, MPI_SUM, MPI_COMM_WORLD);
  return all;
}

template <class T>
void compare(const Case& c) {
  for (const Index3& grid : test::rank_grids(test::world_size())) {
    const std::string where = test::case_where(c, grid);
    auto leaving = test::make_case_grid<T>(c, grid);
    auto reference = test::make_case_grid<T>(c, grid);
    reference->set_leave_unread(false);
    // Not vacuous: every case's block has deep nodes to leave.
    ASSERT_GT(unswept_nodes(*leaving), 0) << where;
    ASSERT_EQ(unswept_nodes(*reference), 0) << where;
    for (int step = 1; step <= 12; ++step) {
      if (step <= 4) {  // paired, as runs step the coarse level
        leaving->pair_next_two_steps();
        reference->pair_next_two_steps();
      }
      if (step == 9) {  // a free-flight shift: the unswept nodes follow the block
        leaving->shift_block({2, 0, -2});
        reference->shift_block({2, 0, -2});
        ASSERT_GT(unswept_nodes(*leaving), 0) << where;
      }
      const bool energy = !leaving->in_pair() && step % 2 == 0;
      if (energy) {
        leaving->measure_energy_in_next_step();
        reference->measure_energy_in_next_step();
      }
      leaving->step();
      reference->step();
      if (energy) {
        const double a = leaving->swept_energy(), b = reference->swept_energy();
        EXPECT_EQ(std::memcmp(&a, &b, sizeof a), 0)
            << where << ", step " << step << ": " << a << " against " << b;
      }
      if (leaving->in_pair() || step % 4 != 0) continue;
      test::expect_same_bits(*leaving, *reference, where + ", step " + std::to_string(step));
    }
  }
}

// The blocks of the other bitwise comparisons (test::bitwise_two_level_cases), longer along x:
// the sweeps leave whole lines of a row only (8 nodes in double, 16 in float), so the deep
// nodes must span some (the block's 28 coarse cells give 25 deep nodes along x).
const std::vector<Case>& cases() {
  static const std::vector<Case> all{
      {"long block on the ground", {80, 20, 36}, {8, -4, 14}, {56, 14, 10}, CollisionKind::bgk},
      {"long block in the middle", {80, 24, 40}, {10, 6, 14}, {56, 12, 12}, CollisionKind::trt},
  };
  return all;
}

}  // namespace

TEST(TwoLevelUnswept, SameBitsAsEveryNodeSweptDouble) {
  for (const Case& c : cases()) compare<double>(c);
}

TEST(TwoLevelUnswept, SameBitsAsEveryNodeSweptFloat) { compare<float>(cases()[1]); }
