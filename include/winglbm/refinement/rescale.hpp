// The change of lattice at the fine/coarse interface (Inamuro 2012; Dupuis & Chopard 2003,
// eq. 14; Filippova & Haenel 1998): populations keep their equilibrium part, and their
// non-equilibrium part, which is -tau dt (d_t + c.grad) f^eq to first order and so scales as
// tau times the lattice spacing, is multiplied by the ratio of tau dx of the two lattices:
//   coarse -> fine:  f = f^eq(p, u) + tau_f / (2 tau_c) (f_c - f^eq(p, u))
//   fine -> coarse:  f = f^eq(p, u) + 2 tau_c / tau_f (f_f - f^eq(p, u))
// with (p, u) the moments of the given populations, eqs. (A.4)-(A.6). The state stored
// between steps is the pre-collision f of eq. (A.9) on both levels, whose non-equilibrium part
// this is. Since p and u are the same numbers on both lattices (c = 1 on each), nothing else
// changes.
#pragma once

#include "winglbm/lattice/d3q15.hpp"

namespace winglbm {

// All 15 equilibria of eq. (A.4) at once; with the loop unrolled the compiler folds the
// constant c_i and E_i, which makes the interface's per-node work a few dozen flops.
inline void equilibria(const d3q15::Moments& m, double (&eq)[d3q15::Q]) {
  using namespace d3q15;
  const double three_p = 3 * m.p, uu15 = 1.5 * (m.ux * m.ux + m.uy * m.uy + m.uz * m.uz);
#pragma GCC unroll 15
  for (int i = 0; i < Q; ++i) {
    const double cu = cx[i] * m.ux + cy[i] * m.uy + cz[i] * m.uz;
    eq[i] = E[i] * (three_p + 3 * cu + 4.5 * cu * cu - uu15);
  }
}

struct NonEquilibriumRescale {
  double factor;  // tau_f / (2 tau_c) towards the fine level, its inverse towards the coarse

  static NonEquilibriumRescale to_fine(double tau_fine, double tau_coarse) {
    return {tau_fine / (2 * tau_coarse)};
  }
  static NonEquilibriumRescale to_coarse(double tau_fine, double tau_coarse) {
    return {2 * tau_coarse / tau_fine};
  }

  void apply(double (&f)[d3q15::Q]) const {
    double eq[d3q15::Q];
    equilibria(d3q15::moments(f), eq);
#pragma GCC unroll 15
    for (int i = 0; i < d3q15::Q; ++i) f[i] = eq[i] + factor * (f[i] - eq[i]);
  }
};

}  // namespace winglbm
