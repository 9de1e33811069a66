// The run's health check (app/health.hpp) against the node-by-node reference built here from
// the state gathered on rank 0: the fastest node and its speed from each node's moments
// (Level::moments_at, eq. (A.6)), the mass as the sum of every population, the first
// non-finite node in (level, z, y, x) order, and the nodes under a finer level skipped for
// speed and faults. The row of 13 nodes leaves a tail after the check's eight-node vectors.
// The check taken by a step's sweeps is the separate pass over the same state, bitwise.
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "support/gather.hpp"
#include "support/mpi_world.hpp"
#include "winglbm/app/health.hpp"
#include "winglbm/refinement/two_level_grid.hpp"

using namespace winglbm;

namespace {

LevelSpec spec_of(const Index3& nodes, Streaming streaming = Streaming::aa) {
  LevelSpec spec;
  spec.nodes = nodes;
  spec.periodic = {true, false, false};
  spec.streaming = streaming;
  spec.rank_grid = choose_rank_grid(test::world_size(), spec.nodes, {0, 0, 0});
  return spec;
}

// A smooth flow of speeds up to about `scale` x 0.04 with one fast node at global `fast`
// (u_x = 0.2 there).
void start(Level<double>& level, const Index3& fast, double scale = 1) {
  level.set_equilibrium([&](int gx, int gy, int gz) {  // global node indices
    const bool is_fast = Index3{gx, gy, gz} == fast;
    return d3q15::Moments{1.0 / 3 + 1e-4 * gz,
                          is_fast ? 0.2 : scale * 0.03 * std::sin(0.5 * gx + gy),
                          scale * 0.02 * std::cos(0.3 * gz), scale * 0.01 * std::sin(0.7 * gy)};
  });
}

// f_0 of the node at global `g` set to `v`, on the rank that owns it.
void set_population(Level<double>& level, const Index3& g, double v) {
  const Box& box = level.decomposition().box;
  if (g[0] < box.lo[0] || g[0] >= box.hi[0] || g[1] < box.lo[1] || g[1] >= box.hi[1] ||
      g[2] < box.lo[2] || g[2] >= box.hi[2])
    return;
  level.population(0, g[0] - box.lo[0], g[1] - box.lo[1], g[2] - box.lo[2]) = v;
}

struct Reference {
  double max_speed = 0, mass = 0;
  Index3 fastest{0, 0, 0};
};

// Rank 0's node-by-node answer over the gathered state, skipping the nodes `covered` says.
template <class Covered>
Reference reference(const Level<double>& level, Covered&& covered) {
  const test::GlobalState s = test::gather_state(level);
  const std::vector<double> f = test::gather_populations(level);
  Reference r;
  if (test::world_rank() != 0) return r;
  double best = -1;
  for (int z = 0; z < s.nodes[2]; ++z)
    for (int y = 0; y < s.nodes[1]; ++y)
      for (int x = 0; x < s.nodes[0]; ++x) {
        if (covered(x, y, z)) continue;
        const std::size_t k = s.at(x, y, z);
        for (int i = 0; i < d3q15::Q; ++i) r.mass += f[k * d3q15::Q + i];
        const double u2 = s.ux[k] * s.ux[k] + s.uy[k] * s.uy[k] + s.uz[k] * s.uz[k];
        if (u2 > best) {
          best = u2;
          r.fastest = {x, y, z};
        }
      }
  r.max_speed = std::sqrt(best);
  return r;
}

}  // namespace

