// Test support: population fields for the sweep tests (tests/lbm).
#pragma once

#include <algorithm>
#include <cstring>
#include <random>
#include <vector>

#include "winglbm/collision/any.hpp"
#include "winglbm/grid/field.hpp"
#include "winglbm/lattice/d3q15.hpp"
#include "winglbm/lbm/stream_collide.hpp"

namespace winglbm::test {

// Every slot (ghosts and padding too) near E_i, with +-20 % noise.
template <class T>
void fill_random(Field<T>& f, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> noise(-0.02, 0.02);
  for (int i = 0; i < d3q15::Q; ++i) {
    T* c = f.component(i);
    for (std::int64_t k = 0; k < f.stride(); ++k) c[k] = T(d3q15::E[i] * (1.0 + noise(rng) * 10));
  }
}

// f^eq of a node-dependent p and a uniform u on the owned nodes: with tau = 1 the
// post-collision populations are these, so a test can follow each one as it streams.
inline void set_marked_equilibrium(Field<double>& f) {
  for_each_node(Box{{0, 0, 0}, f.interior()}, [&](int x, int y, int z) {
    const double p = 1.0 / 3 + 0.001 * (x + 10 * y + 100 * z);
    for (int i = 0; i < d3q15::Q; ++i)
      f(i, x, y, z) = d3q15::equilibrium<double>(i, p, 0.01, -0.02, 0.005);
  });
}

// Sets of row blocks that tile a box of n nodes, each in an order unlike the full sweep's:
// Level::step's overlapped order (the planes and rows around an interior, then the interior
// plane by plane, last plane first), and every row alone, from the last to the first.
inline std::vector<std::vector<RowBlock>> row_tilings(const Index3& n) {
  const int y0 = std::min(1, n[1]), y1 = std::max(y0, n[1] - 1);
  const int z0 = std::min(1, n[2]), z1 = std::max(z0, n[2] - 1);
  std::vector<RowBlock> overlapped{
      {0, n[1], 0, z0}, {0, y0, z0, z1}, {y1, n[1], z0, z1}, {0, n[1], z1, n[2]}};
  for (int z = z1 - 1; z >= z0; --z) overlapped.push_back({y0, y1, z, z + 1});
  std::vector<RowBlock> rows;
  for (int z = n[2] - 1; z >= 0; --z)
    for (int y = n[1] - 1; y >= 0; --y) rows.push_back({y, y + 1, z, z + 1});
  return {overlapped, rows};
}

// The row-block tests' cases: fn(n, collision) for sizes with a single interior plane, none,
// and rows of one line, and for every operator, in double and float.
template <class Fn>
void for_each_row_block_case(Fn&& fn) {
  CollisionSpec mrt;
  mrt.kind = CollisionKind::mrt;
  const RelaxationTimes t = relaxation_times(mrt, 0.507);
  fn(Index3{13, 7, 5}, BGK<double>(0.56));
  fn(Index3{6, 3, 2}, MRT<double>(t));
  fn(Index3{13, 7, 5}, TRT<float>(t.shear, t.flux));
  fn(Index3{33, 2, 3}, BGK<float>(0.56));
}

// Whether two fields of one layout hold the same bits in every slot, ghosts and padding too.
template <class T>
bool same_storage(const Field<T>& a, const Field<T>& b) {
  return a.bytes() == b.bytes() && std::memcmp(a.component(0), b.component(0), a.bytes()) == 0;
}

}  // namespace winglbm::test
