// Two-relaxation-time collision (Ginzburg 2005, Adv. Water Resour. 28:1171; Ginzburg,
// Verhaeghe & d'Humieres 2008, Commun. Comput. Phys. 3:427) with the He-Luo incompressible
// equilibrium (A.4): each pair (i, opp(i)) splits into its symmetric and antisymmetric halves,
//   f_i^+- = (f_i +- f_opp(i)) / 2,
// relaxed towards f^eq,+- at 1/tau+ and 1/tau- (spec.hpp: tau+ = tau from nu, tau- from Lambda).
// The rest population is even. With tau- = tau+ this is BGK.
#pragma once

#include <utility>

#include "winglbm/common/inline.hpp"
#include "winglbm/lattice/d3q15.hpp"

namespace winglbm {

template <class T>
struct TRT {
  // f_i -= a n_i + b n_opp, with n = f - f^eq, a = (w+ + w-)/2, b = (w+ - w-)/2.
  T omega_plus, a, b;

  TRT(double tau_plus, double tau_minus)
      : omega_plus(T(1.0 / tau_plus)),
        a(T(0.5 * (1.0 / tau_plus + 1.0 / tau_minus))),
        b(T(0.5 * (1.0 / tau_plus - 1.0 / tau_minus))) {}

  static constexpr bool taps_non_equilibrium = false;  // (lbm/row_tap.hpp)

  template <class V>
  WINGLBM_INLINE void apply(V (&f)[d3q15::Q]) const {
    const d3q15::KernelMoments<V> m = d3q15::kernel_moments<T>(f);
    f[0] += omega_plus * (d3q15::equilibrium_from<0, T>(m.three_p, m.u, m.uu15) - f[0]);
    relax_pairs(f, m.three_p, m.u, m.uu15, std::integer_sequence<int, 1, 2, 3, 7, 8, 9, 10>{});
  }

 private:
  template <int i, class V>
  WINGLBM_INLINE void relax_pair(V (&f)[d3q15::Q], V three_p, const d3q15::Velocity<V>& u,
                                 V uu15) const {
    constexpr int o = d3q15::opposite[i];
    const V ni = f[i] - d3q15::equilibrium_from<i, T>(three_p, u, uu15);
    const V no = f[o] - d3q15::equilibrium_from<o, T>(three_p, u, uu15);
    f[i] -= a * ni + b * no;
    f[o] -= a * no + b * ni;
  }
  template <class V, int... I>
  WINGLBM_INLINE void relax_pairs(V (&f)[d3q15::Q], V three_p, const d3q15::Velocity<V>& u, V uu15,
                                  std::integer_sequence<int, I...>) const {
    (relax_pair<I>(f, three_p, u, uu15), ...);
  }
};

}  // namespace winglbm
