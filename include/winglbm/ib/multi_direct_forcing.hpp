// The immersed boundary of the paper (Appendix A.3): Wang et al. (2008) multi-direct forcing
// with Peskin's 4-point delta, then the forcing step (A.9), and the force (A.20) and power
// (A.21) it implies.
//
// Parallel scheme (DESIGN.md section 4): each rank evaluates the delta sums only over the
// nodes it owns; the per-point partial sums of interpolated velocity are added up over all
// ranks by a Reducer (sum_over_ranks in a run, anything that sums in a unit test). Spreading
// then needs no ghost nodes: every rank adds to its own nodes the share of every point's force.
// The class itself does no communication.
//
// Which sums are reduced: built from a Decomposition, the forcing knows the rank grid's cut
// planes, and a point whose 4 x 4 x 4 support crosses none of them lies on one rank only,
// whose partial sum is already the whole sum. The initial interpolation (A.13) and those of
// the iterations (A.16) then reduce only the points whose supports cross a cut (every rank
// finds the same ones from the same positions); a rank's values of another rank's unshared
// points are left unset, and nothing reads them (their spreading touches no node here). The
// final interpolation, whose velocities give the slip and the power (A.21), likewise reduces
// the shared points only, with the force (A.20) and the unshared points' power and squared
// slip (each summed on its one rank) riding in the same sum. With the Box constructor (no rank
// grid) every point is treated as shared.
//
// Units: the level's lattice units with node spacing 1 (the fine level), positions measured
// from the level's global node (0, 0, 0). Sh/dt = 1/dx = 1, so eq. (A.13) is g = U - u* and
// eq. (A.15) is u = u* + g.
#pragma once

#include <mpi.h>

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include "winglbm/grid/field.hpp"
#include "winglbm/ib/lagrangian_points.hpp"
#include "winglbm/ib/peskin_delta.hpp"
#include "winglbm/lattice/population_slots.hpp"
#include "winglbm/parallel/decomposition.hpp"

namespace winglbm::ib {

struct ForcingResult {
  Eigen::Vector3d force{0, 0, 0};  // F_aero = -sum_x g(x) dx^3, eq. (A.20)
  double power = 0;                // P = sum_k g(X_k) . u(X_k) dV, eq. (A.21)
  double rms_slip = 0;             // sqrt(mean_k |U_k - u(X_k)|^2) after the forcing
};

// total[0 .. count) = the sum over every rank of partial[0 .. count) (collective where the
// points are shared among ranks).
using Reducer = std::function<void(const double* partial, double* total, int count)>;

// The sum over the ranks of `comm` (MPI_Allreduce).
Reducer sum_over_ranks(MPI_Comm comm);

template <class T>
class MultiDirectForcing {
 public:
  // `iterations`: the corrections of eqs. (A.14)-(A.17) after the initial force (A.13); the
  // paper uses 5. Zero gives plain direct forcing. `owned`: this rank's nodes (global
  // indices); `reduce` sums the per-point partial sums over the ranks.
  MultiDirectForcing(const Box& owned, int iterations, Reducer reduce);
  // The sum over the decomposition's communicator; its rank grid's cut planes decide which
  // points are shared.
  MultiDirectForcing(const Decomposition& decomposition, int iterations);

  // `f`: this rank's populations after streaming and walls (eq. (A.8)): u* = sum c_i f_i.
  // Adds the forcing term of eq. (A.9) to them and returns force and power. `points.X` in
  // the level's node coordinates. Collective where the reducer is.
  // `slots`: where f_i of a node lies in `f` (lattice/population_slots.hpp); canonical if omitted.
  ForcingResult apply(Field<T>& f, const PopulationSlots& slots, const LagrangianPoints& points);
  ForcingResult apply(Field<T>& f, const LagrangianPoints& points) {
    return apply(f, PopulationSlots::of(f, Parity::canonical), points);
  }

  // The points of the last apply() whose sums were reduced over the ranks in its iterations.
  std::size_t shared_points() const { return shared_points_.size(); }
  // The seconds spent in the reducer so far (MPI_Wtime around each call): the sums over the
  // ranks, with the waits for slower ranks that they hold.
  double reduce_seconds() const { return reduce_seconds_; }

  // True when every point's 4 x 4 x 4 support lies inside the level's nodes [0, n) on every
  // axis (margin: nodes that must stay clear of the level's edges, e.g. 1 for an interface).
  static bool supports_inside(const LagrangianPoints& points, const Index3& nodes, int margin);

 private:
  // For the nodes of this rank that some support touches: their local index and u*; per
  // point, its x weights and its owned support rows (first node, w_y w_z).
  void build_stencils(const Field<T>& f, const PopulationSlots& slots,
                      const LagrangianPoints& points);
  // Whether each point's support (`supports_`, from build_stencils) crosses a cut plane of
  // the rank grid (all points, without the cuts).
  void find_shared();
  // u(X_k) = sum_x u(x) W(x - X_k) (eqs. A.10, A.16): this rank's partial sums.
  void local_sums(const std::vector<double>& node_u, std::vector<double>& point_u) const;
  // point_u summed over the ranks: the shared points' values only, or all if `all`. `extra`
  // (extra_count values, optional) is summed in the same reduction into extra_total.
  void reduce_points(std::vector<double>& point_u, bool all, const double* extra = nullptr,
                     double* extra_total = nullptr, int extra_count = 0);
  // g(x) = sum_k g(X_k) W(x - X_k) dV_k (eq. A.14) on this rank's touched nodes.
  void spread(const std::vector<double>& g_points, const Eigen::VectorXd& dV,
              std::vector<double>& g_nodes) const;

  Box owned_;
  int iterations_;
  Reducer reduce_;
  double reduce_seconds_ = 0;
  bool cuts_known_ = false;
  std::array<std::vector<int>, 3> cuts_;  // per axis: the first node of each box but the first
  std::vector<char> shared_;              // per point: its support crosses a cut
  std::vector<std::int32_t> shared_points_;
  // Per touched node: its local linear index, or `phantom` (beyond the box in x, build_stencils).
  static constexpr std::int64_t phantom = -1;
  std::vector<std::int64_t> node_index_;
  std::vector<double> node_u_star_;      // 3 per touched node
  std::vector<double> x_weight_;         // 12 per point: each node's w_x thrice, 0 beyond the box
  std::vector<std::int32_t> row_slot_;   // per support row: its first node's number
  std::vector<double> row_weight_;       // per support row: w_y w_z
  std::vector<std::int32_t> row_begin_;  // per point, into row_slot_ / row_weight_
  std::vector<std::int32_t> slot_of_;    // build_stencils' scratch: node number by position
  // Scratch kept between forcings (no allocation, no page faults per step).
  std::vector<DeltaSupport> supports_;
  std::vector<std::int64_t> at_;
  std::vector<double> partial_, reduced_, g_points_, g_nodes_, u_points_, u_star_local_,
      u_star_points_;
};

}  // namespace winglbm::ib
