// Fine -> coarse: the restriction at the end of each coarse step, with the numerics of
// restriction.hpp; this class only plans, moves and sums the values.
//
// Coarse nodes the fine block covers, except those on its interface faces
// (BlockGeometry::is_restricted), are replaced from the fine level.
//
// Which nodes, when: every coarse step the "border" layer, the restricted nodes next to an
// unrestricted one. Those are the only ones whose populations leave the restricted region in
// the next coarse step; a deeper node streams only into nodes that are restricted again before
// anything leaves, so restricting it changes nothing outside the block or on the fine level
// (the results are the same to the last bit). The deeper nodes are restricted on demand
// (restrict_interior), before the coarse level under the block is read; between times they
// follow the coarse dynamics. The time step (two_level_grid.cpp) restricts the border layer of
// the state at t at the start of the next coarse step, packing the fine nodes as its first
// fine sweep reads them (start_border, pack_border_until, finish_border). The filter is applied
// on the border layer only; in the interior F is the identity.
//
// Parallel plan: each rank lists the twins its restricted coarse nodes need with their owners
// in the fine decomposition, once per node and owner, and tells the owners (exchange_wanted);
// every coarse step the owners send exactly those nodes' populations with non-blocking
// messages. The filter is summed where the fine nodes live: for each border node, every fine
// rank that owns part of its stencil adds up w f_neq over its part as the fine sweep passes
// those nodes (one 16-value partial sum per border node and rank; on one rank the whole
// filter) and sends the partial sums; the coarse owner adds them in rank order. With BGK on
// the fine level, f_neq of the stencil nodes is the first fine sweep's own (its collision's
// f^eq - f, handed out row by row by a row tap, lbm/row_tap.hpp), so are the twins'
// populations (the tap's kept loads; nothing is packed before the sweep), and the filter is summed
// axis by axis (full_weighting_axes: each row's x part once per twin x, then added with the
// row's weight), in the sweep's row order; with the other operators f_neq is computed here
// from the populations and the 27 terms are added in Field order.
// Either order is fixed by the decomposition, so a run repeats bitwise.
#pragma once

#include <mpi.h>

#include <cstdint>
#include <vector>

#include "winglbm/grid/field.hpp"
#include "winglbm/lbm/row_tap.hpp"
#include "winglbm/parallel/population_transfer.hpp"
#include "winglbm/refinement/interface_plan.hpp"
#include "winglbm/refinement/restriction.hpp"

namespace winglbm {

template <class T>
class FineToCoarse {
 public:
  FineToCoarse(const InterfaceLevels<T>& levels, const Restriction& restriction,
               RestrictionFilter filter = RestrictionFilter::full_weighting);
  FineToCoarse(const FineToCoarse&) = delete;  // the row tap calls back into this object
  FineToCoarse& operator=(const FineToCoarse&) = delete;

  // Collective: this rank's border-layer coarse nodes from the fine level (every step).
  // `fine_at`, `coarse_at` (here and below): where each level's populations lie now
  // (Level::slots()).
  void restrict_to(const Field<T>& fine, const PopulationSlots& fine_at, Field<T>& coarse,
                   const PopulationSlots& coarse_at) {
    border_.apply(fine, fine_at, coarse, coarse_at, restriction_);
  }
  // The same in three parts, so that the packing of the fine nodes follows a sweep that reads
  // `fine` (two_level_grid.cpp): start_border(); pack_border_until(fine, limit) for the nodes
  // at Field offsets below `limit`, as the sweep passes them; finish_border (collective) packs
  // the rest, exchanges and restricts. `fine` must not change in between, unless everything
  // was packed already (limit INT64_MAX): then finish_border reads nothing of it.
  void start_border() { border_.start(false); }
  void pack_border_until(const Field<T>& fine, const PopulationSlots& fine_at, std::int64_t limit) {
    border_.pack_until(fine, fine_at, limit);
  }
  // The same with everything taken from the sweep itself: start_border_tapped() returns the
  // row tap (lbm/row_tap.hpp) to hand to the first fine sweep, whose operator must have one
  // (BGK), and whose rows then add their stencil nodes' terms to the partial sums as it relaxes
  // them (in its order: each partial sum's order of terms is the sweep's, fixed by the
  // decomposition) and hand over the twins' populations as it loaded them (the rows holding
  // twins keep their tapped lines' populations: every twin lies in a tapped line of its row,
  // the middle of an x-run). Nothing is packed before the sweep, which must be that one whole
  // sweep, before finish_border. nullptr when there is no filter (then pack_border_until as
  // above).
  RowTap<T>* start_border_tapped();
  void finish_border(const Field<T>& fine, const PopulationSlots& fine_at, Field<T>& coarse,
                     const PopulationSlots& coarse_at) {
    sum_tapped_rows();  // the sweep's last rows
    border_.finish(fine, fine_at, coarse, coarse_at, restriction_);
  }
  // Collective: the deeper restricted coarse nodes (for output; no effect on the dynamics).
  void restrict_interior(const Field<T>& fine, const PopulationSlots& fine_at, Field<T>& coarse,
                         const PopulationSlots& coarse_at) {
    interior_.apply(fine, fine_at, coarse, coarse_at, restriction_);
  }