TEST(FlowHealth, FastestNodeSpeedAndMassAreTheNodeByNodeOnes) {
  Level<double> level(MPI_COMM_WORLD, spec_of({13, 9, 11}));
  const Index3 fast{12, 4, 7};  // the last node of its row: in the tail after the vectors
  start(level, fast);
  // At the start (the fast node stands out) and after three steps (the in-place storage at its
  // other parity, the fast node spread into its neighbours).
  for (int steps : {0, 3}) {
    for (int s = 0; s < steps; ++s) level.step();
    const Reference ref = reference(level, [](int, int, int) { return false; });
    const FlowHealth h = flow_health<double>({{"fine", &level, LevelPlacement{}}}, MPI_COMM_WORLD);
    EXPECT_TRUE(h.finite);
    if (test::world_rank() != 0) continue;
    EXPECT_NEAR(h.max_speed, ref.max_speed, 1e-14 * ref.max_speed) << steps << " steps";
    EXPECT_EQ(h.fastest.node, ref.fastest) << steps << " steps";
    EXPECT_EQ(h.fastest.level, "fine");
    EXPECT_NEAR(h.mass, ref.mass, 1e-13 * ref.mass) << steps << " steps";
    if (steps == 0) {
      EXPECT_GT(h.max_speed, 0.2);  // u_x = 0.2 and the smooth flow's u_y, u_z
      EXPECT_EQ(h.fastest.node, fast);
    }
  }
}

TEST(FlowHealth, FirstNonFiniteNodeInScanOrder) {
  Level<double> level(MPI_COMM_WORLD, spec_of({13, 9, 11}));
  start(level, {3, 3, 3});
  // Two faults: the one earlier in (z, y, x) order is named, whichever rank holds it.
  set_population(level, {9, 2, 8}, std::numeric_limits<double>::infinity());
  set_population(level, {2, 6, 4}, std::numeric_limits<double>::quiet_NaN());
  const FlowHealth h = flow_health<double>({{"fine", &level, LevelPlacement{}}}, MPI_COMM_WORLD);
  EXPECT_FALSE(h.finite);
  EXPECT_EQ(h.first_non_finite.node, (Index3{2, 6, 4}));
  EXPECT_EQ(h.first_non_finite.level, "fine");
}

TEST(FlowHealth, NodesUnderTheFinerLevelAreSkipped) {
  // Coarse nodes at spacing 2 from 0; the fine level's 9 x 9 x 9 nodes from (6, 4, 6) cover
  // coarse nodes 3 .. 7 in x, 2 .. 6 in y, 3 .. 7 in z.
  Level<double> coarse(MPI_COMM_WORLD, spec_of({13, 9, 11}));
  Level<double> fine(MPI_COMM_WORLD, spec_of({9, 9, 9}));
  const LevelPlacement cp{{0, 0, 0}, 2.0}, fp{{6, 4, 6}, 1.0};
  start(coarse, {5, 4, 5});        // under the fine level: skipped
  start(fine, {-1, -1, -1}, 0.5);  // slower than the coarse level's uncovered nodes
  const auto covered = [](int x, int y, int z) {
    return x >= 3 && x <= 7 && y >= 2 && y <= 6 && z >= 3 && z <= 7;
  };
  const Reference ref_coarse = reference(coarse, covered);
  const Reference ref_fine = reference(fine, [](int, int, int) { return false; });
  // A fault under the fine level is left out altogether (the restriction overwrites it): the
  // flow counts as sound, and the mass is that of the other nodes.
  set_population(coarse, {4, 3, 4}, std::numeric_limits<double>::quiet_NaN());
  const FlowHealth g =
      flow_health<double>({{"coarse", &coarse, cp}, {"fine", &fine, fp}}, MPI_COMM_WORLD);
  EXPECT_TRUE(g.finite);
  EXPECT_TRUE(g.first_non_finite.level.empty());
  if (test::world_rank() == 0) {
    EXPECT_NEAR(g.mass, ref_coarse.mass + ref_fine.mass, 1e-13 * g.mass);
  }
  if (test::world_rank() != 0) return;
  EXPECT_LT(g.max_speed, 0.1);  // not the fast coarse node under the fine level
  ASSERT_GT(ref_coarse.max_speed, 1.2 * ref_fine.max_speed);
  EXPECT_NEAR(g.max_speed, ref_coarse.max_speed, 1e-14);
  EXPECT_EQ(g.fastest.level, "coarse");
  EXPECT_EQ(g.fastest.node, ref_coarse.fastest);
}

