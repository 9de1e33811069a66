// Cubic (4-point) Lagrange interpolation from the coarse nodes of one axis to a fine node on
// it, for the coarse-to-fine interface (refinement/prolongation.hpp). Fine positions are in
// fine lattice units; coarse node j sits at fine position 2j. Interpolating the populations
// with 4 points is exact for cubic profiles, so its error, O(dx^4), stays far below the
// O(dx^2) of the lattice Boltzmann solution itself (the interface must be at least second order).
#pragma once

#include <array>
#include <stdexcept>

namespace winglbm {

// Weights w of the Lagrange polynomial through nodes x[0..3] evaluated at `at`: the
// interpolant of values v is sum_k w[k] v[k], exact for every cubic.
inline std::array<double, 4> lagrange_weights(const std::array<double, 4>& x, double at) {
  std::array<double, 4> w{};
  for (int k = 0; k < 4; ++k) {
    double num = 1, den = 1;
    for (int m = 0; m < 4; ++m) {
      if (m == k) continue;
      num *= at - x[m];
      den *= x[k] - x[m];
    }
    w[k] = num / den;
  }
  return w;
}

// The coarse nodes (indices into the axis, wrapped on a periodic axis) and weights that give
// the value at fine position `pos` on an axis of `coarse_nodes` coarse nodes.
struct AxisStencil {
  int count = 0;  // 1 where pos coincides with a coarse node, else 4
  std::array<int, 4> node{};
  std::array<double, 4> weight{};
};

// An even `pos` coincides with coarse node pos/2 (weight 1). An odd one lies midway between
// two coarse nodes and takes the centred 4-point weights (-1, 9, 9, -1)/16; where the end of
// a non-periodic axis (a wall) cuts that stencil it shifts inwards, to the one-sided weights
// (5, 15, -5, 1)/16 next to the wall, which are just as exact for cubics. On a periodic axis
// the stencil wraps around, and `pos` may be given outside [0, 2 coarse_nodes).
inline AxisStencil axis_stencil(int pos, int coarse_nodes, bool periodic) {
  AxisStencil s;
  const int period = 2 * coarse_nodes;
  if (periodic) pos = ((pos % period) + period) % period;
  if (!periodic && (pos < 0 || pos > 2 * (coarse_nodes - 1)))
    throw std::out_of_range("axis_stencil: fine position outside the axis");
  if (pos % 2 == 0) {
    s.count = 1;
    s.node[0] = pos / 2;
    s.weight[0] = 1;
    return s;
  }
  if (coarse_nodes < 4) throw std::invalid_argument("axis_stencil: fewer than 4 coarse nodes");
  int first = (pos - 3) / 2;  // nodes first .. first+3 at 2 first .. 2 first + 6 around pos
  if (!periodic) {
    if (first < 0) first = 0;
    if (first + 3 > coarse_nodes - 1) first = coarse_nodes - 4;
  }
  std::array<double, 4> x{};
  for (int k = 0; k < 4; ++k) x[k] = 2.0 * (first + k);
  s.count = 4;
  s.weight = lagrange_weights(x, double(pos));
  for (int k = 0; k < 4; ++k)
    s.node[k] = periodic ? ((first + k) % coarse_nodes + coarse_nodes) % coarse_nodes : first + k;
  return s;
}

}  // namespace winglbm
