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
//
// TRT and MRT relax the moment groups of collision/spec.hpp at their own times tau_k. By the
// same first-order argument the non-equilibrium part of moment k is -tau_k dt (d_t + c.grad)
// m_k^eq and scales by tau_k,f / (2 tau_k,c) (its inverse towards the coarse level):
//   stress   tau_f / (2 tau_c), as BGK;
//   bulk     the same form with tau_e: the ratio (tau_e - 1/2) / (tau - 1/2) is one number on
//            both levels, so both have the same bulk viscosity;
//   ghost    epsilon, at one rate on both levels: 1/2 (only dx changes).
// The odd moments (q, m_xyz: TRT's antisymmetric half) are rescaled as the stress, not by
// their own tau-: their first-order part is, to linear order, -(7/3) tau- (d_t u + grad p),
// which the Euler equations cancel, so what reaches the interface is mostly what the
// interpolation itself leaves in these weakly relaxed modes, not a Chapman-Enskog part that
// scales with tau- (docs/design/refinement.md).
#pragma once

#include <type_traits>

#include "winglbm/collision/moments.hpp"
#include "winglbm/collision/spec.hpp"
#include "winglbm/lattice/d3q15.hpp"

namespace winglbm {

struct NonEquilibriumRescale {
  double factor;  // tau_f / (2 tau_c) towards the fine level, its inverse towards the coarse
  // The other groups' factors less `factor`, over their rows' squared norms: zero for BGK
  // and TRT.
  double bulk = 0, ghost = 0;

  static NonEquilibriumRescale to_fine(double tau_fine, double tau_coarse) {
    return {tau_fine / (2 * tau_coarse)};
  }
  static NonEquilibriumRescale to_coarse(double tau_fine, double tau_coarse) {
    return {2 * tau_coarse / tau_fine};
  }
  // Moment by moment for the operator `c` (the header); the BGK forms above for BGK.
  static NonEquilibriumRescale to_fine(const CollisionSpec& c, double tau_fine, double tau_coarse) {
    return by_group(relaxation_times(c, tau_fine), relaxation_times(c, tau_coarse), false);
  }
  static NonEquilibriumRescale to_coarse(const CollisionSpec& c, double tau_fine,
                                         double tau_coarse) {
    return by_group(relaxation_times(c, tau_fine), relaxation_times(c, tau_coarse), true);
  }

  bool by_moment() const { return bulk != 0 || ghost != 0; }
  // fn(std::bool_constant<by_moment()>): one instance per form, so that BGK's is the plain loop.
  template <class Fn>
  void with_form(Fn&& fn) const {
    if (by_moment())
      fn(std::true_type{});
    else
      fn(std::false_type{});
  }

  // f = f^eq + sum_k factor_k P_k neq, P_k the projection on the moment group k: the stress
  // factor on every population, then the other groups' differences (by_moment: by_moment(),
  // a template argument so that BGK's is the plain loop). V: a double or a vector of doubles.
  template <bool by_moment, class V>
  void apply(const V (&eq)[d3q15::Q], const V (&neq)[d3q15::Q], V (&f)[d3q15::Q]) const {
#pragma GCC unroll 15
    for (int i = 0; i < d3q15::Q; ++i) f[i] = eq[i] + factor * neq[i];
    if constexpr (by_moment) add_moment_terms(f, neq);
  }

  // f += sum_k (factor_k - factor) P_k neq over the groups other than the stress.
  template <class V>
  void add_moment_terms(V (&f)[d3q15::Q], const V (&neq)[d3q15::Q]) const {
    moment_basis::NonConserved<V> w = moment_basis::non_conserved<double>(neq);
    w.e *= -bulk;
    w.epsilon *= -ghost;
    w.qx = w.qy = w.qz = w.m = w.pxx = w.pww = w.pxy = w.pyz = w.pxz = V{};
    moment_basis::subtract_rows<double>(f, w);
  }

 private:
  static NonEquilibriumRescale by_group(const RelaxationTimes& fine, const RelaxationTimes& coarse,
                                        bool towards_coarse) {
    auto ratio = [&](double tf, double tc) { return towards_coarse ? 2 * tc / tf : tf / (2 * tc); };
    NonEquilibriumRescale r{ratio(fine.shear, coarse.shear)};
    r.bulk = (ratio(fine.bulk, coarse.bulk) - r.factor) / moment_basis::norm_e;
    r.ghost = (ratio(fine.ghost, coarse.ghost) - r.factor) / moment_basis::norm_epsilon;
    return r;  // the odd moments as the stress (the header)
  }
};

}  // namespace winglbm
