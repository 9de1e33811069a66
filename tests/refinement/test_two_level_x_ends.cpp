// The two-level grid handing its fills' x-face layer nodes to the next fine sweep in registers
// (fill 1's to fine step 2, fill 2's past the step to the next step's fine step 1, tapped;
// TwoLevelGrid::set_hand_x_ends, CoarseToFine::x_ends, lbm/row_ends.hpp) against the same grid
// storing them first (the fill as it always was, the order the rest of the suite checks against
// analytic solutions and published data). A slot of the in-place state is read by its own
// node's relaxation only, so both levels must agree to the last bit after every step: on every
// rank grid of 1 to 4 ranks (ranks along x give rows with one handed end or none), with the
// paper's boundaries, a block on the ground wall (wall and interface faces meeting) and one in
// the middle, a body force, BGK and TRT, double and float, a callback between the sub-steps
// that changes the fine level away from the layer, as the immersed boundary does, and a step
// whose first sweep takes the kinetic energy from the held nodes.
#include <gtest/gtest.h>
#include <mpi.h>

#include <memory>
#include <string>
#include <vector>

#include "support/two_level_cases.hpp"

using namespace winglbm;

namespace {

using Case = test::TwoLevelCase;

// Scales the populations of a node in the middle of this rank's fine box (none of the layer's),
// like a forcing step: after sub-step 1 in the first half of the run, after 2 in the second.
template <class T>
void nudge(TwoLevelGrid<T>& g, int step, int substep) {
  if ((step <= 3) != (substep == 1)) return;
  Level<T>& fine = g.fine();
  const Index3 n = fine.populations().interior();
  for (int i = 0; i < d3q15::Q; ++i)
    fine.population(i, n[0] / 2, n[1] / 2, n[2] / 2) *= T(1 + 1e-3 * (i + 1));
}

template <class T>
void compare(const Case& c) {
  for (const Index3& grid : test::rank_grids(test::world_size())) {
    const std::string where = c.name + ", rank grid " + std::to_string(grid[0]) + "x" +
                              std::to_string(grid[1]) + "x" + std::to_string(grid[2]);
    auto handed = test::make_wavy_two_level_grid<T>(c.domain, c.origin, c.extent, c.collision,
                                                    {2e-6, 1e-6, -1e-6}, grid);
    auto stored = test::make_wavy_two_level_grid<T>(c.domain, c.origin, c.extent, c.collision,
                                                    {2e-6, 1e-6, -1e-6}, grid);
    stored->set_hand_x_ends(false);
    for (int step = 1; step <= 6; ++step) {
      const std::string at = where + ", step " + std::to_string(step);
      if (step == 5) {  // taken by fine step 1, from the held nodes
        handed->measure_energy_in_next_step();
        stored->measure_energy_in_next_step();
      }
      handed->step([&](int s) { nudge(*handed, step, s); });
      stored->step([&](int s) { nudge(*stored, step, s); });
      // Held past the step, unless something read the fine level (the comparisons below).
      EXPECT_TRUE(handed->holds_x_ends()) << at;
      EXPECT_FALSE(stored->holds_x_ends()) << at;
      if (step == 5) {
        const double a = handed->swept_energy(), b = stored->swept_energy();
        EXPECT_EQ(a, b) << at;
      }
      // Not every step: reading stores the held nodes, and steps 1 -> 2, 4 -> 5 and 5 -> 6
      // take them from registers.
      if (step == 3 || step == 6) test::expect_same_bits(*handed, *stored, at);
    }
  }
}

const std::vector<Case>& cases() { return test::bitwise_two_level_cases(); }

}  // namespace

TEST(TwoLevelXEnds, SameBitsAsStoringThemDouble) {
  for (const Case& c : cases()) compare<double>(c);
}

TEST(TwoLevelXEnds, SameBitsAsStoringThemFloat) { compare<float>(cases()[0]); }

// The test's own check: the block's x faces have nodes to hand on every rank grid's ranks that
// own an x face of the block (else the comparison above would compare two stored fills).
TEST(TwoLevelXEnds, TheBlockHasNodesToHand) {
  const Case& c = cases()[1];
  auto g = test::make_wavy_two_level_grid<double>(c.domain, c.origin, c.extent, c.collision,
                                                  {0, 0, 0}, {1, 0, 0});
  long local = long(g->coarse_to_fine().x_ends().values.size()), total = 0;
  MPI_Allreduce(&local, &total, 1, MPI_LONG, MPI_SUM, MPI_COMM_WORLD);
  // 2 x faces of (fine y nodes - 2) x (fine z nodes - 2) nodes outside the y and z faces
  const Index3 n = g->block().fine_nodes();
  EXPECT_EQ(total, long(2) * (n[1] - 2) * (n[2] - 2) * RowEnds<double>::stride);
}
