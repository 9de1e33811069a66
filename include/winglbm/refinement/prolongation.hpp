// Coarse -> fine, the numerics of one fine node (the multi-block LBM of Inamuro 2012,
// following Yu, Mei & Shyy 2002 and Dupuis & Chopard 2003; the paper's section 4). No
// communication: CoarseToFine (interface layer) and the block shift (newly covered nodes)
// bring the coarse values and call these.
//  * Space: a fine node on a coarse grid plane either coincides with a coarse node along each
//    axis or lies midway between two, where the coarse populations are interpolated with the
//    cubic 4-point Lagrange weights of lagrange.hpp (tensor product, up to 4 x 4 x 4 coarse
//    nodes; one-sided next to a wall; wrapped on a periodic axis). Error O(dx^4).
//  * Time: fine step 1 of a coarse step t -> t+2 ends at t+1, between coarse states. With
//    I(t) the spatially interpolated populations at coarse time t,
//      linear (default): f(t+1) =  1/2 I(t) + 1/2 I(t+2)                 error O(dt^2)
//      quadratic:        f(t+1) = -1/8 I(t-2) + 3/4 I(t) + 3/8 I(t+2)   error O(dt^3)
//    (linear while I(t-2) does not exist yet). Fine step 2 ends at t+2 and takes I(t+2).
//    Linear maps the period-2 oscillation I = (-1)^n to 0, quadratic to 1/2, which feeds the
//    fine level a mode that BGK barely damps near tau = 1/2 (docs/design/refinement.md).
//  * Lattice change: f = f^eq(p, u) + tau_f / (2 tau_c) (f_I - f^eq(p, u)), (p, u) the
//    moments of the interpolated f_I, per moment group for TRT and MRT (rescale.hpp).
//    Interpolation and the split commute to the order of the scheme; splitting last keeps the
//    moments exactly interpolated.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "winglbm/collision/spec.hpp"
#include "winglbm/grid/box.hpp"
#include "winglbm/lattice/d3q15.hpp"
#include "winglbm/refinement/block_geometry.hpp"
#include "winglbm/refinement/rescale.hpp"

namespace winglbm {

enum class TimeInterpolation { linear, quadratic };

// One node of an interpolation stencil: an index (whose meaning the list says) and a weight.
struct StencilNode {
  std::int64_t node;
  double weight;
};

// Appends the spatial stencil of the fine node at domain fine position `pos` of `block`: the
// coarse nodes as global linear indices, in an order fixed by the geometry alone (z, y, x
// ascending over the axis stencils), so that the sums, and with them the results, do not
// depend on the decomposition.
void append_prolongation_stencil(const BlockGeometry& block, const Index3& pos,
                                 std::vector<StencilNode>& stencil);

// Weights of I(t-2), I(t) and I(t+2) at the end of fine sub-step `substep` (1 or 2), with
// `coarse_times` coarse times held (1 right after priming, else 2).
struct TimeWeights {
  double previous = 0, current = 0, next = 1;
};
TimeWeights time_weights(TimeInterpolation time, int substep, int coarse_times);

struct Prolongation {
  NonEquilibriumRescale rescale;

  Prolongation(const CollisionSpec& collision, double tau_fine, double tau_coarse)
      : rescale(NonEquilibriumRescale::to_fine(collision, tau_fine, tau_coarse)) {}

  // I = sum_k w_k f_k over stencil nodes [first, last), whose `node` is the position of its
  // 15 populations in `values`. Each term is added as the vector form (node_simd.hpp, in
  // CoarseToFine::complete) adds it: fused where the target has FMA, for GCC contracts the
  // vector code there, but not always this loop (-march=x86-64-v3 left it unfused, and the two
  // came out an ulp apart: tests/refinement/test_node_simd.cpp).
  template <class T>
  static void interpolate_space(const StencilNode* first, const StencilNode* last, const T* values,
                                double (&I)[d3q15::Q]) {
    for (int i = 0; i < d3q15::Q; ++i) I[i] = 0;
    for (const StencilNode* e = first; e != last; ++e) {
      const T* f = values + e->node * d3q15::Q;
      const double w = e->weight;
#ifdef __FMA__
      for (int i = 0; i < d3q15::Q; ++i) I[i] = std::fma(w, double(f[i]), I[i]);
#else
      for (int i = 0; i < d3q15::Q; ++i) I[i] += w * double(f[i]);
#endif
    }
  }

  // f = w.next I(t+2) + w.current I(t) + w.previous I(t-2); history(k, h) loads I at
  // k = 2 (t+2), 1 (t), 0 (t-2) into h, and is not asked for a history of weight zero.
  // V: a double or a vector of doubles (one lane per node).
  template <class V, class History>
  static void interpolate_time(const TimeWeights& w, History&& history, V (&f)[d3q15::Q]) {
    history(2, f);
    for (int i = 0; i < d3q15::Q; ++i) f[i] = w.next * f[i];
    V h[d3q15::Q];
    if (w.current != 0) {
      history(1, h);
      for (int i = 0; i < d3q15::Q; ++i) f[i] += w.current * h[i];
    }
    if (w.previous != 0) {
      history(0, h);
      for (int i = 0; i < d3q15::Q; ++i) f[i] += w.previous * h[i];
    }
  }

  // The change of lattice of interpolated populations f, in place (by_moment:
  // rescale.by_moment(), fixed at compile time so that BGK's is the plain loop).
  // The split and the rescale are one loop, as the results are checked against bit for bit
  // (the compiler's fusing of multiply-adds depends on the form).
  template <bool by_moment, class V>
  void change_lattice(V (&f)[d3q15::Q]) const {
    V eq[d3q15::Q], neq[d3q15::Q];
    d3q15::equilibria(d3q15::moments_of<V>(f), eq);
#pragma GCC unroll 15
    for (int i = 0; i < d3q15::Q; ++i) {
      neq[i] = f[i] - eq[i];
      f[i] = eq[i] + rescale.factor * neq[i];
    }
    if constexpr (by_moment) rescale.add_moment_terms(f, neq);
  }
  template <class V>
  void change_lattice(V (&f)[d3q15::Q]) const {
    if (rescale.by_moment())
      change_lattice<true>(f);
    else
      change_lattice<false>(f);
  }
};

}  // namespace winglbm
