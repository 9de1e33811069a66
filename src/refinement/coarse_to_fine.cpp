#include "winglbm/refinement/coarse_to_fine.hpp"

#include <algorithm>
#include <utility>

#include "winglbm/grid/prefetch.hpp"
#include "winglbm/lattice/d3q15.hpp"
#include "winglbm/refinement/node_simd.hpp"

namespace winglbm {

template <class T>
CoarseToFine<T>::CoarseToFine(const InterfaceLevels<T>& levels, const Prolongation& prolongation,
                              TimeInterpolation time)
    : prolongation_(prolongation), time_(time) {
  const BlockGeometry& block = levels.block;
  const Decomposition& fine = levels.fine;
  int size = 1;
  MPI_Comm_size(levels.comm, &size);
  const Index3 nc = block.coarse_nodes();

  // 1. The owned fine interface nodes and their stencils, as (global coarse index, weight).
  std::vector<StencilNode> stencil;
  first_entry_.push_back(0);
  for_each_node(Box{{0, 0, 0}, levels.fine_layout.interior()}, [&](int x, int y, int z) {
    const Index3 q{fine.box.lo[0] + x, fine.box.lo[1] + y, fine.box.lo[2] + z};
    if (!block.is_interface_node(q)) return;
    Index3 pos;
    for (int a = 0; a < 3; ++a) pos[a] = block.fine_position(a, q[a]);
    append_prolongation_stencil(block, pos, stencil);
    fine_offset_.push_back(levels.fine_layout.index(x, y, z));
    fine_node_.push_back(q);
    first_entry_.push_back(std::int64_t(stencil.size()));
  });

  // 2. Each needed coarse node once per owner, sorted; the owners learn what to send.
  auto owner = [&](std::int64_t g) { return levels.coarse.owner_of(from_linear_index(g, nc)); };
  std::vector<std::int64_t> needed;
  needed.reserve(stencil.size());
  for (const StencilNode& w : stencil) needed.push_back(w.node);
  WantedPlan plan = plan_level_nodes(levels.comm, needed, levels.coarse, levels.coarse_layout, nc,
                                     "CoarseToFine");
  transfer_ = PopulationTransfer<T>(levels.comm, /*tag=*/301, std::move(plan.send_offsets),
                                    plan.recv_nodes());

  // 3. Stencil entries point into the receive buffer: sender segments in rank order, each in
  //    the sorted order it was asked in.
  for (int r = 0; r < size; ++r)
    received_node_.insert(received_node_.end(), plan.wanted[r].begin(), plan.wanted[r].end());
  entries_.reserve(stencil.size());
  for (const StencilNode& w : stencil) {
    const int r = owner(w.node);
    entries_.push_back({transfer_.first_node_from(r) + plan.index_in(r, w.node), w.weight});
  }
  // 4. The nodes that may be handed to the next sweep: on an x face (this rank's x = 0 or
  //    nx - 1) of a row that is not on an interface y or z face, the row's only interface
  //    nodes there.
  const Index3 n = levels.fine_layout.interior();
  x_ends_.ny = n[1];
  for (auto& side : x_ends_.node) side.assign(std::size_t(n[1]) * n[2], -1);
  std::int32_t handed = 0;
  for (const Index3& q : fine_node_) {
    const int x = q[0] - fine.box.lo[0], y = q[1] - fine.box.lo[1], z = q[2] - fine.box.lo[2];
    Index3 middle = q;
    middle[0] = block.fine_nodes()[0] / 2;
    const bool end = (x == 0 || x == n[0] - 1) && n[0] > 2 && !block.is_interface_node(middle);
    x_end_.push_back(end ? handed : -1);
    if (end) x_ends_.node[x == 0 ? 0 : 1][std::size_t(y) + std::size_t(n[1]) * z] = handed++;
  }
  x_ends_.values.assign(std::size_t(handed) * RowEnds<T>::stride, T(0));
  const std::int64_t lanes = node_simd::lanes;
  padded_nodes_ = (std::int64_t(fine_offset_.size()) + lanes - 1) / lanes * lanes;
  for (auto& h : history_) h.assign(std::size_t(padded_nodes_) * d3q15::Q, 0.0);
}

template <class T>
void CoarseToFine<T>::post(const Field<T>& coarse, const PopulationSlots& at) {
  transfer_.post(coarse, at);
}

template <class T>
void CoarseToFine<T>::complete() {
  using namespace node_simd;
  transfer_.wait();
  const T* in = transfer_.received().data();
  double* out = history_[newest_].data();
  const StencilNode* entries = entries_.data();
  const std::int64_t* first = first_entry_.data();
  const std::size_t nodes = fine_offset_.size();
  // Prolongation::interpolate_space on whole vectors of a node's populations, `lanes` nodes at
  // a time, then turned into lanes for the history (a group's Q vectors together).
  for (std::size_t k = 0; k < nodes; k += lanes) {
    const int n = int(std::min<std::size_t>(lanes, nodes - k));
    Vec I[lanes][node_blocks] = {};
    for (int l = 0; l < n; ++l)
      for (std::int64_t e = first[k + l]; e < first[k + l + 1]; ++e) {
        const T* f = in + entries[e].node * d3q15::Q;
        const double w = entries[e].weight;
#pragma GCC unroll 4
        for (int b = 0; b < node_blocks; ++b) I[l][b] += w * load_node_block(f, b);
      }
    Vec c[node_values];
    to_lanes(I, c);
#pragma GCC unroll 15
    for (int i = 0; i < d3q15::Q; ++i)
      __builtin_memcpy(out + history_index(std::int64_t(k), i), &c[i], sizeof(Vec));
  }
}

template <class T>
void CoarseToFine<T>::fill(Field<T>& fine, const PopulationSlots& at, int substep,
                           bool hand_x_ends) {
  const TimeWeights w = time_weights(time_, substep, levels_);
  prolongation_.rescale.with_form(
      [&](auto form) { fill_weighted<decltype(form)::value>(fine, at, w, hand_x_ends); });
}

template <class T>
template <bool by_moment>
void CoarseToFine<T>::fill_weighted(Field<T>& fine, const PopulationSlots& at, const TimeWeights& w,
                                    bool hand) {
  constexpr int Q = d3q15::Q;
  using namespace node_simd;
  const double* history[3] = {history_[oldest_].data(), history_[current_].data(),
                              history_[newest_].data()};
  const bool weighted[3] = {w.previous != 0, w.current != 0, true};
  T* base = fine.component(0);
  const std::size_t nodes = fine_offset_.size();
  // `lanes` interface nodes at a time, one lane per node.
  for (std::size_t k = 0; k < nodes; k += lanes) {
    const int n = int(std::min<std::size_t>(lanes, nodes - k));
    const std::size_t a0 = k + prefetch_ahead, a1 = std::min(nodes, a0 + lanes);
    if (a1 == a0 + lanes && fine_offset_[a1 - 1] == fine_offset_[a0] + lanes - 1) {
      // `lanes` nodes of a row (the y and z faces; no handed x end, which is alone in its
      // row's interface nodes): the first node's and the last node's lines are all the
      // group's, so 2 x 15 prefetches instead of 8 x 15 (measured:
      // docs/design/refinement.md, "The coupling taken apart")
      prefetch_populations_write(base, at, fine_offset_[a0]);
      prefetch_populations_write(base, at, fine_offset_[a1 - 1]);
    } else {
      for (std::size_t a = a0; a < a1; ++a)
        if (!hand || x_end_[a] < 0) prefetch_populations_write(base, at, fine_offset_[a]);
    }
    // The history's groups are read in order, one stretch of 15 lines per time level, yet the
    // hardware prefetchers fall behind among the loop's scattered stores, so the lines are
    // asked for a few groups ahead (measured: docs/design/refinement.md).
    if (k + history_groups_ahead * lanes < nodes)
      for (int t = 0; t < 3; ++t)
        if (weighted[t])
          prefetch_lines_read(
              history[t] + history_index(std::int64_t(k + history_groups_ahead * lanes), 0),
              Q * lanes * sizeof(double));
    Vec f[Q];
    Prolongation::interpolate_time(
        w,
        [&](int t, Vec(&v)[Q]) {
          const double* group = history[t] + history_index(std::int64_t(k), 0);
          for (int i = 0; i < Q; ++i) __builtin_memcpy(&v[i], group + i * lanes, sizeof(Vec));
        },
        f);
    prolongation_.change_lattice<by_moment>(f);
    const std::int64_t* off = fine_offset_.data() + k;
    if constexpr (sizeof(T) == sizeof(double)) {
      if (n == lanes && off[lanes - 1] == off[0] + lanes - 1) {  // `lanes` nodes of a row: vectors
        for (int i = 0; i < Q; ++i) __builtin_memcpy(base + off[0] + at.at[i], &f[i], sizeof(Vec));
        continue;
      }
    }
    for (int l = 0; l < n; ++l) {
      if (hand && x_end_[k + l] >= 0) {  // a node one per line: to the next sweep
        T* v = x_ends_.values.data() + std::size_t(x_end_[k + l]) * RowEnds<T>::stride;
        for (int i = 0; i < Q; ++i) v[i] = T(f[i][l]);
        continue;
      }
      T* p = base + off[l];
      for (int i = 0; i < Q; ++i) p[at.at[i]] = T(f[i][l]);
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
void CoarseToFine<T>::prime(const Field<T>& coarse, const PopulationSlots& at) {
  post(coarse, at);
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
  std::size_t n = transfer_.bytes() + entries_.size() * sizeof(StencilNode) +
                  fine_offset_.size() * (sizeof(std::int64_t) * 2 + sizeof(Index3)) +
                  x_end_.size() * sizeof(std::int32_t) + x_ends_.values.size() * sizeof(T) +
                  (x_ends_.node[0].size() + x_ends_.node[1].size()) * sizeof(std::int32_t) +
                  received_node_.size() * sizeof(std::int64_t);
  for (const auto& h : history_) n += h.size() * sizeof(double);
  return n;
}

// Per interface node: three time levels of 15 doubles; its Field offset, first entry and node
// (bytes()); its stencil entries, the product over the axes of 1 (a coarse position) or 4 (a
// cubic stencil), 6.25 on average over a face whose in-plane positions alternate, counted as 7;
// and the coarse nodes it receives, each sent and received once (15 values both ways, the
// sender's offset and the receiver's index). A rank's patch of m x m face nodes needs about
// (m/2 + 3)^2 coarse nodes, 1/4 + 3/m per face node: counted as 1/2 (m >= 12). The handed x
// ends: an index per node, 16 values per x-face node (counted for every node) and two indices
// per row of the box.
template <class T>
std::size_t CoarseToFine<T>::bytes_for(const BlockGeometry& block, const Box& fine) {
  const double per_node = 3 * 15 * 8 + 3 * sizeof(std::int64_t) + sizeof(Index3) +
                          7 * sizeof(StencilNode) +
                          0.5 * (2 * 15 * sizeof(T) + 2 * sizeof(std::int64_t)) +
                          sizeof(std::int32_t) + RowEnds<T>::stride * sizeof(T);
  const double rows = double(fine.size(1)) * fine.size(2) * 2 * sizeof(std::int32_t);
  return std::size_t(double(block.interface_nodes_in(fine)) * per_node + rows);
}

template class CoarseToFine<double>;
template class CoarseToFine<float>;

}  // namespace winglbm
