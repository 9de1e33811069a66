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

#include "support/two_level_cases.hpp"

using namespace winglbm;

namespace {

using Case = test::TwoLevelCase;

template <class T>
void compare(const Case& c) {
  for (const Index3& grid : test::rank_grids(test::world_size())) {
    const std::string where = test::case_where(c, grid);
    auto paired = test::make_case_grid<T>(c, grid);
    auto reference = test::make_case_grid<T>(c, grid);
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
      test::expect_same_bits(*paired, *reference, where + ", step " + std::to_string(step));
    }
  }
}

const std::vector<Case>& cases() { return test::bitwise_two_level_cases(); }

}  // namespace

TEST(TwoLevelPair, SameBitsAsStepByStepDouble) {
  for (const Case& c : cases()) compare<double>(c);
}

TEST(TwoLevelPair, SameBitsAsStepByStepFloat) { compare<float>(cases()[0]); }
