// Row ends handed to a sweep (lbm/row_ends.hpp, Level::step's `ends`) against their
// definition: the same values stored in their nodes' slots first (Level::population, the
// accessor every reader of the state uses), then the ordinary step. A slot of the in-place state
// is read by its own node's relaxation only, so both must give every population bitwise the
// same, from either parity (the odd sweep of the two-level grid's second fine step, and the
// even one), on 1, 2 and 4 rank grids (ranks along x put the ends of a rank's rows in the middle
// of the level), with walls and a body force, rows with one end, both or none handed, and on the
// paths that store the values first instead (a step whose sweep computes the rows' moments for
// the kinetic energy, and the two-array sweep).
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <string>
#include <vector>

#include "support/gather.hpp"
#include "support/level_cases.hpp"
#include "support/mpi_world.hpp"
#include "winglbm/lbm/level.hpp"

using namespace winglbm;

namespace {

// Ends for rows chosen by (y + 2 z) % 3: 0 none, 1 the low end only, 2 both; values near the
// wavy state's but not equal to any (each its own).
template <class T>
RowEnds<T> some_ends(const Level<T>& level) {
  const Index3 n = level.populations().interior();
  RowEnds<T> e;
  e.ny = n[1];
  for (auto& side : e.node) side.assign(std::size_t(n[1]) * n[2], -1);
  std::int32_t k = 0;
  for (int z = 0; z < n[2]; ++z)
    for (int y = 0; y < n[1]; ++y) {
      const int kind = (y + 2 * z) % 3;
      for (int side = 0; side < 2; ++side) {
        if (kind == 0 || (kind == 1 && side == 1)) continue;
        e.node[side][std::size_t(y) + std::size_t(n[1]) * z] = k;
        const int x = side == 0 ? 0 : n[0] - 1;
        for (int i = 0; i < RowEnds<T>::stride; ++i)
          e.values.push_back(i < d3q15::Q ? level.population(i, x, y, z) *
                                                T(1 + 0.01 * std::sin(0.7 * k + 0.3 * i))
                                          : T(0));
        ++k;
      }
    }
  return e;
}

template <class T>
void store(Level<T>& level, const RowEnds<T>& e) {
  const Index3 n = level.populations().interior();
  for (int z = 0; z < n[2]; ++z)
    for (int y = 0; y < n[1]; ++y)
      for (int side = 0; side < 2; ++side)
        if (const T* v = e.at(side, y, z))
          for (int i = 0; i < d3q15::Q; ++i)
            level.population(i, side == 0 ? 0 : n[0] - 1, y, z) = v[i];
}

template <class T>
void compare(const test::LevelCase& c, Streaming streaming, bool measure_energy) {
  for (const Index3& grid : test::rank_grids(test::world_size())) {
    const std::string where = c.name + ", rank grid " + std::to_string(grid[0]) + "x" +
                              std::to_string(grid[1]) + "x" + std::to_string(grid[2]) +
                              (measure_energy ? ", with the energy" : "");
    Level<T> handed(MPI_COMM_WORLD, test::level_case_spec(c, grid, streaming));
    Level<T> stored(MPI_COMM_WORLD, test::level_case_spec(c, grid, streaming));
    test::set_wavy_state(handed);
    test::set_wavy_state(stored);
    for (int step = 1; step <= 4; ++step) {
      const RowEnds<T> e = some_ends(handed);
      store(stored, e);
      if (measure_energy) {
        handed.measure_energy_in_next_step();
        stored.measure_energy_in_next_step();
      }
      handed.step({}, nullptr, &e);
      stored.step();
      const auto a = test::gather_populations(handed), b = test::gather_populations(stored);
      if (test::world_rank() == 0) {
        EXPECT_EQ(test::bitwise_differing(a, b), 0u) << where << ", step " << step;
        EXPECT_GT(a.size(), 0u);
      }
      if (measure_energy) {
        EXPECT_EQ(handed.swept_energy(), stored.swept_energy()) << where << ", step " << step;
      }
    }
  }
}

const test::LevelCase kWalls{
    "walls in y and z", {21, 10, 12}, {true, false, false}, CollisionKind::bgk};
const test::LevelCase kTrt{"periodic, TRT", {19, 8, 9}, {true, true, true}, CollisionKind::trt};

}  // namespace

TEST(RowEnds, InPlaceSweepTakesThemAsIfStored) {
  compare<double>(kWalls, Streaming::aa, false);
  compare<double>(kTrt, Streaming::aa, false);
  compare<float>(kWalls, Streaming::aa, false);
}

TEST(RowEnds, StoredFirstWhereTheSweepComputesMoments) {
  compare<double>(kWalls, Streaming::aa, true);
}

TEST(RowEnds, StoredFirstByTheTwoArraySweep) {
  compare<double>(kWalls, Streaming::two_array, false);
}

// The test's own check: values handed but never stored or relaxed would leave the level as the
// step without them; they are not (the handed values differ from the stored ones).
TEST(RowEnds, HandedValuesChangeTheStep) {
  const Index3 grid{1, 1, 1};
  if (test::world_size() != 1) GTEST_SKIP() << "one rank";
  Level<double> handed(MPI_COMM_WORLD, test::level_case_spec(kWalls, grid, Streaming::aa));
  Level<double> plain(MPI_COMM_WORLD, test::level_case_spec(kWalls, grid, Streaming::aa));
  test::set_wavy_state(handed);
  test::set_wavy_state(plain);
  const RowEnds<double> e = some_ends(handed);
  handed.step({}, nullptr, &e);
  plain.step();
  EXPECT_GT(
      test::bitwise_differing(test::gather_populations(handed), test::gather_populations(plain)),
      0u);
}
