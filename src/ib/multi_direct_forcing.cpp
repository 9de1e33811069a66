#include "winglbm/ib/multi_direct_forcing.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "winglbm/grid/prefetch.hpp"
#include "winglbm/ib/peskin_delta.hpp"
#include "winglbm/lattice/d3q15.hpp"

namespace winglbm::ib {

Reducer sum_over_ranks(MPI_Comm comm) {
  return [comm](const double* partial, double* total, int count) {
    MPI_Allreduce(partial, total, count, MPI_DOUBLE, MPI_SUM, comm);
  };
}

template <class T>
MultiDirectForcing<T>::MultiDirectForcing(const Box& owned, int iterations, Reducer reduce)
    : owned_(owned), iterations_(iterations), reduce_(std::move(reduce)) {}

template <class T>
MultiDirectForcing<T>::MultiDirectForcing(const Decomposition& decomposition, int iterations)
    : MultiDirectForcing(decomposition.box, iterations, sum_over_ranks(decomposition.comm)) {
  // The boxes are split_lo's parts of each axis (parallel/decomposition.hpp): every rank
  // knows every cut.
  for (int a = 0; a < 3; ++a)
    for (int k = 1; k < decomposition.dims[a]; ++k)
      cuts_[std::size_t(a)].push_back(split_lo(decomposition.global[a], decomposition.dims[a], k));
  cuts_known_ = true;
}

template <class T>
void MultiDirectForcing<T>::find_shared() {
  const std::size_t n = supports_.size();
  shared_.assign(n, cuts_known_ ? 0 : 1);
  if (cuts_known_)
    for (std::size_t k = 0; k < n; ++k) {
      const DeltaSupport& s = supports_[k];
      bool crosses = false;
      for (int a = 0; a < 3; ++a)  // nodes first .. first + 3 on both sides of a cut c
        for (int c : cuts_[std::size_t(a)])
          crosses = crosses || (s.first[a] < c && c <= s.first[a] + 3);
      shared_[k] = crosses ? 1 : 0;
    }
  shared_points_.clear();
  for (std::size_t k = 0; k < n; ++k)
    if (shared_[k]) shared_points_.push_back(std::int32_t(k));
}

template <class T>
bool MultiDirectForcing<T>::supports_inside(const LagrangianPoints& points, const Index3& nodes,
                                            int margin) {
  for (Eigen::Index k = 0; k < points.size(); ++k) {
    const DeltaSupport s = peskin_support(points.X.col(k));
    for (int a = 0; a < 3; ++a)
      if (s.first[a] < margin || s.first[a] + 3 > nodes[a] - 1 - margin) return false;
  }
  return true;
}

template <class T>
void MultiDirectForcing<T>::build_stencils(const Field<T>& f, const PopulationSlots& slots,
                                           const LagrangianPoints& points) {
  const Box& box = owned_;
  const Eigen::Index n = points.size();
  // The support of a point is separable, W = w_x w_y w_z (eq. (A.11)): it is kept as its x
  // weights and, per row (y, z) of its 4 x 4 support rows that this rank owns, w_y w_z and the
  // number of the row's first node; the row's four nodes are numbered consecutively. Across a
  // rank cut in x a row's nodes beyond the box are numbered too (phantoms: no population, u = 0)
  // and the point's x weights there are 0, so no sum reads them and no spreading adds to them.
  // First pass: the box of nodes (phantoms included) that some support row touches.
  Box near{box.hi, box.lo};
  supports_.resize(static_cast<std::size_t>(n));
  auto touches_box = [&](const DeltaSupport& s) {
    for (int a = 0; a < 3; ++a)
      if (s.first[a] + 4 <= box.lo[a] || s.first[a] >= box.hi[a]) return false;
    return true;
  };
  for (Eigen::Index k = 0; k < n; ++k) {
    const DeltaSupport& s = supports_[std::size_t(k)] = peskin_support(points.X.col(k));
    if (!touches_box(s)) continue;
    near.lo[0] = std::min(near.lo[0], s.first[0]);
    near.hi[0] = std::max(near.hi[0], s.first[0] + 4);
    for (int a = 1; a < 3; ++a) {
      near.lo[a] = std::min(near.lo[a], std::max(s.first[a], box.lo[a]));
      near.hi[a] = std::max(near.hi[a], std::min(s.first[a] + 4, box.hi[a]));
    }
  }
  std::vector<std::int64_t>& at = at_;  // per row: its first node's position in `near`
  at.clear();
  row_weight_.clear();
  row_begin_.assign(std::size_t(n) + 1, 0);
  x_weight_.resize(12 * std::size_t(n));
  const Index3 m{std::max(near.size(0), 0), std::max(near.size(1), 0), std::max(near.size(2), 0)};
  for (Eigen::Index k = 0; k < n; ++k) {
    const DeltaSupport& s = supports_[std::size_t(k)];
    for (int a = 0; a < 4; ++a) {
      const int x = s.first[0] + a;
      const double w = x < box.lo[0] || x >= box.hi[0] ? 0.0 : s.w[0][a];
      for (int c = 0; c < 3; ++c) x_weight_[12 * std::size_t(k) + 3 * a + c] = w;
    }
    if (!touches_box(s)) {  // no rows: another rank's point
      row_begin_[std::size_t(k) + 1] = std::int32_t(at.size());
      continue;
    }
    for (int c = 0; c < 4; ++c) {
      const int z = s.first[2] + c;
      if (z < box.lo[2] || z >= box.hi[2]) continue;
      for (int b = 0; b < 4; ++b) {
        const int y = s.first[1] + b;
        if (y < box.lo[1] || y >= box.hi[1]) continue;
        at.push_back((std::int64_t(z - near.lo[2]) * m[1] + (y - near.lo[1])) * m[0] +
                     (s.first[0] - near.lo[0]));
        row_weight_.push_back(s.w[1][b] * s.w[2][c]);
      }
    }
    row_begin_[std::size_t(k) + 1] = std::int32_t(at.size());
  }
  // The touched nodes, numbered in the order of their position in `near` (z, y, x: a scan of
  // `near`, no sort), so that a row's four are consecutive, and each row's first node number.
  slot_of_.assign(std::size_t(m[0]) * m[1] * m[2], -1);
  for (std::int64_t p : at)
    for (int a = 0; a < 4; ++a) slot_of_[std::size_t(p + a)] = 0;
  node_index_.clear();
  for (int z = 0; z < m[2]; ++z)
    for (int y = 0; y < m[1]; ++y)
      for (int x = 0; x < m[0]; ++x) {
        std::int32_t& slot = slot_of_[(std::size_t(z) * m[1] + y) * m[0] + x];
        if (slot < 0) continue;
        slot = std::int32_t(node_index_.size());
        const int gx = near.lo[0] + x;
        node_index_.push_back(
            gx < box.lo[0] || gx >= box.hi[0]
                ? phantom
                : f.index(gx - box.lo[0], near.lo[1] + y - box.lo[1], near.lo[2] + z - box.lo[2]));
      }
  row_slot_.resize(at.size());
  for (std::size_t r = 0; r < at.size(); ++r) row_slot_[r] = slot_of_[std::size_t(at[r])];
  // u* at the touched nodes (eq. (A.6) on the streamed populations); 0 at the phantoms.
  node_u_star_.assign(3 * node_index_.size(), 0.0);
  const T* base = f.component(0);
  for (std::size_t j = 0; j < node_index_.size(); ++j) {
    // The touched nodes lie scattered through the field: their lines asked for ahead.
    if (j + prefetch_ahead < node_index_.size() && node_index_[j + prefetch_ahead] != phantom)
      prefetch_populations_read(base, slots, node_index_[j + prefetch_ahead]);
    if (node_index_[j] == phantom) continue;
    T fi[d3q15::Q];
    for (int i = 0; i < d3q15::Q; ++i) fi[i] = base[slots.at[i] + node_index_[j]];
    const d3q15::Moments mo = d3q15::moments(fi);
    node_u_star_[3 * j] = mo.ux;
    node_u_star_[3 * j + 1] = mo.uy;
    node_u_star_[3 * j + 2] = mo.uz;
  }
}

template <class T>
void MultiDirectForcing<T>::local_sums(const std::vector<double>& node_u,
                                       std::vector<double>& point_u) const {
  // eqs. (A.10), (A.16) over this rank's nodes, W = w_x w_y w_z: a row's four nodes are 12
  // consecutive values (u_x, u_y, u_z of each), weighted by the row's w_y w_z and added into 12
  // lanes; the point's x weights, the same for all its rows, weight the lanes once at the end.
  // The lanes are locals: through point_u[] the compiler must assume that each store may change
  // node_u.
  const std::size_t n = row_begin_.size() - 1;
  point_u.resize(3 * n);
  for (std::size_t k = 0; k < n; ++k) {
    const double* wx = &x_weight_[12 * k];
    double lanes[12] = {};
    for (std::int32_t r = row_begin_[k]; r < row_begin_[k + 1]; ++r) {
      const double* u = &node_u[3 * std::size_t(row_slot_[r])];
      const double w = row_weight_[r];
#pragma omp simd
      for (int e = 0; e < 12; ++e) lanes[e] += w * u[e];
    }
    for (int c = 0; c < 3; ++c)
      point_u[3 * k + c] = (wx[c] * lanes[c] + wx[3 + c] * lanes[3 + c]) +
                           (wx[6 + c] * lanes[6 + c] + wx[9 + c] * lanes[9 + c]);
  }
}

template <class T>
void MultiDirectForcing<T>::reduce_points(std::vector<double>& point_u, bool all,
                                          const double* extra, double* extra_total,
                                          int extra_count) {
  const std::size_t n = point_u.size() / 3;
  const std::size_t m = all ? n : shared_points_.size();
  auto point = [&](std::size_t j) { return all ? j : std::size_t(shared_points_[j]); };
  partial_.resize(3 * m + std::size_t(extra_count));
  for (std::size_t j = 0; j < m; ++j)
    for (int a = 0; a < 3; ++a) partial_[3 * j + a] = point_u[3 * point(j) + a];
  for (int i = 0; i < extra_count; ++i) partial_[3 * m + std::size_t(i)] = extra[i];
  if (partial_.empty()) return;  // the same on every rank: the shared set is everyone's
  reduced_.resize(partial_.size());
  const double t0 = MPI_Wtime();
  reduce_(partial_.data(), reduced_.data(), int(partial_.size()));
  reduce_seconds_ += MPI_Wtime() - t0;
  for (std::size_t j = 0; j < m; ++j)
    for (int a = 0; a < 3; ++a) point_u[3 * point(j) + a] = reduced_[3 * j + a];
  for (int i = 0; i < extra_count; ++i) extra_total[i] = reduced_[3 * m + std::size_t(i)];
}

template <class T>
void MultiDirectForcing<T>::spread(const std::vector<double>& g_points, const Eigen::VectorXd& dV,
                                   std::vector<double>& g_nodes) const {
  std::fill(g_nodes.begin(), g_nodes.end(), 0.0);
  for (std::size_t k = 0; k + 1 < row_begin_.size(); ++k) {
    const double dv = dV(Eigen::Index(k));
    // The point's w_x g dV for the 12 values of a row's four nodes, in locals: g_nodes' stores
    // could otherwise change them for the compiler, which would load them again for every row.
    double share[12];
    for (int e = 0; e < 12; ++e) share[e] = x_weight_[12 * k + e] * (g_points[3 * k + e % 3] * dv);
    const std::int32_t end = row_begin_[k + 1];
    for (std::int32_t r = row_begin_[k]; r < end; ++r) {
      const double w = row_weight_[r];
      double* g = &g_nodes[3 * std::size_t(row_slot_[r])];  // 4 nodes, 3 values each
#pragma omp simd
      for (int e = 0; e < 12; ++e) g[e] += w * share[e];
    }
  }
}

template <class T>
ForcingResult MultiDirectForcing<T>::apply(Field<T>& f, const PopulationSlots& slots,
                                           const LagrangianPoints& points) {
  const Eigen::Index n = points.size();
  build_stencils(f, slots, points);
  find_shared();
  const std::size_t nodes = node_index_.size();

  // Step 0, eq. (A.13): g_0(X_k) = U_k - u*(X_k). The interpolation is linear, so the
  // velocity of an iteration at a point, sum_x W (u* + g_l) (eqs. (A.15), (A.16)), is u*(X_k)
  // plus the interpolated force: only the latter is summed again in each iteration.
  std::vector<double>& u_star_local = u_star_local_;  // this rank's partial sums of u*
  local_sums(node_u_star_, u_star_local);
  std::vector<double>& u_star = u_star_points_;  // the whole u*(X_k) where this rank needs it
  u_star = u_star_local;
  reduce_points(u_star, false);
  std::vector<double>& g_points = g_points_;
  g_points.resize(3 * std::size_t(n));
  for (Eigen::Index k = 0; k < n; ++k)
    for (int a = 0; a < 3; ++a) g_points[3 * k + a] = points.U(a, k) - u_star[3 * k + a];

  std::vector<double>& g_nodes = g_nodes_;
  std::vector<double>& g_at_points = u_points_;  // sum_x W g_l(x) at each point
  g_nodes.resize(3 * nodes);
  for (int l = 0; l < iterations_; ++l) {
    spread(g_points, points.dV, g_nodes);  // eq. (A.14)
    local_sums(g_nodes, g_at_points);      // eq. (A.16), less u*(X_k)
    reduce_points(g_at_points, false);
    for (Eigen::Index k = 0; k < n; ++k)  // eq. (A.17)
      for (int a = 0; a < 3; ++a)
        g_points[3 * k + a] += points.U(a, k) - (u_star[3 * k + a] + g_at_points[3 * k + a]);
  }
  spread(g_points, points.dV, g_nodes);  // the final g(x)

  // The forcing step, eq. (A.9), on this rank's touched nodes.
  ForcingResult r;
  Eigen::Vector3d local_g(0, 0, 0);
  T* base = f.component(0);
  for (std::size_t m = 0; m < nodes; ++m) {
    if (m + prefetch_ahead < nodes && node_index_[m + prefetch_ahead] != phantom)
      prefetch_populations_write(base, slots, node_index_[m + prefetch_ahead]);
    if (node_index_[m] == phantom) continue;
    T fi[d3q15::Q];
    T* p = base + node_index_[m];
    for (int i = 0; i < d3q15::Q; ++i) fi[i] = p[slots.at[i]];
    d3q15::add_force(fi, g_nodes[3 * m], g_nodes[3 * m + 1], g_nodes[3 * m + 2]);
    for (int i = 0; i < d3q15::Q; ++i) p[slots.at[i]] = fi[i];
    local_g += Eigen::Vector3d(g_nodes[3 * m], g_nodes[3 * m + 1], g_nodes[3 * m + 2]);
  }
  // The velocity after forcing at every point, u(X_k): this rank's partial sums of u* and of
  // the final g. From it the power (A.21) and the remaining slip. A point that is not shared
  // has its whole u on one rank only, which adds its power and squared slip to the reduction,
  // beside the force's sum (A.20); the shared points' u is summed in the same reduction, and
  // their power and slip are added on every rank alike after it.
  std::vector<double>& u_at_points = g_at_points;
  local_sums(g_nodes, u_at_points);
  for (std::size_t m = 0; m < u_at_points.size(); ++m) u_at_points[m] += u_star_local[m];
  auto add_point = [&](Eigen::Index k, double& power, double& slip2) {
    for (int a = 0; a < 3; ++a) {
      power += g_points[3 * k + a] * u_at_points[3 * k + a] * points.dV(k);
      const double d = points.U(a, k) - u_at_points[3 * k + a];
      slip2 += d * d;
    }
  };
  double local[5] = {local_g[0], local_g[1], local_g[2], 0.0, 0.0}, total[5] = {};
  for (Eigen::Index k = 0; k < n; ++k)
    if (!shared_[std::size_t(k)] && row_begin_[k] < row_begin_[k + 1])
      add_point(k, local[3], local[4]);
  reduce_points(u_at_points, false, local, total, 5);
  r.force = -Eigen::Vector3d(total[0], total[1], total[2]);  // eq. (A.20)
  r.power = total[3];
  double slip2 = total[4];
  for (std::int32_t k : shared_points_) add_point(k, r.power, slip2);
  r.rms_slip = n > 0 ? std::sqrt(slip2 / double(n)) : 0.0;
  return r;
}

template class MultiDirectForcing<double>;
template class MultiDirectForcing<float>;

}  // namespace winglbm::ib
