// Fine -> coarse, the numerics of one restricted coarse node (Dupuis & Chopard 2003, Inamuro
// 2012): the equilibrium part from the moments of the coincident fine node (its twin), the
// non-equilibrium part filtered and rescaled for the coarse lattice (rescale.hpp):
//   f_c = f^eq(p, u) + 2 tau_c / tau_f F[f_f - f^eq]
// (with TRT or MRT, each moment group of F[f_f - f^eq] by its own times; F is linear, so
// filtering and rescaling commute). No communication: FineToCoarse brings the values.
//
// The filter F: full weighting, the tensor product of (1/4, 1/2, 1/4) over the 27 fine
// neighbours of the twin (the multigrid restriction: it removes the fine Nyquist mode along
// every axis and is exact for linear f_neq, Poiseuille's), applied to the exact
// f - f^eq(p, u) of each neighbour. Where a wall face cuts the stencil, the missing weights
// are dropped and the rest renormalised. A coarse node samples every second fine node, so
// fine-scale content of f_neq would alias onto the coarse lattice, multiplied by ~2 and
// barely damped there when tau_c is near 1/2; the filter keeps the coupling stable down to
// the paper's lowest tau_f (Lagrava, Malaspinas, Latt & Chopard 2012 filter likewise;
// docs/design/refinement.md has the measurements and the forms that were dropped).
#pragma once

#include <array>
#include <vector>

#include "winglbm/collision/spec.hpp"
#include "winglbm/grid/box.hpp"
#include "winglbm/lattice/d3q15.hpp"
#include "winglbm/refinement/block_geometry.hpp"
#include "winglbm/refinement/lagrange.hpp"
#include "winglbm/refinement/prolongation.hpp"
#include "winglbm/refinement/rescale.hpp"

namespace winglbm {

enum class RestrictionFilter {
  none,            // the coincident node's f_neq alone
  full_weighting,  // (1/4, 1/2, 1/4)^3 (default)
};

// The fine index of the fine node that coincides with coarse node c.
Index3 twin_of(const BlockGeometry& block, const Index3& c);

// The filter stencil of the coarse node whose twin is fine node q: global fine linear indices
// and weights, in an order fixed by the geometry (z, y, x ascending), renormalised over the
// neighbours inside the fine level.
std::vector<StencilNode> full_weighting_stencil(const BlockGeometry& block, const Index3& q);

// The same stencil axis by axis (AxisStencil of lagrange.hpp, up to 3 of its 4 entries): along
// each axis the fine indices q[a] - 1, q[a], q[a] + 1 (wrapped on a periodic axis, dropped
// beyond a wall) with 1/4, 1/2, 1/4 renormalised to sum 1. full_weighting_stencil's weights
// are their products (renormalising the product by its total is renormalising each factor),
// up to rounding, so a sum over the stencil can be taken axis by axis: 3 + 3 + 3 terms instead
// of 27 (FineToCoarse's row tap).
std::array<AxisStencil, 3> full_weighting_axes(const BlockGeometry& block, const Index3& q);

struct Restriction {
  NonEquilibriumRescale rescale;

  Restriction(const CollisionSpec& collision, double tau_fine, double tau_coarse)
      : rescale(NonEquilibriumRescale::to_coarse(collision, tau_fine, tau_coarse)) {}

  // The filter's values per node: the 15 of f_neq and a zero (whole SIMD vectors).
  static constexpr int neq_values = 16;
  // sum += w neq over the neq_values of a node: one term of F.
  static void add_filtered(double* __restrict sum, double w, const double* __restrict neq) {
#pragma omp simd
    for (int i = 0; i < neq_values; ++i) sum[i] += w * neq[i];
  }

  // f_c of a restricted node, from its twin's equilibria eq and the (filtered) non-equilibrium
  // part neq (by_moment: rescale.by_moment()).
  template <bool by_moment>
  void coarse_node(const double (&eq)[d3q15::Q], const double (&neq)[d3q15::Q],
                   double (&f)[d3q15::Q]) const {
    rescale.apply<by_moment>(eq, neq, f);
  }
  // The same without the filter, from the twin's populations f_f alone.
  template <bool by_moment>
  void coarse_node(const double (&fine)[d3q15::Q], double (&f)[d3q15::Q]) const {
    double eq[d3q15::Q], neq[d3q15::Q];
    d3q15::equilibria(d3q15::moments(fine), eq);
    for (int i = 0; i < d3q15::Q; ++i) neq[i] = fine[i] - eq[i];
    coarse_node<by_moment>(eq, neq, f);
  }
};

}  // namespace winglbm
