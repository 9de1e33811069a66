// PopulationHalo (parallel/population_halo.hpp) on every rank grid of 1, 2 and 4 ranks, for a
// fully periodic box, the paper's boundaries (x periodic, walls on y and z) and a closed box.
// Reference: the push-streaming rule itself, evaluated node by node in the test. A ghost node
// G that an owned node streamed population i into (G - c_i owned by this rank) holds
// value(wrap(G), i); every other ghost holds a poison value and every owned population a
// sentinel. After the exchange, population i of each owned node P must hold value(P, i)
// exactly when its source P - c_i lies outside this rank's box but inside the domain (after
// wrapping on periodic axes), and keep its sentinel otherwise (its source is this rank's own
// node, or lies beyond a wall); the ghost layer is only read.
#include <gtest/gtest.h>
#include <mpi.h>

#include <string>

#include "support/mpi_world.hpp"
#include "winglbm/lattice/d3q15.hpp"
#include "winglbm/parallel/population_halo.hpp"

using namespace winglbm;

namespace {

// Distinct for every global node and population of the box below, exact in float.
double value(const Index3& g, int i) {
  return 1 + i + 16.0 * (g[0] + 100.0 * (g[1] + 100.0 * g[2]));
}
constexpr double sentinel = -7;

template <class T>
void check_halo(const Index3& global, const std::array<bool, 3>& periodic, const Index3& grid) {
  using namespace d3q15;
  const Decomposition dec(MPI_COMM_WORLD, global, periodic, grid);
  const Index3 n{dec.box.size(0), dec.box.size(1), dec.box.size(2)};
  Field<T> f(Q, n);
  auto is_owned = [&](const Index3& l) {
    for (int a = 0; a < 3; ++a)
      if (l[a] < 0 || l[a] >= n[a]) return false;
    return true;
  };
  auto wrap = [&](Index3 g, bool& outside) {
    outside = false;
    for (int a = 0; a < 3; ++a) {
      if (g[a] >= 0 && g[a] < global[a]) continue;
      if (periodic[a])
        g[a] = (g[a] + global[a]) % global[a];
      else
        outside = true;
    }
    return g;
  };
  const Box padded{{-1, -1, -1}, {n[0] + 1, n[1] + 1, n[2] + 1}};
  for (int i = 0; i < Q; ++i)
    for_each_node(padded, [&](int x, int y, int z) {
      const Index3 l{x, y, z}, source{x - cx[i], y - cy[i], z - cz[i]};
      bool outside = false;
      const Index3 g = wrap({dec.box.lo[0] + x, dec.box.lo[1] + y, dec.box.lo[2] + z}, outside);
      if (is_owned(l))
        f(i, x, y, z) = T(sentinel);
      else if (is_owned(source) && !outside)
        f(i, x, y, z) = T(value(g, i));
      else
        f(i, x, y, z) = T(-1000 - dec.rank - 100 * i);  // poison: never to be moved
    });
  Field<T> before(Q, n);
  for (int i = 0; i < Q; ++i)
    for_each_node(padded, [&](int x, int y, int z) { before(i, x, y, z) = f(i, x, y, z); });

  PopulationHalo<T> halo(dec, f);
  halo.exchange(f);

  const std::string where = "rank grid " + std::to_string(grid[0]) + "x" + std::to_string(grid[1]) +
                            "x" + std::to_string(grid[2]) + ", rank " + std::to_string(dec.rank);
  int wrong = 0, moved = 0;
  for (int i = 0; i < Q; ++i)
    for_each_node(padded, [&](int x, int y, int z) {
      const Index3 l{x, y, z}, source{x - cx[i], y - cy[i], z - cz[i]};
      if (!is_owned(l)) {
        if (f(i, x, y, z) != before(i, x, y, z)) ++wrong;  // ghosts are only read
        return;
      }
      bool outside = false;
      wrap({dec.box.lo[0] + source[0], dec.box.lo[1] + source[1], dec.box.lo[2] + source[2]},
           outside);
      const Index3 g{dec.box.lo[0] + x, dec.box.lo[1] + y, dec.box.lo[2] + z};
      const double expected = is_owned(source) || outside ? sentinel : value(g, i);
      if (expected != sentinel) ++moved;
      if (double(f(i, x, y, z)) != expected) {
        if (++wrong <= 5)
          ADD_FAILURE() << where << ": population " << i << " at (" << g[0] << ", " << g[1] << ", "
                        << g[2] << ") is " << f(i, x, y, z) << ", expected " << expected;
      }
    });
  EXPECT_EQ(wrong, 0) << where;
  // Something crossed a box face unless one rank holds a closed box.
  const bool closed = !periodic[0] && !periodic[1] && !periodic[2];
  if (!(closed && dec.size == 1)) {
    EXPECT_GT(moved, 0) << where;
  }
}

template <class T>
void check_all_rank_grids() {
  const int size = test::world_size();
  const Index3 global{9, 8, 8};
  const std::array<std::array<bool, 3>, 3> periodicities{
      {{true, true, true}, {true, false, false}, {false, false, false}}};
  for (const auto& periodic : periodicities)
    for (int px = 1; px <= size; ++px)
      for (int py = 1; py <= size / px; ++py) {
        if (size % (px * py)) continue;
        check_halo<T>(global, periodic, {px, py, size / (px * py)});
      }
}

}  // namespace

TEST(PopulationHalo, MovesExactlyTheStreamedGhostsDouble) { check_all_rank_grids<double>(); }
TEST(PopulationHalo, MovesExactlyTheStreamedGhostsFloat) { check_all_rank_grids<float>(); }
