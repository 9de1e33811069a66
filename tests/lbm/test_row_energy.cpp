// The kinetic energy taken by the time step's sweep (Level::measure_energy_in_next_step,
// lbm/row_energy.hpp) is, to the last bit, the separate pass over the state the step started
// from, on one level (walls, both storages, whose in-place sweep overwrites each row as it
// goes, double and float) and on the two-level grid (the BlockGeometry weights of both levels,
// a block clipped by a wall). The separate pass itself is checked against an independent sum:
// every node's moments (Level::moments_at) and BlockGeometry::fine_weight/coarse_weight node by
// node, in the plain (z, y, x) order, equal to 1e-13 relative (the sums differ in order only).
// Run on 1, 2 and 4 ranks (the sum over ranks is an MPI_Allreduce in both).
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>

#include "winglbm/lbm/level.hpp"
#include "winglbm/refinement/two_level_grid.hpp"

using namespace winglbm;

namespace {

d3q15::Moments flow(int x, int y, int z) {
  return {1.0 / 3 + 1e-4 * std::cos(0.3 * x), 0.03 * std::sin(0.25 * x) * std::sin(0.15 * y),
          0.02 * std::cos(0.2 * x) * std::sin(0.16 * z), 0.02 * std::sin(0.2 * y + 0.1 * z)};
}

double allreduce(double local, MPI_Comm comm) {
  double total = 0;
  MPI_Allreduce(&local, &total, 1, MPI_DOUBLE, MPI_SUM, comm);
  return total;
}

// sum of |u|^2 / 2 node by node, with a weight of the node's global coordinates
template <class T, class Weight>
double node_by_node(const Level<T>& level, Weight&& weight) {
  const Box& box = level.decomposition().box;
  double e = 0;
  for_each_node(Box{{0, 0, 0}, level.populations().interior()}, [&](int x, int y, int z) {
    const d3q15::Moments m = level.moments_at(x, y, z);
    const Index3 g{box.lo[0] + x, box.lo[1] + y, box.lo[2] + z};
    e += weight(g) * 0.5 * (m.ux * m.ux + m.uy * m.uy + m.uz * m.uz);
  });
  return allreduce(e, level.decomposition().comm);
}

template <class T>
void one_level(Streaming streaming) {
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  LevelSpec spec;
  spec.nodes = {19, 14, 13};
  spec.periodic = {true, false, false};  // walls on y and z, their edges
  spec.tau = 0.55;
  spec.streaming = streaming;
  spec.body_force = {1e-6, 0, 0};
  spec.rank_grid = choose_rank_grid(size, spec.nodes, {0, 0, 0});
  Level<T> level(MPI_COMM_WORLD, spec);
  level.set_equilibrium(flow);
  for (int s = 0; s < 7; ++s) {  // both parities of the in-place storage, more than once
    const double before = level.kinetic_energy();
    const double independent = node_by_node(level, [](const Index3&) { return 1.0; });
    EXPECT_NEAR(before, independent, 1e-13 * independent) << "step " << s;
    level.measure_energy_in_next_step();
    level.step();
    const double swept = allreduce(level.swept_energy(), MPI_COMM_WORLD);
    EXPECT_EQ(swept, before) << "step " << s;   // bitwise
    EXPECT_NE(level.kinetic_energy(), before);  // the step changed the state it measured
  }
}

}  // namespace

TEST(RowEnergy, SweptIsTheSeparatePassOnOneLevel) {
  one_level<double>(Streaming::two_array);
  one_level<double>(Streaming::aa);
  one_level<float>(Streaming::two_array);
  one_level<float>(Streaming::aa);
}

namespace {

void two_levels(Streaming streaming) {
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  // A ground-effect block: clipped by the bottom wall (z), interface faces elsewhere.
  const BlockGeometry block =
      place_block({24, 20, 20}, {true, false, false}, {6, 4, -4}, {12, 10, 14});
  TwoLevelSpec spec = make_two_level_spec(block, 0.56, {0, 0, 0}, size);
  spec.coarse.streaming = spec.fine.streaming = streaming;
  TwoLevelGrid<double> grid(MPI_COMM_WORLD, spec);
  grid.set_equilibrium(flow);
  const BlockGeometry& b = grid.block();
  // The coarse nodes with a share of the domain are never restricted ones, so neither sum
  // depends on when the restriction ran.
  const Index3 nc = b.coarse_nodes();
  for_each_node(Box{{0, 0, 0}, nc}, [&](int x, int y, int z) {
    if (b.coarse_weight({x, y, z}) != 0) {
      ASSERT_FALSE(b.is_restricted({x, y, z})) << x << " " << y << " " << z;
    }
  });
  for (int s = 0; s < 5; ++s) {  // both parities of the in-place coarse level
    const double before = grid.kinetic_energy();
    const double independent =
        node_by_node(grid.fine(), [&](const Index3& q) { return b.fine_weight(q); }) +
        node_by_node(grid.coarse(), [&](const Index3& c) { return b.coarse_weight(c); });
    EXPECT_NEAR(before, independent, 1e-13 * independent) << "step " << s;
    grid.measure_energy_in_next_step();
    grid.step();
    EXPECT_EQ(grid.swept_energy(), before) << "step " << s;  // bitwise
  }
}

}  // namespace

TEST(RowEnergy, SweptIsTheSeparatePassOnTwoLevels) {
  two_levels(Streaming::two_array);
  two_levels(Streaming::aa);
}
