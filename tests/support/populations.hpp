// Test support: population fields for the sweep tests (tests/lbm).
#pragma once

#include <random>

#include "winglbm/grid/field.hpp"
#include "winglbm/lattice/d3q15.hpp"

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

}  // namespace winglbm::test
