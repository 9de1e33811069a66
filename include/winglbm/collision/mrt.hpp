// Multiple-relaxation-time collision on D3Q15 (d'Humieres, Ginzburg, Krafczyk, Lallemand &
// Luo 2002, Phil. Trans. R. Soc. A 360:437) with the He-Luo incompressible equilibrium (A.4):
//   f <- f - M^-1 S M (f - f^eq),
// M the orthogonal moment basis of moments.hpp, S = diag(s_k). The equilibrium moments are
// those of f^eq itself (e^eq = -3p + u.u, epsilon^eq = 3p - 5 u.u, q^eq = -7/3 u, p^eq = u u
// parts), so the operator keeps the paper's equilibrium and differs from BGK only in the rates:
// the stress moments at 1/tau (nu, A.7), the energy e at 1/tau_e (bulk viscosity), epsilon
// and m_xyz at the ghost rate, q at the energy-flux rate (spec.hpp). M^-1 = M^T D^-1 with
// D the squared row norms; rho and j are conserved (their non-equilibrium moments vanish), so
// only the 11 other rows enter. With every rate 1/tau this is BGK.
#pragma once

#include "winglbm/collision/moments.hpp"
#include "winglbm/collision/spec.hpp"
#include "winglbm/common/inline.hpp"
#include "winglbm/lattice/d3q15.hpp"

namespace winglbm {

template <class T>
struct MRT {
  // s_k / |M_k|^2 per group.
  T e, epsilon, q, pxx, pww, p, m;

  explicit MRT(const RelaxationTimes& t)
      : e(T(1 / (t.bulk * moment_basis::norm_e))),
        epsilon(T(1 / (t.ghost * moment_basis::norm_epsilon))),
        q(T(1 / (t.flux * moment_basis::norm_q))),
        pxx(T(1 / (t.shear * moment_basis::norm_pxx))),
        pww(T(1 / (t.shear * moment_basis::norm_pww))),
        p(T(1 / (t.shear * moment_basis::norm_pxy))),
        m(T(1 / (t.xyz * moment_basis::norm_m))) {}

  static constexpr bool taps_non_equilibrium = false;  // (lbm/row_tap.hpp)

  template <class V>
  WINGLBM_INLINE void apply(V (&f)[d3q15::Q]) const {
    const d3q15::KernelMoments<V> k = d3q15::kernel_moments<T>(f);
    V n[d3q15::Q];
    non_equilibrium(f, n, k.three_p, k.u, k.uu15, std::make_integer_sequence<int, d3q15::Q>{});
    moment_basis::NonConserved<V> w = moment_basis::non_conserved<T>(n);
    w.e *= e;
    w.epsilon *= epsilon;
    w.qx *= q;
    w.qy *= q;
    w.qz *= q;
    w.pxx *= pxx;
    w.pww *= pww;
    w.pxy *= p;
    w.pyz *= p;
    w.pxz *= p;
    w.m *= m;
    moment_basis::subtract_rows<T>(f, w);
  }

 private:
  template <class V, int... I>
  WINGLBM_INLINE static void non_equilibrium(const V (&f)[d3q15::Q], V (&n)[d3q15::Q], V three_p,
                                             const d3q15::Velocity<V>& u, V uu15,
                                             std::integer_sequence<int, I...>) {
    ((n[I] = f[I] - d3q15::equilibrium_from<I, T>(three_p, u, uu15)), ...);
  }
};

}  // namespace winglbm
