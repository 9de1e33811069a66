#include "winglbm/refinement/coarse_to_fine.hpp"

#include <algorithm>
#include <stdexcept>
#include <utility>

#include "winglbm/grid/prefetch.hpp"
#include "winglbm/lattice/d3q15.hpp"
#include "winglbm/refinement/interface_plan.hpp"
#include "winglbm/refinement/lagrange.hpp"
#include "winglbm/refinement/node_simd.hpp"

namespace winglbm {

template <class T>
CoarseToFine<T>::CoarseToFine(MPI_Comm comm, const BlockGeometry& block,
                              const Decomposition& coarse, const Decomposition& fine,
                              const Field<T>& coarse_layout, const Field<T>& fine_layout,
                              double tau_fine, double tau_coarse, TimeInterpolation time,
                              const CollisionSpec& collision)
    : rescale_(NonEquilibriumRescale::to_fine(collision, tau_fine, tau_coarse)), time_(time) {
  int size = 1;
  MPI_Comm_size(comm, &size);
  const Index3 nc = block.coarse_nodes();

  // 1. The owned fine interface nodes and their stencils, as (global coarse index, weight).
  struct Wanted {
    std::int64_t coarse;
    double weight;
  };
  std::vector<Wanted> stencil;
  first_entry_.push_back(0);
  for_each_node(Box{{0, 0, 0}, fine_layout.interior()}, [&](int x, int y, int z) {
    const Index3 q{fine.box.lo[0] + x, fine.box.lo[1] + y, fine.box.lo[2] + z};
    if (!block.is_interface_node(q)) return;
    std::array<AxisStencil, 3> s;
    for (int a = 0; a < 3; ++a)
      s[a] = axis_stencil(block.fine_position(a, q[a]), nc[a], block.periodic[a]);
    // Tensor product, in an order fixed by the geometry alone so that the sums, and with
    // them the results, do not depend on the decomposition.
    for (int k = 0; k < s[2].count; ++k)
      for (int j = 0; j < s[1].count; ++j)
        for (int i = 0; i < s[0].count; ++i)
          stencil.push_back({linear_index({s[0].node[i], s[1].node[j], s[2].node[k]}, nc),
                             s[0].weight[i] * s[1].weight[j] * s[2].weight[k]});
    fine_offset_.push_back(fine_layout.index(x, y, z));
    fine_node_.push_back(q);
    first_entry_.push_back(std::int64_t(stencil.size()));
  });

  // 2. Each needed coarse node once per owner, sorted; the owners learn what to send.
  auto owner = [&](std::int64_t g) { return coarse.owner_of(from_linear_index(g, nc)); };
  std::vector<std::int64_t> needed;
  needed.reserve(stencil.size());
  for (const Wanted& w : stencil) needed.push_back(w.coarse);
  WantedPlan plan = plan_level_nodes(comm, needed, coarse, coarse_layout, nc, "CoarseToFine");
  transfer_ =
      PopulationTransfer<T>(comm, /*tag=*/301, std::move(plan.send_offsets), plan.recv_nodes());

  // 3. Stencil entries point into the receive buffer: sender segments in rank order, each in
  //    the sorted order it was asked in.
  for (int r = 0; r < size; ++r)
    received_node_.insert(received_node_.end(), plan.wanted[r].begin(), plan.wanted[r].end());
  entries_.reserve(stencil.size());
  for (const Wanted& w : stencil) {
    const int r = owner(w.coarse);
    entries_.push_back({transfer_.first_node_from(r) + plan.index_in(r, w.coarse), w.weight});
  }
  const std::int64_t lanes = node_simd::lanes;
  padded_nodes_ = (std::int64_t(fine_offset_.size()) + lanes - 1) / lanes * lanes;
  for (auto& h : history_) h.assign(std::size_t(padded_nodes_) * d3q15::Q, 0.0);
}

template <class T>
void CoarseToFine<T>::post(const Field<T>& coarse) {
  transfer_.post(coarse);
}

template <class T>
void CoarseToFine<T>::complete() {
  constexpr int Q = d3q15::Q;
  transfer_.wait();
  const T* in = transfer_.received().data();
  double* out = history_[newest_].data();
  for (std::size_t n = 0; n < fine_offset_.size(); ++n) {
    double acc[Q] = {};
    for (std::int64_t e = first_entry_[n]; e < first_entry_[n + 1]; ++e) {
      const T* f = in + entries_[e].node * Q;
      const double w = entries_[e].weight;
      for (int i = 0; i < Q; ++i) acc[i] += w * double(f[i]);
    }
    for (int i = 0; i < Q; ++i) out[i * padded_nodes_ + std::int64_t(n)] = acc[i];
  }
}

template <class T>
void CoarseToFine<T>::fill(Field<T>& fine, int substep) const {
  // Weights of I(t-2), I(t), I(t+2) at the end of the sub-step.
  double w_old = 0, w_cur = 0, w_new = 1;
  if (substep == 1) {
    if (time_ == TimeInterpolation::quadratic && levels_ >= 2) {
      w_old = -1.0 / 8;
      w_cur = 3.0 / 4;
      w_new = 3.0 / 8;
    } else {
      w_cur = 0.5;
      w_new = 0.5;
    }
  }
  // One instance per form of the rescaling, so that BGK's is the plain loop.
  if (rescale_.by_moment())
    fill_weighted<true>(fine, w_old, w_cur, w_new);
  else
    fill_weighted<false>(fine, w_old, w_cur, w_new);
}

template <class T>
template <bool by_moment>
void CoarseToFine<T>::fill_weighted(Field<T>& fine, double w_old, double w_cur,
                                    double w_new) const {
  constexpr int Q = d3q15::Q;
  using namespace node_simd;
  const double* old = history_[oldest_].data();
  const double* cur = history_[current_].data();
  const double* nxt = history_[newest_].data();
  const std::int64_t stride = fine.stride();
  T* base = fine.component(0);
  const std::size_t nodes = fine_offset_.size();
  // The history of the `lanes` interface nodes from index k on, one vector per population.
  const std::int64_t np = padded_nodes_;
  auto lanes_of = [&](const double* h, std::size_t k, Vec(&v)[Q]) {
    for (int i = 0; i < Q; ++i) __builtin_memcpy(&v[i], h + i * np + k, sizeof(Vec));
  };
  for (std::size_t k = 0; k < nodes; k += lanes) {
    const int n = int(std::min<std::size_t>(lanes, nodes - k));
    for (std::size_t a = k + 2 * lanes; a < std::min(nodes, k + 3 * lanes); ++a)
      prefetch_node_write(fine, fine_offset_[a]);
    Vec f[Q], h[Q];
    lanes_of(nxt, k, f);
    for (int i = 0; i < Q; ++i) f[i] = w_new * f[i];
    if (w_cur != 0) {
      lanes_of(cur, k, h);
      for (int i = 0; i < Q; ++i) f[i] += w_cur * h[i];
    }
    if (w_old != 0) {
      lanes_of(old, k, h);
      for (int i = 0; i < Q; ++i) f[i] += w_old * h[i];
    }
    // The change of lattice (rescale.hpp), lane by lane.
    Vec eq[Q];
    equilibria(moments(f), eq);
    const double factor = rescale_.factor;
    if constexpr (by_moment) {
      Vec neq[Q];
      for (int i = 0; i < Q; ++i) {
        neq[i] = f[i] - eq[i];
        f[i] = eq[i] + factor * neq[i];
      }
      rescale_.add_moment_terms(f, neq);
    } else {
      for (int i = 0; i < Q; ++i) f[i] = eq[i] + factor * (f[i] - eq[i]);
    }
    const std::int64_t* off = fine_offset_.data() + k;
    if constexpr (sizeof(T) == sizeof(double)) {
      if (n == lanes && off[lanes - 1] == off[0] + lanes - 1) {  // 8 nodes of a row: vectors
        for (int i = 0; i < Q; ++i)
          __builtin_memcpy(base + off[0] + i * stride, &f[i], sizeof(Vec));
        continue;
      }
    }
    for (int l = 0; l < n; ++l) {
      T* p = base + off[l];
      for (int i = 0; i < Q; ++i) p[i * stride] = T(f[i][l]);
    }
  }
}

template <class T>
void CoarseToFine<T>::advance() {
  const int recycled = oldest_;
  oldest_ = current_;
  current_ = newest_;
  newest_ = recycled;
  levels_ = std::min(levels_ + 1, 2);
}

template <class T>
void CoarseToFine<T>::prime(const Field<T>& coarse) {
  post(coarse);
  complete();
  std::swap(current_, newest_);
  levels_ = 1;
}

template <class T>
std::vector<std::pair<std::int64_t, double>> CoarseToFine<T>::stencil_of(std::int64_t n) const {
  std::vector<std::pair<std::int64_t, double>> s;
  for (std::int64_t e = first_entry_[n]; e < first_entry_[n + 1]; ++e)
    s.emplace_back(entries_[e].node, entries_[e].weight);
  return s;
}

template <class T>
std::size_t CoarseToFine<T>::bytes() const {
  std::size_t n = transfer_.bytes() + entries_.size() * sizeof(Entry) +
                  fine_offset_.size() * (sizeof(std::int64_t) * 2 + sizeof(Index3)) +
                  received_node_.size() * sizeof(std::int64_t);
  for (const auto& h : history_) n += h.size() * sizeof(double);
  return n;
}

// Per interface node: three time levels of 15 doubles, up to 16 stencil entries and as many
// received coarse nodes.
template <class T>
std::size_t CoarseToFine<T>::bytes_for(const BlockGeometry& block, const Box& fine) {
  return std::size_t(block.interface_nodes_in(fine)) *
         (3 * 15 * 8 + 16 * sizeof(Entry) + 16 * 15 * sizeof(T));
}

template class CoarseToFine<double>;
template class CoarseToFine<float>;

}  // namespace winglbm
