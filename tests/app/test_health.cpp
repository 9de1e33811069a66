// The run's health check (app/health.hpp) against the node-by-node reference built here from
// the state gathered on rank 0: the fastest node and its speed from each node's moments
// (Level::moments_at, eq. (A.6)), the mass as the sum of every population, the first
// non-finite node in (level, z, y, x) order, and the nodes under a finer level skipped for
// speed and faults. The row of 13 nodes leaves a tail after the check's eight-node vectors.
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <limits>
#include <vector>

#include "support/gather.hpp"
#include "support/mpi_world.hpp"
#include "winglbm/app/health.hpp"

using namespace winglbm;

namespace {

LevelSpec spec_of(const Index3& nodes) {
  LevelSpec spec;
  spec.nodes = nodes;
  spec.periodic = {true, false, false};
  spec.streaming = Streaming::aa;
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
  for (double v : f) r.mass += v;
  double best = -1;
  for (int z = 0; z < s.nodes[2]; ++z)
    for (int y = 0; y < s.nodes[1]; ++y)
      for (int x = 0; x < s.nodes[0]; ++x) {
        if (covered(x, y, z)) continue;
        const std::size_t k = s.at(x, y, z);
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
  // A fault under the fine level is not named (the restriction overwrites it), but the mass
  // it carries is not finite.
  set_population(coarse, {4, 3, 4}, std::numeric_limits<double>::quiet_NaN());
  const FlowHealth h =
      flow_health<double>({{"coarse", &coarse, cp}, {"fine", &fine, fp}}, MPI_COMM_WORLD);
  EXPECT_FALSE(h.finite);
  EXPECT_TRUE(h.first_non_finite.level.empty());
  set_population(coarse, {4, 3, 4}, 1.0 / 30);  // back to finite
  const FlowHealth g =
      flow_health<double>({{"coarse", &coarse, cp}, {"fine", &fine, fp}}, MPI_COMM_WORLD);
  EXPECT_TRUE(g.finite);
  if (test::world_rank() != 0) return;
  EXPECT_LT(g.max_speed, 0.1);  // not the fast coarse node under the fine level
  ASSERT_GT(ref_coarse.max_speed, 1.2 * ref_fine.max_speed);
  EXPECT_NEAR(g.max_speed, ref_coarse.max_speed, 1e-14);
  EXPECT_EQ(g.fastest.level, "coarse");
  EXPECT_EQ(g.fastest.node, ref_coarse.fastest);
}
