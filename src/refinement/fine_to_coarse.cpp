#include "winglbm/refinement/fine_to_coarse.hpp"

#include <algorithm>
#include <stdexcept>
#include <utility>

#include "winglbm/grid/prefetch.hpp"
#include "winglbm/lattice/d3q15.hpp"
#include "winglbm/refinement/interface_plan.hpp"
#include "winglbm/refinement/node_simd.hpp"

namespace winglbm {

namespace {

// A restricted coarse node with an unrestricted coarse neighbour inside the domain: its
// populations stream out of the restricted region in the next coarse step.
bool on_border(const BlockGeometry& b, const Index3& c) {
  bool border = false;
  for_each_neighbour(c, b.coarse_nodes(), b.periodic, [&](const Index3& m, int, int, int) {
    border = border || !b.is_restricted(m);
  });
  return border;
}

constexpr int neq_values = Restriction::neq_values;

}  // namespace

template <class T>
FineToCoarse<T>::FineToCoarse(const InterfaceLevels<T>& levels, const Restriction& restriction,
                              RestrictionFilter filter)
    : restriction_(restriction) {
  const MPI_Comm comm = levels.comm;
  const BlockGeometry& block = levels.block;
  const Decomposition &coarse = levels.coarse, &fine = levels.fine;
  int rank = 0, size = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  const Index3 nf = block.fine_nodes(), nc = block.coarse_nodes();
  auto owner = [&](std::int64_t g) { return fine.owner_of(from_linear_index(g, nf)); };

  // 1. The restricted coarse nodes this rank owns, border layer and interior apart, with the
  //    global fine index of each twin; for the filtered (border) nodes, the fine ranks that
  //    own part of the stencil, in rank order, and where in each rank's list it was asked.
  std::vector<std::int64_t> twins[2];
  std::vector<std::vector<std::int64_t>> asks(size);  // [r]: coarse indices asked of rank r
  struct Asked {
    int rank;
    std::int64_t index;  // in asks[rank]
  };
  std::vector<Asked> shares_of;  // border node k: [share_first[k], [k + 1])
  std::vector<std::int64_t> share_first{0};
  Set* sets[2] = {&border_, &interior_};
  const bool filtered = filter == RestrictionFilter::full_weighting;
  for_each_node(Box{{0, 0, 0}, levels.coarse_layout.interior()}, [&](int x, int y, int z) {
    const Index3 c{coarse.box.lo[0] + x, coarse.box.lo[1] + y, coarse.box.lo[2] + z};
    if (!block.is_restricted(c)) return;
    const int which = on_border(block, c) ? 0 : 1;
    const Index3 q = twin_of(block, c);
    sets[which]->coarse_offset.push_back(levels.coarse_layout.index(x, y, z));
    twins[which].push_back(linear_index(q, nf));
    if (which != 0 || !filtered) return;
    std::vector<int> ranks;
    for (const StencilNode& e : full_weighting_stencil(block, q)) ranks.push_back(owner(e.node));
    std::sort(ranks.begin(), ranks.end());
    ranks.erase(std::unique(ranks.begin(), ranks.end()), ranks.end());
    for (int r : ranks) {
      shares_of.push_back({r, std::int64_t(asks[r].size())});
      asks[r].push_back(linear_index(c, nc));
    }
    share_first.push_back(std::int64_t(shares_of.size()));
  });

  // 2. The twins' populations: every fine node needed once per owner, sorted; the owners
  //    learn what to send; buffer positions follow (sender segments in rank order).
  for (int which = 0; which < 2; ++which) {
    Set& set = *sets[which];
    WantedPlan p =
        plan_level_nodes(comm, twins[which], fine, levels.fine_layout, nf, "FineToCoarse");
    set.transfer = PopulationTransfer<T>(comm, 302 + 2 * which, std::move(p.send_offsets),
                                         p.recv_nodes(), d3q15::Q);
    for (std::int64_t g : twins[which]) {
      const int r = owner(g);
      set.twin.push_back(set.transfer.first_node_from(r) + p.index_in(r, g));
    }
  }

  // 3. The filter's partial sums (border set). Every rank learns which border nodes others
  //    want its share of; its partial sums are numbered in the order asked (rank by rank),
  //    and each owned stencil node lists the partial sums it adds to, with its weight.
  interior_.first_entry.assign(interior_.coarse_offset.size() + 1, 0);  // never filtered
  Set& set = border_;
  if (!filtered) {
    set.first_entry.assign(set.coarse_offset.size() + 1, 0);
    return;
  }
  const std::vector<std::vector<std::int64_t>> asked = exchange_wanted(comm, asks);
  std::vector<std::vector<std::int64_t>> send(size);
  struct Contribution {
    std::int64_t offset, partial;
    double weight;
  };
  std::vector<Contribution> contributions;
  // The row tap's runs: each (local row, twin x) with its targets.
  const Field<T>& layout = levels.fine_layout;
  const Index3 n = layout.interior();
  const std::int64_t origin = layout.index(0, 0, 0);
  struct Local {
    int x;
    std::size_t row;
  };
  auto local_of = [&](std::int64_t offset) {  // Field offsets ascend with z, y, x
    const std::int64_t local = offset - origin;
    const int z = int(local / layout.sz()), y = int(local % layout.sz() / layout.sy());
    return Local{int(local % layout.sy()), std::size_t(y) + std::size_t(n[1]) * std::size_t(z)};
  };
  struct RunTarget {  // one target of the run of (row, twin x)
    std::size_t row;
    int twin_x;
    typename Set::XRun run;
    Share target;
  };
  std::vector<RunTarget> run_targets;
  std::int64_t partials = 0;
  for (int r = 0; r < size; ++r)
    for (std::int64_t g : asked[r]) {
      const Index3 q = twin_of(block, from_linear_index(g, nc));
      for (const StencilNode& e : full_weighting_stencil(block, q))
        if (owner(e.node) == rank)
          contributions.push_back({local_offset(e.node, fine, layout, nf), partials, e.weight});
      const std::array<AxisStencil, 3> axes = full_weighting_axes(block, q);
      for (int kz = 0; kz < axes[2].count; ++kz)
        for (int ky = 0; ky < axes[1].count; ++ky) {
          typename Set::XRun run{};
          std::size_t row = 0;
          for (int kx = 0; kx < axes[0].count; ++kx) {
            const std::int64_t node =
                linear_index({axes[0].node[std::size_t(kx)], axes[1].node[std::size_t(ky)],
                              axes[2].node[std::size_t(kz)]},
                             nf);
            if (owner(node) != rank) continue;
            const Local at = local_of(local_offset(node, fine, layout, nf));
            row = at.row;
            run.x[run.count] = at.x;
            run.weight[run.count++] = axes[0].weight[std::size_t(kx)];
          }
          if (run.count == 0) continue;
          run_targets.push_back(
              {row,
               q[0],
               run,
               {partials, axes[1].weight[std::size_t(ky)] * axes[2].weight[std::size_t(kz)]}});
        }
      send[r].push_back(partials++);
    }
  // Node by node in Field order: each partial sum adds its stencil nodes in the order of
  // the stencil (z, y, x ascending; but for a wrap on a periodic axis), so on one rank,
  // where one partial sum is the whole filter, the sum is the one of the filter as written.
  std::stable_sort(
      contributions.begin(), contributions.end(),
      [](const Contribution& a, const Contribution& b) { return a.offset < b.offset; });
  for (const Contribution& c : contributions) {
    if (set.stencil_offset.empty() || set.stencil_offset.back() != c.offset) {
      if (!set.stencil_offset.empty()) set.first_share.push_back(std::int64_t(set.shares.size()));
      set.stencil_offset.push_back(c.offset);
    }
    set.shares.push_back({c.partial, c.weight});
  }
  if (!set.stencil_offset.empty()) set.first_share.push_back(std::int64_t(set.shares.size()));
  set.partial.assign(std::size_t(partials) * neq_values, 0.0);
  // The row tap's plan: the runs row by row, and the lines each row taps.
  set.ny = n[1];
  const std::size_t rows = std::size_t(n[1]) * std::size_t(n[2]);
  set.row_run.assign(rows + 1, 0);
  constexpr int line_nodes = RowTap<T>::lanes;
  const int row_lines = int(layout.sy() / line_nodes);
  tap_.ny = n[1];
  tap_.head.assign(rows, 0);
  tap_.tail.assign(rows, INT32_MAX);
  // Runs in (row, twin x) order, each with its targets in the order they were met: every
  // twin of one x has the same x part in a row.
  std::stable_sort(run_targets.begin(), run_targets.end(),
                   [](const RunTarget& a, const RunTarget& b) {
                     return a.row != b.row ? a.row < b.row : a.twin_x < b.twin_x;
                   });
  for (std::size_t k = 0; k < run_targets.size(); ++k) {
    const RunTarget& e = run_targets[k];
    set.targets.push_back(e.target);
    if (k > 0 && run_targets[k - 1].row == e.row && run_targets[k - 1].twin_x == e.twin_x)
      continue;  // another target of the same run
    const std::size_t r = e.row;
    ++set.row_run[r + 1];
    set.runs.push_back(e.run);
    set.runs.back().first_target = std::int32_t(set.targets.size() - 1);
    for (int j = 0; j < e.run.count; ++j) {
      // Lines in the row's first half from its start, the others to its end (tapping a few
      // lines more costs only their stores into the tap's buffer).
      const int line = (e.run.x[j] + 1) / line_nodes;
      if (2 * line < row_lines)
        tap_.head[r] = std::max(tap_.head[r], line + 1);
      else
        tap_.tail[r] = std::min(tap_.tail[r], line);
    }
  }
  set.runs.push_back({{}, {}, 0, std::int32_t(set.targets.size())});
  for (std::size_t r = 0; r < rows; ++r) set.row_run[r + 1] += set.row_run[r];
  tap_.row_size = std::size_t(row_lines) * d3q15::Q;
  tap_.buffer.assign(tap_.row_size * tap_rows_per_batch, typename RowTap<T>::Line{});
  // The twins this rank sends, by row; their rows keep their tapped lines' populations.
  struct TwinAt {
    std::size_t row;
    typename Set::RowTwin twin;
  };
  std::vector<TwinAt> twins_at;
  for (int r = 0; r < size; ++r) {
    const std::vector<std::int64_t>& offsets = set.transfer.send_offsets(r);
    for (std::size_t k = 0; k < offsets.size(); ++k) {
      const Local at = local_of(offsets[k]);
      const int line = (at.x + 1) / line_nodes;
      if (line >= tap_.head[at.row] && line < tap_.tail[at.row])
        throw std::logic_error("FineToCoarse: a twin outside its row's tapped lines");
      twins_at.push_back({at.row, {at.x, r, std::int64_t(k)}});
    }
  }
  std::stable_sort(twins_at.begin(), twins_at.end(),
                   [](const TwinAt& a, const TwinAt& b) { return a.row < b.row; });
  set.row_twin.assign(rows + 1, 0);
  tap_.keep.assign(rows, 0);
  for (const TwinAt& t : twins_at) {
    ++set.row_twin[t.row + 1];
    set.row_twins.push_back(t.twin);
    tap_.keep[t.row] = 1;
  }
  for (std::size_t r = 0; r < rows; ++r) set.row_twin[r + 1] += set.row_twin[r];
  tap_.populations.assign(tap_.buffer.size(), typename RowTap<T>::Line{});
  tapped_rows_.reserve(tap_rows_per_batch);
  set.twins_out.assign(std::size_t(size), nullptr);
  // The rows are summed tap_rows_per_batch at a time (in the sweep's order), each in its own
  // slot of the tap's buffers until then, not one by one between the sweep's rows.
  tap_.done = [this](int y, int z, const typename RowTap<T>::Line* tapped,
                     const typename RowTap<T>::Line* kept) {
    tapped_rows_.push_back({y, z, tapped, kept});
    if (tapped_rows_.size() == tap_rows_per_batch)
      sum_tapped_rows();
    else
      ++tap_.slot;
  };
  std::vector<std::int64_t> recv(size);
  for (int r = 0; r < size; ++r) recv[r] = std::int64_t(asks[r].size());
  set.partial_transfer = PopulationTransfer<T>(comm, 303, std::move(send), recv, neq_values);
  // 4. Where each border node finds its partial sums: rank by rank.
  for (std::size_t k = 0; k + 1 < share_first.size(); ++k) {
    for (std::int64_t s = share_first[k]; s < share_first[k + 1]; ++s)
      set.partial_at.push_back(set.partial_transfer.first_node_from(shares_of[s].rank) +
                               shares_of[s].index);
    set.first_entry.push_back(std::int64_t(set.partial_at.size()));
  }
}

template <class T>
void FineToCoarse<T>::Set::start(bool tapped) {
  transfer.begin_parts();
  partial_transfer.begin_parts();
  accumulated = tapped ? stencil_offset.size() : 0;
  if (!tapped) return;
  // The sweep writes the twins' populations (accumulate_row); finish only sends them.
  for (std::size_t r = 0; r < twins_out.size(); ++r) twins_out[r] = transfer.packing_buffer(int(r));
  transfer.mark_packed();
}

template <class T>
RowTap<T>* FineToCoarse<T>::start_border_tapped() {
  if (tap_.head.empty()) return nullptr;  // no filter
  border_.start(true);
  tap_.slot = 0;
  tapped_rows_.clear();
  return &tap_;
}

template <class T>
void FineToCoarse<T>::sum_tapped_rows() {
  for (const TappedRow& row : tapped_rows_)
    border_.accumulate_row(row.y, row.z, row.tapped, row.kept);
  tapped_rows_.clear();
  tap_.slot = 0;
}

// The filter of the row's stencils with the sweep's f^eq - f, axis by axis: each run's
// sum_x w_x (f - f^eq), then added to its targets' partial sums with the row's weight
// w_y w_z, on whole vectors of a node's values. The run's nodes come from groups of `lanes`
// consecutive nodes of the tap's buffer turned into nodes (to_nodes) in a small ring of two
// groups, so that a run across two groups has both and each group is turned once per row
// (the runs ascend in x; one that wraps on a periodic axis turns a group again). First, where
// the row keeps its loaded populations, its twins are copied to their places in `transfer`.
template <class T>
void FineToCoarse<T>::Set::accumulate_row(int y, int z, const typename RowTap<T>::Line* tapped,
                                          const typename RowTap<T>::Line* kept) {
  using namespace node_simd;
  constexpr int line_nodes = RowTap<T>::lanes;
  static_assert(line_nodes % lanes == 0, "a tap line holds whole groups");
  typedef T Group __attribute__((vector_size(lanes * sizeof(T))));
  const std::size_t r = std::size_t(y) + std::size_t(ny) * std::size_t(z);
  // The row's twins, as the sweep loaded them (the state at t: what `transfer` would pack).
  if (kept)
    for (std::int32_t k = row_twin[r]; k < row_twin[r + 1]; ++k) {
      const RowTwin& t = row_twins[std::size_t(k)];
      T* out = twins_out[std::size_t(t.to)] + t.k * d3q15::Q;
      const typename RowTap<T>::Line* line = kept + std::size_t((t.x + 1) / line_nodes) * d3q15::Q;
      const int lane = (t.x + 1) % line_nodes;
      for (int i = 0; i < d3q15::Q; ++i) out[i] = line[i][lane];
    }
  double* const sums = partial.data();
  Vec ring[2][lanes][node_blocks];  // group g in ring[g % 2]
  int held[2] = {-1, -1};
  for (std::int32_t k = row_run[r]; k < row_run[r + 1]; ++k) {
    const XRun& run = runs[std::size_t(k)];
    Vec s[node_blocks] = {};
    for (int j = 0; j < run.count; ++j) {
      const int x1 = run.x[j] + 1, group = x1 / lanes;  // nodes x + 1 in [group lanes, + lanes)
      Vec(&nodes)[lanes][node_blocks] = ring[group & 1];
      if (held[group & 1] != group) {
        held[group & 1] = group;
        const T* first = reinterpret_cast<const T*>(
                             tapped + std::size_t(group * lanes / line_nodes) * d3q15::Q) +
                         (group * lanes) % line_nodes;
        Vec d[node_values];
        for (int i = 0; i < d3q15::Q; ++i) {
          Group g;
          __builtin_memcpy(&g, first + std::size_t(i) * line_nodes, sizeof g);
          d[i] = __builtin_convertvector(g, Vec);
        }
        d[d3q15::Q] = Vec{};
        to_nodes(d, nodes);
      }
      const double w = run.weight[j];
#pragma GCC unroll 4
      for (int b = 0; b < node_blocks; ++b) s[b] -= w * nodes[x1 % lanes][b];  // f - f^eq
    }
    const std::int32_t end = runs[std::size_t(k) + 1].first_target;
    for (std::int32_t t = run.first_target; t < end; ++t) {
      double* sum = sums + targets[std::size_t(t)].partial * neq_values;
      const double w = targets[std::size_t(t)].weight;
#pragma GCC unroll 4
      for (int b = 0; b < node_blocks; ++b) {
        Vec v;
        __builtin_memcpy(&v, sum + b * lanes, sizeof(Vec));
        v += w * s[b];
        __builtin_memcpy(sum + b * lanes, &v, sizeof(Vec));
      }
    }
  }
}

template <class T>
void FineToCoarse<T>::Set::accumulate(const Field<T>& fine, const PopulationSlots& at,
                                      std::size_t to) {
  using namespace node_simd;
  static_assert(node_values == neq_values, "f - f^eq of a node as whole vectors");
  const T* base = fine.component(0);
  const std::int64_t* offsets = stencil_offset.data();
  const std::int64_t* first = first_share.data();
  const Share* share = shares.data();
  double* const sums = partial.data();
  for (std::size_t k = accumulated; k < to; k += lanes) {
    const int n = int(std::min<std::size_t>(lanes, to - k));
    if (k + prefetch_ahead < to)
      prefetch_lines(base, at, offsets + k + prefetch_ahead,
                     std::min<std::size_t>(lanes, to - k - prefetch_ahead));
    std::int64_t off[lanes];
    lane_offsets(offsets + k, n, off);
    Vec f[d3q15::Q], eq[d3q15::Q];
    gather(base, at, off, f);
    d3q15::equilibria(d3q15::moments_of<Vec>(f), eq);
    // f - f^eq in lanes, then node by node. The empty asm hides how f^eq was computed, so
    // that the compiler cannot fuse its last product into the difference: each lane rounds
    // as f[i] - eq[i] of one node does (Set::store, the tests' references).
    Vec neq[neq_values];
#pragma GCC unroll 15
    for (int i = 0; i < d3q15::Q; ++i) {
      Vec e = eq[i];
      asm("" : "+v"(e));
      neq[i] = f[i] - e;
    }
    neq[d3q15::Q] = Vec{};
    Vec node[lanes][node_blocks];
    to_nodes(neq, node);
    for (int l = 0; l < n; ++l)
      for (std::int64_t s = first[k + l]; s < first[k + l + 1]; ++s) {
        // Restriction::add_filtered on whole vectors: sum += w neq
        double* sum = sums + share[s].partial * neq_values;
        const double w = share[s].weight;
#pragma GCC unroll 4
        for (int b = 0; b < node_blocks; ++b) {
          Vec v;
          __builtin_memcpy(&v, sum + b * lanes, sizeof(Vec));
          v += w * node[l][b];
          __builtin_memcpy(sum + b * lanes, &v, sizeof(Vec));
        }
      }
  }
  accumulated = to;
}

template <class T>
void FineToCoarse<T>::Set::pack_until(const Field<T>& fine, const PopulationSlots& at,
                                      std::int64_t limit) {
  transfer.pack_until(fine, limit, PopulationTransfer<T>::populations(at));
  std::size_t to = accumulated;
  while (to < stencil_offset.size() && stencil_offset[to] < limit) ++to;
  accumulate(fine, at, to);
}

template <class T>
void FineToCoarse<T>::Set::finish(const Field<T>& fine, const PopulationSlots& fine_at,
                                  Field<T>& coarse, const PopulationSlots& coarse_at,
                                  const Restriction& restriction) {
  // Sent from every rank: one without border nodes of its own may still own fine nodes that
  // others' filters need.
  transfer.finish_parts(fine, PopulationTransfer<T>::populations(fine_at));
  accumulate(fine, fine_at, stencil_offset.size());
  // The partial sums go out and start again from zero for the next restriction.
  partial_transfer.finish_parts(
      fine, [&](const Field<T>&, const std::int64_t* which, std::size_t count, T* out) {
        for (std::size_t k = 0; k < count; ++k) {
          double* p = partial.data() + which[k] * neq_values;
          for (int i = 0; i < neq_values; ++i) {
            out[k * neq_values + i] = T(p[i]);
            p[i] = 0;
          }
        }
      });
  transfer.wait();
  partial_transfer.wait();
  restriction.rescale.with_form(
      [&](auto form) { store<decltype(form)::value>(coarse, coarse_at, restriction); });
}

template <class T>
template <bool by_moment>
void FineToCoarse<T>::Set::store(Field<T>& coarse, const PopulationSlots& at,
                                 const Restriction& restriction) const {
  using namespace node_simd;
  constexpr int Q = d3q15::Q;
  const T* in = transfer.received().data();
  const T* sums = partial_transfer.received().data();
  T* base = coarse.component(0);
  const std::size_t nodes = coarse_offset.size();
  // `lanes` restricted nodes at a time: their twins' moments and equilibria as vectors.
  for (std::size_t k = 0; k < nodes; k += lanes) {
    const int n = int(std::min<std::size_t>(lanes, nodes - k));
    // prefetch_ahead nodes ahead (docs/design/kernel.md): the coarse nodes' lines, and the
    // twins' populations and partial sums, which lie in the buffers in the senders' order
    for (std::size_t a = k + prefetch_ahead; a < std::min(nodes, k + prefetch_ahead + lanes); ++a) {
      prefetch_populations_write(base, at, coarse_offset[a]);
      prefetch_lines_read(in + twin[a] * Q, Q * sizeof(T));
      for (std::int64_t e = first_entry[a]; e < first_entry[a + 1]; ++e)
        prefetch_lines_read(sums + partial_at[e] * neq_values, neq_values * sizeof(T));
    }
    Vec f[Q], veq[Q];
    for (int i = 0; i < Q; ++i)
      for (int l = 0; l < lanes; ++l) f[i][l] = double(in[twin[k + std::min(l, n - 1)] * Q + i]);
    d3q15::equilibria(d3q15::moments_of<Vec>(f), veq);
    for (int l = 0; l < n; ++l) {
      const std::size_t c = k + l;
      double eq[Q], neq[Q], g[Q];
      for (int i = 0; i < Q; ++i) eq[i] = veq[i][l];
      if (first_entry[c + 1] == first_entry[c]) {  // the twin's own f - f^eq, lane by lane
        for (int i = 0; i < Q; ++i) neq[i] = f[i][l] - veq[i][l];
      } else {  // F[f - f^eq]: the fine ranks' partial sums, in rank order
        alignas(64) double sum[neq_values] = {};
        for (std::int64_t e = first_entry[c]; e < first_entry[c + 1]; ++e) {
          const T* p = sums + partial_at[e] * neq_values;
#pragma omp simd aligned(sum : 64)
          for (int i = 0; i < neq_values; ++i) sum[i] += double(p[i]);
        }
        for (int i = 0; i < Q; ++i) neq[i] = sum[i];
      }
      restriction.coarse_node<by_moment>(eq, neq, g);
      T* p = base + coarse_offset[c];
      for (int i = 0; i < Q; ++i) p[at.at[i]] = T(g[i]);
    }
  }
}

template <class T>
std::size_t FineToCoarse<T>::Set::bytes() const {
  return transfer.bytes() + partial_transfer.bytes() +
         coarse_offset.size() * 2 * sizeof(std::int64_t) +
         (first_entry.size() + partial_at.size() + stencil_offset.size() + first_share.size()) *
             sizeof(std::int64_t) +
         (row_run.size() + row_twin.size()) * sizeof(std::int32_t) +
         row_twins.size() * sizeof(RowTwin) + runs.size() * sizeof(XRun) +
         targets.size() * sizeof(Share) + shares.size() * sizeof(Share) +
         partial.size() * sizeof(double);
}

template <class T>
std::int64_t FineToCoarse<T>::filtered_nodes() const {
  std::int64_t n = 0;
  for (std::size_t k = 0; k + 1 < border_.first_entry.size(); ++k)
    n += border_.first_entry[k + 1] > border_.first_entry[k];
  return n;
}

// Per restricted coarse node one received fine node (and its offset), sent and received; per
// border node the 27 filter shares of its stencil's ~12 fine nodes (offset and share range
// each), the row tap's 9 targets and ~5.3 x-runs (counted as 6) and its twin's place, its
// partial sum accumulated in double and sent and received, 16 values each (padded for SIMD);
// per fine row of the rank (about 4 per coarse row of restricted nodes) the row tap's three
// numbers, its keep flag and its first twin; the tap's two buffers, 8 rows of 15 populations.
template <class T>
std::size_t FineToCoarse<T>::bytes_for(const BlockGeometry& block, const Box& coarse) {
  const std::int64_t restricted = block.restricted_nodes_in(coarse);
  const std::int64_t border = restricted - block.restricted_nodes_in(coarse, true);
  const std::int64_t row_nodes = std::max(1, block.extent[0] / 2 - 1);
  const std::int64_t fine_rows = 4 * restricted / row_nodes;
  return std::size_t(restricted) * (15 * sizeof(T) + 8) * 2 +
         std::size_t(border) *
             ((27 + 9) * sizeof(Share) + 6 * sizeof(typename Set::XRun) +
              sizeof(typename Set::RowTwin) + 12 * 16 + 16 * 8 + 16 * sizeof(T) * 2) +
         std::size_t(fine_rows) * (4 * sizeof(std::int32_t) + 1) +
         2 * tap_rows_per_batch * std::size_t(block.extent[0] + 3 + RowTap<T>::lanes) * d3q15::Q *
             sizeof(T);
}

template class FineToCoarse<double>;
template class FineToCoarse<float>;

}  // namespace winglbm