  std::int64_t border_nodes() const { return border_.nodes(); }
  std::int64_t interior_nodes() const { return interior_.nodes(); }
  std::int64_t restricted_nodes() const { return border_nodes() + interior_nodes(); }
  std::int64_t filtered_nodes() const;
  std::size_t bytes() const {
    return border_.bytes() + interior_.bytes() +
           (tap_.head.size() + tap_.tail.size()) * sizeof(std::int32_t) + tap_.keep.size() +
           (tap_.buffer.size() + tap_.populations.size()) * sizeof(typename RowTap<T>::Line);
  }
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
    // The row tap's plan, the filter summed axis by axis (full_weighting_axes): local fine row
    // r = y + ny z has the x-runs [row_run[r], row_run[r + 1]). A run is the x part of the
    // stencils of one twin x in that row (its up to 3 nodes with their x weights), summed once
    // and added to each of its targets: the partial sums of the coarse nodes whose stencils
    // hold the row, with the row's weight w_y w_z. 9 additions to partial sums per border node
    // where the row tap's plan is dense, against the 27 of `shares`.
    struct XRun {
      std::int32_t x[3];
      double weight[3];
      std::int32_t count;
      std::int32_t first_target;  // [first_target, the next run's), in `targets`
    };
    std::vector<std::int32_t> row_run;
    std::vector<XRun> runs;  // the last one an end marker (no nodes)
    std::vector<Share> targets;
    // The twins this rank sends (transfer), row by row for the row tap: row r's are
    // [row_twin[r], row_twin[r + 1]) in `row_twins`, each the node x of its row that goes to
    // destination `to` as its k-th node.
    struct RowTwin {
      std::int32_t x, to;
      std::int64_t k;
    };
    std::vector<std::int32_t> row_twin;
    std::vector<RowTwin> row_twins;
    std::vector<T*> twins_out;  // per destination: transfer.packing_buffer, set by start(true)
    int ny = 0;
    // tapped: the stencil nodes' terms and the twins' populations come from accumulate_row
    void start(bool tapped);
    void accumulate_row(int y, int z, const typename RowTap<T>::Line* tapped,
                        const typename RowTap<T>::Line* kept);
    // stencil nodes up to `to`
    void accumulate(const Field<T>& fine, const PopulationSlots& at, std::size_t to);
    void pack_until(const Field<T>& fine, const PopulationSlots& at, std::int64_t limit);
    void finish(const Field<T>& fine, const PopulationSlots& fine_at, Field<T>& coarse,
                const PopulationSlots& coarse_at, const Restriction& restriction);
    template <bool by_moment>  // restriction.rescale.by_moment()
    void store(Field<T>& coarse, const PopulationSlots& at, const Restriction& restriction) const;
    void apply(const Field<T>& fine, const PopulationSlots& fine_at, Field<T>& coarse,
               const PopulationSlots& coarse_at, const Restriction& restriction) {
      start(false);
      finish(fine, fine_at, coarse, coarse_at, restriction);
    }
    std::int64_t nodes() const { return std::int64_t(coarse_offset.size()); }
    std::size_t bytes() const;
  };
  Restriction restriction_;
  Set border_, interior_;
  RowTap<T> tap_;  // the border set's (start_border_tapped)
  // The rows the tap has handed and the sum has not used yet, in the sweep's order, summed
  // tap_rows_per_batch at a time rather than one by one between the sweep's rows (why 8:
  // docs/design/refinement.md, "The tapped rows summed eight at a time").
  struct TappedRow {
    int y, z;
    const typename RowTap<T>::Line *tapped, *kept;
  };
  static constexpr std::size_t tap_rows_per_batch = 8;
  std::vector<TappedRow> tapped_rows_;
  void sum_tapped_rows();
};

}  // namespace winglbm