namespace {

std::uint64_t bits(double v) {
  std::uint64_t b = 0;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

void expect_same(const FlowHealth& swept, const FlowHealth& separate, const std::string& what) {
  EXPECT_EQ(swept.finite, separate.finite) << what;
  EXPECT_EQ(bits(swept.mass), bits(separate.mass)) << what;  // to the last bit (NaN too)
  EXPECT_EQ(swept.max_speed, separate.max_speed) << what;
  EXPECT_EQ(swept.fastest.level, separate.fastest.level) << what;
  EXPECT_EQ(swept.fastest.node, separate.fastest.node) << what;
  EXPECT_EQ(swept.first_non_finite.level, separate.first_non_finite.level) << what;
  EXPECT_EQ(swept.first_non_finite.node, separate.first_non_finite.node) << what;
}

}  // namespace

// Level::step with a health request reads each row just before its kernel (in the halo
// overlap's order on several ranks: boundary rows first): the same answer as the pass over
// the state it started from, both storages, both parities of the in-place one, with a fault.
TEST(FlowHealth, SweptCheckIsTheSeparatePassBitwise) {
  for (Streaming streaming : {Streaming::aa, Streaming::two_array}) {
    Level<double> level(MPI_COMM_WORLD, spec_of({13, 9, 11}, streaming));
    start(level, {5, 4, 6});
    const std::vector<LevelView<double>> views{{"fine", &level, LevelPlacement{}}};
    for (int s = 0; s < 4; ++s) {
      if (s == 3) set_population(level, {7, 3, 2}, std::numeric_limits<double>::quiet_NaN());
      const FlowHealth separate = flow_health(views, MPI_COMM_WORLD);
      level.measure_health_in_next_step(health_covers(views).at(0));
      level.step();
      const FlowHealth swept =
          agreed_health(views, {level.swept_health().summary()}, MPI_COMM_WORLD);
      const std::string what = std::string(streaming == Streaming::aa ? "aa" : "two arrays") +
                               ", step " + std::to_string(s);
      expect_same(swept, separate, what);
      if (s == 3) {
        EXPECT_EQ(swept.first_non_finite.node, (Index3{7, 3, 2})) << what;
      }
    }
  }
}

// The same on the two-level grid: the coarse level's sweep with its nodes under the block left
// out, the fine level's first fine step.
TEST(FlowHealth, SweptCheckOnTwoLevelsIsTheSeparatePassBitwise) {
  const BlockGeometry block =
      place_block({32, 32, 32}, {false, false, false}, {8, 8, 8}, {16, 16, 16});
  TwoLevelGrid<double> grid(MPI_COMM_WORLD,
                            make_two_level_spec(block, 0.6, {0, 0, 0}, test::world_size()));
  grid.set_equilibrium([](int x, int y, int z) {
    return d3q15::Moments{1.0 / 3, 0.02 * std::sin(0.2 * x + 0.1 * z), 0.01 * std::cos(0.3 * y),
                          0.015 * std::sin(0.25 * z)};
  });
  const auto& fixed = std::as_const(grid);
  const std::array<double, 3> o{double(block.origin[0]), double(block.origin[1]),
                                double(block.origin[2])};
  const std::vector<LevelView<double>> views{
      {"coarse", &fixed.coarse_as_swept(), LevelPlacement{{0, 0, 0}, 2.0}},
      {"fine", &fixed.fine(), LevelPlacement{o, 1.0}}};
  for (int s = 0; s < 3; ++s) {
    const FlowHealth separate = flow_health(views, MPI_COMM_WORLD);
    std::vector<std::vector<AxisCover>> covers = health_covers(views);
    EXPECT_FALSE(covers[0].empty());  // the coarse level has the fine one over it
    EXPECT_TRUE(covers[1].empty());
    grid.measure_health_in_next_step(std::move(covers[0]), std::move(covers[1]));
    grid.step({});
    const FlowHealth swept = agreed_health(
        views,
        {fixed.coarse_as_swept().swept_health().summary(), fixed.fine().swept_health().summary()},
        MPI_COMM_WORLD);
    expect_same(swept, separate, "coarse step " + std::to_string(s));
  }
}
