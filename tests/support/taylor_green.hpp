// Test support: the decaying 2-D Taylor-Green vortex array (Taylor & Green 1937), an exact
// Navier-Stokes solution at any Reynolds number (the advective term is a gradient):
//   u = U sin kx cos ky e^{-2 nu k^2 t},  v = -U cos kx sin ky e^{-2 nu k^2 t},  w = 0,
//   p = 1/3 + U^2/4 (cos 2kx + cos 2ky) e^{-4 nu k^2 t}   (lattice pressure, rho_0 = 1),
// on a periodic box of width W fine cells (k = 2 pi / W), with nu from the fine level's tau.
// The reference of the two-level tests (tests/refinement, tests/collision).
#pragma once

#include <cmath>

#include "support/gather.hpp"
#include "winglbm/lattice/d3q15.hpp"

namespace winglbm::test {

struct TaylorGreen2D {
  double nu, k, u0;
  TaylorGreen2D(int width, double tau_fine, double u)
      : nu((tau_fine - 0.5) / 3), k(2 * M_PI / width), u0(u) {}

  // The exact state at fine position (x, y) and fine time t.
  d3q15::Moments at(double x, double y, double t) const {
    const double d = std::exp(-2 * nu * k * k * t);
    return d3q15::Moments{
        1.0 / 3 + u0 * u0 / 4 * (std::cos(2 * k * x) + std::cos(2 * k * y)) * d * d,
        u0 * std::sin(k * x) * std::cos(k * y) * d, -u0 * std::cos(k * x) * std::sin(k * y) * d,
        0.0};
  }
  // Coarse steps (two fine steps each) of about one velocity decay time 1 / (2 nu k^2).
  int coarse_steps() const { return int(std::round(1.0 / (2 * nu * k * k) / 2)); }

  struct Error {
    double velocity = 0;  // relative L2 error of the velocity (w counted as error)
    // sum(u . a) and sum(a . a) over the nodes, u measured, a exact: their ratio is the
    // least-squares amplitude of the measured field over the exact one.
    double dot = 0, norm = 0;
  };
  // Of a gathered level (rank 0) at fine time t; `position(axis, i)` is the fine position of
  // the level's node i along the axis.
  template <class Position>
  Error error(const GlobalState& s, Position position, double t) const {
    double e2 = 0, n2 = 0, dot = 0;
    for (int z = 0; z < s.nodes[2]; ++z)
      for (int y = 0; y < s.nodes[1]; ++y)
        for (int x = 0; x < s.nodes[0]; ++x) {
          const d3q15::Moments a = at(position(0, x), position(1, y), t);
          const std::size_t g = s.at(x, y, z);
          e2 += std::pow(s.ux[g] - a.ux, 2) + std::pow(s.uy[g] - a.uy, 2) + std::pow(s.uz[g], 2);
          n2 += a.ux * a.ux + a.uy * a.uy;
          dot += s.ux[g] * a.ux + s.uy[g] * a.uy;
        }
    return {std::sqrt(e2 / n2), dot, n2};
  }
};

}  // namespace winglbm::test
