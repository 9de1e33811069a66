// Fine -> coarse: the restriction at the end of each coarse step.
//
// Coarse nodes the fine block covers, except those on its interface faces
// (BlockGeometry::is_restricted), are replaced from the fine level. The equilibrium part
// comes from the coincident fine node's moments, the non-equilibrium part is rescaled for the
// coarse lattice (rescale.hpp):
//   f_c = f^eq(p, u) + 2 tau_c / tau_f F[f_f - f^eq]   (Dupuis & Chopard 2003, Inamuro 2012)
// (with TRT or MRT, each moment group of F[f_f - f^eq] by its own times; F is linear, so
// filtering and rescaling commute).
//
// Which nodes, when: every coarse step the "border" layer, the restricted nodes next to an
// unrestricted one. Those are the only ones whose populations leave the restricted region in
// the next coarse step; a deeper node streams only into nodes that are restricted again before
// anything leaves, so restricting it changes nothing outside the block or on the fine level
// (the results are the same to the last bit), and for the paper's block it would cost as much
// as a fine step. The deeper nodes are restricted on demand (restrict_interior), before the
// coarse level under the block is read for output; between times they follow the coarse
// dynamics. The time step (two_level_grid.cpp) restricts the border layer of the state at t
// at the start of the next coarse step, packing the fine nodes as its first fine sweep reads
// them (start_border, pack_border_until, finish_border).
//
// The filter F, on the border layer: full weighting, the tensor product of (1/4, 1/2, 1/4)
// over the 27 fine neighbours of the twin (the multigrid restriction: it removes the fine
// Nyquist mode along every axis and is exact for linear f_neq, Poiseuille's), applied to the
// exact f - f^eq(p, u) of each neighbour, which the neighbour's owner computes and sends; in
// the interior F is the identity. Two cheaper forms were tried and dropped: F[f] -
// f^eq(F[p], F[u]) misses the variance of u over the stencil and tripled the interface's
// disturbance of Poiseuille flow; the regularised 9/2 E_i (c_i c_i - I/3) : F[Pi_neq] (six
// numbers per node) misses the third-order part of f_neq, tau d(u u), as large as the stress
// there, and made it 20x worse. Where a wall face cuts the stencil, the missing weights are
// dropped and the rest renormalised. Why filter: a coarse node samples every second fine
// node, so fine-scale content of f_neq aliases onto the coarse lattice, multiplied by ~2 and
// barely damped there when tau_c is near 1/2. Without the filter the coupling went unstable
// at tau_f = 0.507 in the vortex test (W = 64, U = 0.05; with it, stable there and down to
// 0.503) and at 0.502 with W = 96, U = 0.08 (stable with it, as uniform levels are), below
// the paper's lowest tau_f = 0.5113 (Lagrava, Malaspinas, Latt & Chopard 2012 filter
// likewise).
//
// Parallel plan: each rank lists the twins its restricted coarse nodes need with their owners
// in the fine decomposition, once per node and owner, and tells the owners (exchange_wanted);
// every coarse step the owners send exactly those nodes' populations with non-blocking
// messages. The filter is summed where the fine nodes live: for each border node, every fine
// rank that owns part of its stencil adds up w f_neq over its part as the fine sweep passes
// those nodes (one 16-value partial sum per border node and rank, on one rank the whole
// filter) and sends the partial sums; the coarse owner adds them in rank order. Sending each
// stencil node's f_neq instead (the first form) moved 16 values for each of the ~12 nodes per
// border node: at the paper's block (121^3 fine, 1 rank) 242,262 records of 31 MB per coarse
// step against 20,186 partial sums of 2.6 MB, and the restriction's exchange and sum fell
// from 4.3-5.8 ms to 1.5-2.3 ms (measured; issue 3 note).
#pragma once

#include <mpi.h>

#include <cstdint>
#include <vector>

#include "winglbm/grid/field.hpp"
#include "winglbm/parallel/decomposition.hpp"
#include "winglbm/parallel/population_transfer.hpp"
#include "winglbm/refinement/block_geometry.hpp"
#include "winglbm/refinement/rescale.hpp"

