// Coarse -> fine: the fine block's interface layer rebuilt from the coarse level.
//
// The scheme (multi-block LBM of Inamuro 2012, following Yu, Mei & Shyy 2002 and Dupuis &
// Chopard 2003; the paper's section 4):
//  * After each fine sweep, the populations of the outermost fine layer on an interface face
//    that would come from beyond the block are unknown. All 15 populations of every node of
//    that layer are therefore rebuilt from the coarse level, which is computed on the whole
//    domain, so the layer is a pure boundary condition for the fine interior. (Rebuilding
//    only the unknown ones, those with c_i pointing into the block, 5 of 15 on a face, was
//    tried: a third of the fill's memory traffic, 5.1 -> 3.1 ms and 3.9 -> 2.4 ms per
//    sub-step at the paper's 121^3 block, and as stable in the vortex test with the
//    restriction filter, stabler without it; but the ground-effect case H = 1L, L = 16
//    diverged at t/T = 2.37 instead of 2.94, and at L = 20, stable to 4 periods with all 15,
//    at t/T = 3.24; rebuilding all 15 within 4 fine nodes of the wall still diverged at
//    2.58. The whole layer rebuilt is what keeps the wall-interface corner stable.)
//  * Space: an interface node lies on a coarse grid plane (origin and extent are even). Along
//    each of the face's two tangential axes it either coincides with a coarse node or lies
//    midway between two, where the coarse populations are interpolated with the cubic
//    4-point Lagrange weights of lagrange.hpp (tensor product on the face, 16 coarse nodes
//    at most; one-sided next to a wall; wrapped on a periodic axis). Error O(dx^4).
//  * Time: fine step 1 of a coarse step t -> t+2 ends at t+1, between coarse states. The
//    interpolated populations I(t) of the last coarse steps are kept, and
//      linear (default): f(t+1) =  1/2 I(t) + 1/2 I(t+2)                 error O(dt^2)
//      quadratic:        f(t+1) = -1/8 I(t-2) + 3/4 I(t) + 3/8 I(t+2)   error O(dt^3)
//    (linear on the first coarse step after priming, when I(t-2) does not exist yet). Fine
//    step 2 ends at t+2 and takes I(t+2) itself. Linear is the default: it maps the period-2
//    oscillation I = (-1)^n to 0 and quadratic maps it to 1/2, feeding the fine level a mode
//    that BGK barely damps near tau = 1/2. Measured, quadratic goes unstable at tau_f = 0.52
//    (vortex at Mach 0.02) where linear is stable down to 0.51 and uniform levels lower still,
//    and the two give the same Taylor-Green errors to 0.1 %.
//  * Lattice change: f = f^eq(p, u) + tau_f / (2 tau_c) (f_I - f^eq(p, u)), with (p, u) the
//    moments of the interpolated f_I (rescale.hpp); interpolation and the split commute to
//    the order of the scheme, and splitting last keeps the moments exactly interpolated.
//    With TRT or MRT each moment group's part is rescaled by its own times (rescale.hpp).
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
#include "winglbm/parallel/decomposition.hpp"
#include "winglbm/parallel/population_transfer.hpp"
#include "winglbm/refinement/block_geometry.hpp"
#include "winglbm/refinement/rescale.hpp"

namespace winglbm {

enum class TimeInterpolation { linear, quadratic };

template <class T>
class CoarseToFine {
 public:
  // `comm`: a communicator over the ranks of both decompositions, in their rank numbering.
  CoarseToFine(MPI_Comm comm, const BlockGeometry& block, const Decomposition& coarse,
               const Decomposition& fine, const Field<T>& coarse_layout,
               const Field<T>& fine_layout, double tau_fine, double tau_coarse,
               TimeInterpolation time, const CollisionSpec& collision = {});

  // Posts the messages carrying the coarse stencil populations of the current coarse state.
  void post(const Field<T>& coarse);
  // Waits for them and interpolates in space: I at the new coarse time, per interface node.
  void complete();
  // The interface layer of `fine` after fine sub-step 1 (time-interpolated) or 2.
  void fill(Field<T>& fine, int substep) const;
  // After sub-step 2: the new coarse time becomes the current one.
  void advance();
  // Makes the current coarse state the only history (at the start, or after the block moved).
  void prime(const Field<T>& coarse);

  // Inspection, for tests and `check`.
  std::int64_t interface_nodes() const { return std::int64_t(fine_offset_.size()); }
  const std::vector<Index3>& interface_node_positions() const { return fine_node_; }  // fine q
  // Spatially interpolated population i of interface node n at the newest coarse time.
  double latest(std::int64_t n, int i) const { return history_[newest_][i * padded_nodes_ + n]; }
  // The global linear coarse index of each node in the receive buffer, and the buffer
  // positions (node index) and weights of each interface node's stencil.
  const std::vector<std::int64_t>& received_coarse_nodes() const { return received_node_; }
  std::vector<std::pair<std::int64_t, double>> stencil_of(std::int64_t n) const;
  std::size_t bytes() const;
  // About bytes() of the rank whose fine box is `fine`, before the plan exists.
  static std::size_t bytes_for(const BlockGeometry& block, const Box& fine);

 private:
  struct Entry {
    std::int64_t node;  // position in the receive buffer, in nodes
    double weight;
  };
  // fill() with the weights of I(t-2), I(t), I(t+2); by_moment: rescale.by_moment().
  template <bool by_moment>
  void fill_weighted(Field<T>& fine, double w_old, double w_cur, double w_new) const;
  PopulationTransfer<T> transfer_;
  NonEquilibriumRescale rescale_;
  TimeInterpolation time_;
  std::vector<std::int64_t> fine_offset_;  // Field offset of each owned interface node
  std::vector<Index3> fine_node_;          // its fine index q
  std::vector<std::int64_t> first_entry_;  // stencil of node n: [first_entry_[n], [n + 1])
  std::vector<Entry> entries_;
  std::vector<std::int64_t> received_node_;
  // I at t - 2, t, t + 2 (ring), component-major: population i of node n at
  // [i * padded_nodes_ + n], each component padded (with zeros) to whole SIMD vectors of nodes
  // so that the fill loads 8 nodes' values as one vector.
  std::array<std::vector<double>, 3> history_;
  std::int64_t padded_nodes_ = 0;
  int newest_ = 2, current_ = 1, oldest_ = 0;
  int levels_ = 0;  // coarse times held
};

}  // namespace winglbm
