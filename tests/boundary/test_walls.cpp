// Walls::apply (boundary/walls.hpp) on hand-made populations, on every rank's box of a
// decomposed level. Reference: the paper's wall rule evaluated in the test, node by node, from
// a copy of the field taken before apply: at a node on a wall face every population i whose
// source x - c_i lies beyond a wall takes f_opp(i) of the same node, eq. (A.19); where the
// partner's source x + c_i lies beyond a wall too (edges, corners), it takes the partner this
// node pushed out, found at the ghost x - c_i; then the slip velocity u* = sum c_i f_i of
// eq. (A.6) is cancelled by the force g = -u* of eq. (A.9), f_i += 3 E_i c_i . g. Nodes that
// are not on a wall face, and every ghost, are left alone.
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>

#include "support/mpi_world.hpp"
#include "winglbm/boundary/walls.hpp"
#include "winglbm/lattice/d3q15.hpp"

using namespace winglbm;

namespace {

// A value in (0.01, 0.11) that differs from node to node and population to population.
double hashed(const Index3& g, int i) {
  const unsigned h = unsigned(g[0] * 73856093) ^ unsigned(g[1] * 19349663) ^
                     unsigned(g[2] * 83492791) ^ unsigned(i * 2654435761u);
  return 0.01 + 0.1 * double(h % 100003) / 100003.0;
}

void check_walls(const Index3& global, const std::array<bool, 3>& periodic, const WallFaces& wall) {
  using namespace d3q15;
  const Decomposition dec(MPI_COMM_WORLD, global, periodic,
                          choose_rank_grid(test::world_size(), global, {0, 0, 0}));
  const Index3 n{dec.box.size(0), dec.box.size(1), dec.box.size(2)};
  Field<double> f(Q, n), before(Q, n);
  const Box padded{{-1, -1, -1}, {n[0] + 1, n[1] + 1, n[2] + 1}};
  for (int i = 0; i < Q; ++i)
    for_each_node(padded, [&](int x, int y, int z) {
      const Index3 g{dec.box.lo[0] + x, dec.box.lo[1] + y, dec.box.lo[2] + z};
      f(i, x, y, z) = before(i, x, y, z) = hashed(g, i);
    });
  const Walls<double> walls(dec, f, wall);
  walls.apply(f);

  auto beyond_wall = [&](const Index3& g) {
    for (int a = 0; a < 3; ++a)
      if ((wall[a][0] && g[a] < 0) || (wall[a][1] && g[a] >= global[a])) return true;
    return false;
  };
  std::size_t wall_nodes = 0;
  double worst = 0;
  for_each_node(padded, [&](int x, int y, int z) {
    const Index3 g{dec.box.lo[0] + x, dec.box.lo[1] + y, dec.box.lo[2] + z};
    const bool owned = x >= 0 && y >= 0 && z >= 0 && x < n[0] && y < n[1] && z < n[2];
    double expected[Q];
    bool refilled = false;
    for (int i = 0; i < Q; ++i) {
      expected[i] = before(i, x, y, z);
      if (!owned) continue;
      if (!beyond_wall({g[0] - cx[i], g[1] - cy[i], g[2] - cz[i]})) continue;
      refilled = true;
      expected[i] = beyond_wall({g[0] + cx[i], g[1] + cy[i], g[2] + cz[i]})
                        ? before(opposite[i], x - cx[i], y - cy[i], z - cz[i])
                        : before(opposite[i], x, y, z);
    }
    if (refilled) {
      ++wall_nodes;
      double u[3] = {0, 0, 0};
      for (int i = 0; i < Q; ++i)
        for (int a = 0; a < 3; ++a) u[a] += c(i, a) * expected[i];
      for (int i = 0; i < Q; ++i)
        expected[i] -= 3 * E[i] * (cx[i] * u[0] + cy[i] * u[1] + cz[i] * u[2]);
      // The slip force leaves the wall node at rest.
      double v[3] = {0, 0, 0};
      for (int i = 0; i < Q; ++i)
        for (int a = 0; a < 3; ++a) v[a] += c(i, a) * f(i, x, y, z);
      for (int a = 0; a < 3; ++a) EXPECT_NEAR(v[a], 0.0, 1e-15);
    }
    for (int i = 0; i < Q; ++i) {
      if (!refilled) {
        ASSERT_EQ(f(i, x, y, z), expected[i])
            << "a node off the walls changed: " << x << " " << y << " " << z;
      }
      worst = std::max(worst, std::abs(f(i, x, y, z) - expected[i]));
    }
  });
  EXPECT_LE(worst, 1e-15);
  EXPECT_EQ(walls.owned_wall_nodes(), wall_nodes);
  // The fluid box is the owned box less the wall layers this rank holds.
  for (int a = 0; a < 3; ++a) {
    EXPECT_EQ(walls.fluid_box().lo[a], wall[a][0] && dec.box.lo[a] == 0 ? 1 : 0);
    EXPECT_EQ(walls.fluid_box().hi[a], wall[a][1] && dec.box.hi[a] == global[a] ? n[a] - 1 : n[a]);
  }
}

}  // namespace

TEST(Walls, ClosedBoxFacesEdgesAndCorners) {
  const std::array<bool, 3> closed{false, false, false};
  WallFaces all{};
  for (auto& a : all) a = {true, true};
  check_walls({7, 6, 8}, closed, all);
}

TEST(Walls, PaperBoundariesXPeriodic) {
  WallFaces w{};
  w[1] = {true, true};
  w[2] = {true, true};
  check_walls({6, 7, 8}, {true, false, false}, w);
}

TEST(Walls, OnlyTheMarkedFaces) {
  // A fine block's level: the low z face is a wall (the ground), the others are interfaces.
  WallFaces w{};
  w[2][0] = true;
  check_walls({8, 6, 7}, {false, false, false}, w);
}

TEST(Walls, RowsLongerThanAVectorOfNodes) {
  // Rows of more than simd::lanes wall nodes alike: apply() takes them a vector at a time
  // (the boxes above are too short for that), with the face edges and corners between.
  WallFaces w{};
  w[1] = {true, true};
  w[2] = {true, true};
  check_walls({21, 13, 11}, {true, false, false}, w);
  const std::array<bool, 3> closed{false, false, false};
  WallFaces all{};
  for (auto& a : all) a = {true, true};
  check_walls({19, 10, 12}, closed, all);
}
