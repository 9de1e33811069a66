// Collision operators. Each is a small struct with one `apply` that relaxes the 15
// populations of one node in place; the sweep (lbm/stream_collide.hpp) is written once for
// any of them, so TRT or an MRT operator can sit beside BGK without touching the streaming.
#pragma once

#include <utility>

#include "winglbm/common/inline.hpp"
#include "winglbm/lattice/d3q15.hpp"

namespace winglbm {

// Single-relaxation-time BGK collision with the He-Luo incompressible equilibrium:
// f_i <- f_i - (f_i - f_i^eq(p, u)) / tau, eqs. (A.3)-(A.6).
template <class T>
struct BGK {
  T omega;  // 1 / tau

  explicit BGK(double tau) : omega(T(1.0 / tau)) {}

  // The sweep can hand out f^eq - f of the nodes it relaxes (lbm/row_tap.hpp).
  static constexpr bool taps_non_equilibrium = true;

  // V is T, or a SIMD vector of T (the sweep relaxes several nodes at once).
  template <class V>
  WINGLBM_INLINE void apply(V (&f)[d3q15::Q]) const {
    const d3q15::KernelMoments<V> m = d3q15::kernel_moments<T>(f);
    relax(f, m.three_p, m.u, m.uu15, std::make_integer_sequence<int, d3q15::Q>{});
  }
  // The same relaxation, bitwise (the same expression for f_i), and f_i^eq - f_i of the state
  // before it stored to eq_minus_f[i] as each is computed (no array of them held in registers).
  template <class V>
  WINGLBM_INLINE void apply(V (&f)[d3q15::Q], V* __restrict eq_minus_f) const {
    const d3q15::KernelMoments<V> m = d3q15::kernel_moments<T>(f);
    relax_storing(f, eq_minus_f, m.three_p, m.u, m.uu15,
                  std::make_integer_sequence<int, d3q15::Q>{});
  }

 private:
  template <class V, int... I>
  WINGLBM_INLINE void relax(V (&f)[d3q15::Q], V three_p, const d3q15::Velocity<V>& u, V uu15,
                            std::integer_sequence<int, I...>) const {
    ((f[I] += omega * (d3q15::equilibrium_from<I, T>(three_p, u, uu15) - f[I])), ...);
  }
  template <class V, int... I>
  WINGLBM_INLINE void relax_storing(V (&f)[d3q15::Q], V* __restrict out, V three_p,
                                    const d3q15::Velocity<V>& u, V uu15,
                                    std::integer_sequence<int, I...>) const {
    (store_relaxed<I>(f, out, three_p, u, uu15), ...);
  }
  template <int I, class V>
  WINGLBM_INLINE void store_relaxed(V (&f)[d3q15::Q], V* __restrict out, V three_p,
                                    const d3q15::Velocity<V>& u, V uu15) const {
    const V d = d3q15::equilibrium_from<I, T>(three_p, u, uu15) - f[I];
    out[I] = d;
    f[I] += omega * d;
  }
};

}  // namespace winglbm
