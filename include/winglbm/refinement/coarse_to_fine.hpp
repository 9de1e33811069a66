// Coarse -> fine: the fine block's interface layer rebuilt from the coarse level, with the
// numerics of prolongation.hpp; this class only plans and moves the values.
//
// After each fine sweep, the populations of the outermost fine layer on an interface face
// that would come from beyond the block are unknown. All 15 populations of every node of that
// layer are rebuilt from the coarse level, which is computed on the whole domain, so the layer
// is a pure boundary condition for the fine interior. (Rebuilding only the 5 unknown ones
// made the wall-interface corner of the ground-effect case diverge: docs/design/refinement.md.)
// An interface node lies on a coarse grid plane (origin and extent are even), so its stencil
// is the tensor product over the face's two tangential axes (up to 4 x 4 coarse nodes).
// In place, the layer's nodes on the x faces outside the y and z faces, alone in their 15
// cache lines, may be handed to the next sweep instead of stored (x_ends(), lbm/row_ends.hpp;
// docs/design/refinement.md, "The x faces handed to the next sweep in registers").
//
// Parallel plan: each rank lists, for the interface nodes it owns on the fine level, the
// coarse stencil nodes and their owners (from the coarse decomposition), once per node and
// owner; exchange_wanted tells the owners, and every coarse step moves exactly those
// populations with non-blocking messages (PopulationTransfer). Rebuild (construct anew) when
// the block moves.
#pragma once

#include <mpi.h>

#include <array>
#include <cstdint>
#include <vector>

#include "winglbm/grid/field.hpp"
#include "winglbm/lattice/d3q15.hpp"
#include "winglbm/lbm/row_ends.hpp"
#include "winglbm/parallel/population_transfer.hpp"
#include "winglbm/refinement/interface_plan.hpp"
#include "winglbm/refinement/node_simd.hpp"
#include "winglbm/refinement/prolongation.hpp"

namespace winglbm {

template <class T>
class CoarseToFine {
 public:
  CoarseToFine(const InterfaceLevels<T>& levels, const Prolongation& prolongation,
               TimeInterpolation time);

  // Posts the messages carrying the coarse stencil populations of the current coarse state.
  // `at` (here and below): where the level's populations lie now (Level::slots()).
  void post(const Field<T>& coarse, const PopulationSlots& at);
  // Waits for them and interpolates in space: I at the new coarse time, per interface node.
  void complete();
  // The interface layer of `fine` after fine sub-step 1 (time-interpolated) or 2. With
  // `hand_x_ends`, the layer's nodes on the block's x faces outside its y and z faces go to
  // x_ends() instead (lbm/row_ends.hpp), for the next in-place sweep to take (Level::step).
  void fill(Field<T>& fine, const PopulationSlots& at, int substep, bool hand_x_ends = false);
  // The last fill's handed nodes (the rows of this rank's fine box that have them).
  const RowEnds<T>& x_ends() const { return x_ends_; }
  // After sub-step 2: the new coarse time becomes the current one.
  void advance();
  // Makes the current coarse state the only history (at the start, or after the block moved).
  void prime(const Field<T>& coarse, const PopulationSlots& at);

  // Inspection, for tests and `check`.
  std::int64_t interface_nodes() const { return std::int64_t(fine_offset_.size()); }
  const std::vector<Index3>& interface_node_positions() const { return fine_node_; }  // fine q
  // Spatially interpolated population i of interface node n at the newest coarse time.
  double latest(std::int64_t n, int i) const { return history_[newest_][history_index(n, i)]; }
  // The global linear coarse index of each node in the receive buffer, and the buffer
  // positions (node index) and weights of each interface node's stencil.
  const std::vector<std::int64_t>& received_coarse_nodes() const { return received_node_; }
  std::vector<std::pair<std::int64_t, double>> stencil_of(std::int64_t n) const;
  std::size_t bytes() const;
  // About bytes() of the rank whose fine box is `fine`, before the plan exists.
  static std::size_t bytes_for(const BlockGeometry& block, const Box& fine);

 private:
  template <bool by_moment>  // prolongation_.rescale.by_moment()
  void fill_weighted(Field<T>& fine, const PopulationSlots& at, const TimeWeights& w, bool hand);
  PopulationTransfer<T> transfer_;
  Prolongation prolongation_;
  TimeInterpolation time_;
  std::vector<std::int64_t> fine_offset_;  // Field offset of each owned interface node
  std::vector<Index3> fine_node_;          // its fine index q
  // Per owned interface node: its index in x_ends_.values if it may be handed, else -1. These
  // are the nodes of rows that hold no other interface node: a fill stores them one per cache
  // line in each of the 15 populations (refinement.md).
  std::vector<std::int32_t> x_end_;
  RowEnds<T> x_ends_;
  std::vector<std::int64_t> first_entry_;  // stencil of node n: [first_entry_[n], [n + 1])
  std::vector<StencilNode> entries_;       // node: position in the receive buffer, in nodes
  std::vector<std::int64_t> received_node_;
  // I at t - 2, t, t + 2 (ring), in groups of `lanes` nodes (node_simd::lanes): the Q vectors
  // of group g (population i of its nodes at [(g Q + i) lanes, + lanes)) lie together, padded
  // with zeros to whole groups, so that the fill loads a group's 15 vectors from one stretch of
  // memory per time level. (Component-major, population i of all nodes together, made the
  // fill read 15 streams per level and its samples sat on those loads; grouped, the first
  // fill takes ~8 % less: docs/design/refinement.md.)
  static std::int64_t history_index(std::int64_t n, int i) {
    constexpr std::int64_t lanes = node_simd::lanes;
    return (n / lanes * d3q15::Q + i) * lanes + n % lanes;
  }
  // How many groups ahead the fill asks for the history's lines.
  static constexpr std::size_t history_groups_ahead = 8;
  std::array<std::vector<double>, 3> history_;
  std::int64_t padded_nodes_ = 0;
  int newest_ = 2, current_ = 1, oldest_ = 0;
  int levels_ = 0;  // coarse times held
};

}  // namespace winglbm