namespace winglbm {

enum class RestrictionFilter {
  none,            // the coincident node's f_neq alone
  full_weighting,  // (1/4, 1/2, 1/4)^3 on the border layer (default)
};

template <class T>
class FineToCoarse {
 public:
  FineToCoarse(MPI_Comm comm, const BlockGeometry& block, const Decomposition& coarse,
               const Decomposition& fine, const Field<T>& coarse_layout,
               const Field<T>& fine_layout, double tau_fine, double tau_coarse,
               RestrictionFilter filter = RestrictionFilter::full_weighting,
               const CollisionSpec& collision = {});

  // Collective: this rank's border-layer coarse nodes from the fine level (every step).
  void restrict_to(const Field<T>& fine, Field<T>& coarse) {
    border_.apply(fine, coarse, rescale_);
  }
  // The same in three parts, so that the packing of the fine nodes follows a sweep that reads
  // `fine` (two_level_grid.cpp): start_border(); pack_border_until(fine, limit) for the nodes
  // at Field offsets below `limit`, as the sweep passes them; finish_border (collective) packs
  // the rest, exchanges and restricts. `fine` must not change in between.
  void start_border() { border_.start(); }
  void pack_border_until(const Field<T>& fine, std::int64_t limit) {
    border_.pack_until(fine, limit);
  }
  void finish_border(const Field<T>& fine, Field<T>& coarse) {
    border_.finish(fine, coarse, rescale_);
  }
  // Collective: the deeper restricted coarse nodes (for output; no effect on the dynamics).
  void restrict_interior(const Field<T>& fine, Field<T>& coarse) {
    interior_.apply(fine, coarse, rescale_);
  }

  std::int64_t border_nodes() const { return border_.nodes(); }
  std::int64_t interior_nodes() const { return interior_.nodes(); }
  std::int64_t restricted_nodes() const { return border_nodes() + interior_nodes(); }
  std::int64_t filtered_nodes() const;
  std::size_t bytes() const { return border_.bytes() + interior_.bytes(); }
  // About bytes() of the rank whose coarse box is `coarse`, before the plan exists.
  static std::size_t bytes_for(const BlockGeometry& block, const Box& coarse);

 private:
  // The filter's share of one fine rank in one border node: the weighted sum of f - f^eq over
  // the stencil nodes that rank owns, accumulated where they live.
  struct Share {
    std::int64_t partial;  // which partial sum of this rank (16 values each)
    double weight;
  };
  // One set of restricted coarse nodes with its own plan and messages.
  struct Set {
    PopulationTransfer<T> transfer;  // populations of the twins
    // Coarse side: the restricted nodes this rank owns.
    std::vector<std::int64_t> coarse_offset;   // Field offset of each restricted coarse node
    std::vector<std::int64_t> twin;            // buffer position of its coincident fine node
    std::vector<std::int64_t> first_entry{0};  // its filter's partial sums: [first_entry[k],
    std::vector<std::int64_t> partial_at;      // [k + 1]) in partial_transfer's buffer
    // Fine side: the filter stencils' nodes this rank owns and what each adds to which partial.
    PopulationTransfer<T> partial_transfer;    // the partial sums, to the coarse owners
    std::vector<std::int64_t> stencil_offset;  // ascending Field offsets
    std::vector<std::int64_t> first_share{0};  // node k's shares: [first_share[k], [k + 1])
    std::vector<Share> shares;
    std::vector<double> partial;  // 16 values per partial sum, accumulated while packing
    std::size_t accumulated = 0;  // stencil nodes added since start()
    void start();
    void accumulate(const Field<T>& fine, std::size_t to);  // stencil nodes up to `to`
    void pack_until(const Field<T>& fine, std::int64_t limit);
    void finish(const Field<T>& fine, Field<T>& coarse, const NonEquilibriumRescale& rescale);
    template <bool by_moment>  // rescale.by_moment()
    void store(Field<T>& coarse, const NonEquilibriumRescale& rescale) const;
    void apply(const Field<T>& fine, Field<T>& coarse, const NonEquilibriumRescale& rescale) {
      start();
      finish(fine, coarse, rescale);
    }
    std::int64_t nodes() const { return std::int64_t(coarse_offset.size()); }
    std::size_t bytes() const;
  };
  NonEquilibriumRescale rescale_;  // 2 tau_c / tau_f (per moment group for TRT and MRT)
  Set border_, interior_;
};

}  // namespace winglbm
