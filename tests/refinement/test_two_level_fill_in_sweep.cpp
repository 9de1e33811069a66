// The two-level grid with the fine block's interface layer written by the second fine sweep
// as it goes (TwoLevelGrid::step, Level::step's PlaneWork; the default in place) against the
// same grid filling the layer after each fine sub-step (set_fill_in_sweep(false)), the order
// the rest of the suite checks against analytic solutions and published data. The layer's
// values are the same numbers written at another moment, so both levels must agree to the
// last bit: on every rank grid of 1 to 4 ranks, for a block in the middle (its layer behind
// the sweep), one on a z wall (the wall plane at the end) and one on the y ground wall with a
// body force (all of it at the end), BGK and TRT, double and float; with a callback between
// the sub-steps that forces interior fine nodes as the immersed boundary does, and one that
// asks for the layer first (complete_interface_layer) and changes a node of it.
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "support/two_level_cases.hpp"

using namespace winglbm;

namespace {

struct Case {
  std::string name;
  Index3 domain, origin, extent;
  CollisionKind collision;
  bool body_force;
};

template <class T>
std::unique_ptr<TwoLevelGrid<T>> make_grid(const Case& c, const Index3& requested) {
  const std::array<double, 3> g =
      c.body_force ? std::array<double, 3>{2e-6, 1e-6, -1e-6} : std::array<double, 3>{0, 0, 0};
  return test::make_wavy_two_level_grid<T>(c.domain, c.origin, c.extent, c.collision, g, requested);
}

// Between the fine sub-steps: a small change of the fine nodes on the global line x = y =
// 3 (inside the block, two nodes clear of its interface layer, like the immersed boundary's
// points), and with `layer`, after complete_interface_layer(), of the layer's nodes on the
// line x = 0, y = 3.
template <class T>
void force(TwoLevelGrid<T>& grid, int substep, bool layer) {
  if (layer) grid.complete_interface_layer();
  Level<T>& fine = grid.fine();
  const Decomposition& d = fine.decomposition();
  const PopulationSlots at = fine.slots();
  T* data = fine.populations().component(0);
  for (int z = 2; z < d.global[2] - 2; ++z)
    for (int x : {0, 3}) {
      if (x == 0 && !layer) continue;
      const Index3 q{x, 3, z};
      bool mine = true;
      for (int a = 0; a < 3; ++a) mine = mine && q[a] >= d.box.lo[a] && q[a] < d.box.hi[a];
      if (!mine) continue;
      const std::int64_t node =
          fine.populations().index(q[0] - d.box.lo[0], q[1] - d.box.lo[1], q[2] - d.box.lo[2]);
      for (int i = 0; i < d3q15::Q; ++i)
        data[at.at[i] + node] +=
            T(1e-5 * substep * d3q15::E[i] * (d3q15::cx[i] + 0.5 * d3q15::cz[i]));
    }
}

template <class T>
void compare(const Case& c, bool layer) {
  for (const Index3& grid : test::rank_grids(test::world_size())) {
    const std::string where = c.name + (layer ? ", layer changed" : "") + ", rank grid " +
                              std::to_string(grid[0]) + "x" + std::to_string(grid[1]) + "x" +
                              std::to_string(grid[2]);
    auto in_sweep = make_grid<T>(c, grid);
    auto after = make_grid<T>(c, grid);
    after->set_fill_in_sweep(false);
    for (int step = 1; step <= 6; ++step) {
      in_sweep->step([&](int s) { force(*in_sweep, s, layer); });
      after->step([&](int s) { force(*after, s, layer); });
      if (step % 3 != 0) continue;
      test::expect_same_bits(*in_sweep, *after, where + ", step " + std::to_string(step));
    }
  }
}

const std::vector<Case>& cases() {
  static const std::vector<Case> all{
      {"block in the middle", {24, 24, 40}, {8, 6, 14}, {8, 12, 12}, CollisionKind::trt, false},
      // the block's bottom on the z = 0 wall: its wall plane is written after the walls
      {"block on a z wall", {24, 20, 36}, {6, 4, -4}, {12, 10, 14}, CollisionKind::bgk, false},
      // the ground-effect block on the y wall, with a body force: the whole layer at the end
      {"block on the ground", {24, 20, 36}, {6, -4, 14}, {12, 14, 10}, CollisionKind::bgk, true},
  };
  return all;
}

}  // namespace

TEST(TwoLevelFillInSweep, SameBitsAsFillingAfterEachSubstepDouble) {
  for (const Case& c : cases())
    for (bool layer : {false, true}) compare<double>(c, layer);
}

TEST(TwoLevelFillInSweep, SameBitsAsFillingAfterEachSubstepFloat) {
  compare<float>(cases()[0], false);
  compare<float>(cases()[1], true);
}
