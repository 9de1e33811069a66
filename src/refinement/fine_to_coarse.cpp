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
  const Index3 n = b.coarse_nodes();
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        Index3 m{c[0] + dx, c[1] + dy, c[2] + dz};
        bool inside = true;
        for (int a = 0; a < 3; ++a) {
          if (b.periodic[a])
            m[a] = (m[a] + n[a]) % n[a];
          else if (m[a] < 0 || m[a] >= n[a])
            inside = false;
        }
        if (inside && !b.is_restricted(m)) return true;
      }
  return false;
}

// A partial sum of the filter, as sent: f - f^eq summed over the stencil nodes one rank owns,
// `neq_values` per partial sum, the last one zero (padding: whole SIMD vectors).
constexpr int neq_values = 16;

struct Weighted {
  std::int64_t fine;  // global fine index
  double weight;
};

// The filter stencil of the border node whose twin is fine node q: the tensor product of
// (1/4, 1/2, 1/4) over q's 27 neighbours, in an order fixed by the geometry (z, y, x
// ascending, as the Field offsets of any box), renormalised over the neighbours inside the
// fine level (beyond a wall face they are missing; interface faces are >= 2 away).
std::vector<Weighted> filter_stencil(const BlockGeometry& block, const Index3& q) {
  const Index3 nf = block.fine_nodes();
  const double w1[3] = {0.25, 0.5, 0.25};
  std::vector<Weighted> stencil;
  double total = 0;
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        Index3 m{q[0] + dx, q[1] + dy, q[2] + dz};
        bool inside = true;
        for (int a = 0; a < 3; ++a) {
          if (block.faces[a][0] == FaceKind::periodic)
            m[a] = (m[a] + nf[a]) % nf[a];
          else if (m[a] < 0 || m[a] >= nf[a])
            inside = false;
        }
        if (!inside) continue;
        const double w = w1[dx + 1] * w1[dy + 1] * w1[dz + 1];
        stencil.push_back({linear_index(m, nf), w});
        total += w;
      }
  for (Weighted& e : stencil) e.weight /= total;
  return stencil;
}

Index3 twin_of(const BlockGeometry& block, const Index3& coarse) {
  Index3 q;
  for (int a = 0; a < 3; ++a) q[a] = block.fine_index(a, 2 * coarse[a]);
  return q;
}

}  // namespace

template <class T>
FineToCoarse<T>::FineToCoarse(MPI_Comm comm, const BlockGeometry& block,
                              const Decomposition& coarse, const Decomposition& fine,
                              const Field<T>& coarse_layout, const Field<T>& fine_layout,
                              double tau_fine, double tau_coarse, RestrictionFilter filter,
                              const CollisionSpec& collision)
    : rescale_(NonEquilibriumRescale::to_coarse(collision, tau_fine, tau_coarse)) {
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
  for_each_node(Box{{0, 0, 0}, coarse_layout.interior()}, [&](int x, int y, int z) {
    const Index3 c{coarse.box.lo[0] + x, coarse.box.lo[1] + y, coarse.box.lo[2] + z};
    if (!block.is_restricted(c)) return;
    const int which = on_border(block, c) ? 0 : 1;
    const Index3 q = twin_of(block, c);
    sets[which]->coarse_offset.push_back(coarse_layout.index(x, y, z));
    twins[which].push_back(linear_index(q, nf));
    if (which != 0 || !filtered) return;
    std::vector<int> ranks;
    for (const Weighted& e : filter_stencil(block, q)) ranks.push_back(owner(e.fine));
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
    WantedPlan p = plan_level_nodes(comm, twins[which], fine, fine_layout, nf, "FineToCoarse");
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
  std::int64_t partials = 0;
  for (int r = 0; r < size; ++r)
    for (std::int64_t g : asked[r]) {
      const Index3 q = twin_of(block, from_linear_index(g, nc));
      for (const Weighted& e : filter_stencil(block, q))
        if (owner(e.fine) == rank)
          contributions.push_back(
              {local_offset(e.fine, fine, fine_layout, nf), partials, e.weight});
      send[r].push_back(partials++);
    }
  // Node by node in Field order: each partial sum adds its stencil nodes in the order of
  // filter_stencil (z, y, x ascending; but for a wrap on a periodic axis), so on one rank,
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
void FineToCoarse<T>::Set::start() {
  transfer.begin_parts();
  partial_transfer.begin_parts();
  accumulated = 0;
}

template <class T>
void FineToCoarse<T>::Set::accumulate(const Field<T>& fine, std::size_t to) {
  using namespace node_simd;
  const T* base = fine.component(0);
  const std::int64_t stride = fine.stride();
  const std::int64_t* offsets = stencil_offset.data();
  for (std::size_t k = accumulated; k < to; k += lanes) {
    const int n = int(std::min<std::size_t>(lanes, to - k));
    if (k + 2 * lanes < to)
      prefetch_lines(base, stride, offsets + k + 2 * lanes,
                     std::min<std::size_t>(lanes, to - k - 2 * lanes));
    std::int64_t off[lanes];
    lane_offsets(offsets + k, n, off);
    Vec f[d3q15::Q], eq[d3q15::Q];
    gather(base, stride, off, f);
    equilibria(moments(f), eq);
    for (int l = 0; l < n; ++l) {
      alignas(64) double neq[neq_values];
      for (int i = 0; i < d3q15::Q; ++i) neq[i] = f[i][l] - eq[i][l];
      neq[d3q15::Q] = 0;
      for (std::int64_t s = first_share[k + l]; s < first_share[k + l + 1]; ++s) {
        double* p = partial.data() + shares[s].partial * neq_values;
        const double w = shares[s].weight;
#pragma omp simd aligned(neq : 64)
        for (int i = 0; i < neq_values; ++i) p[i] += w * neq[i];
      }
    }
  }
  accumulated = to;
}

template <class T>
void FineToCoarse<T>::Set::pack_until(const Field<T>& fine, std::int64_t limit) {
  transfer.pack_until(fine, limit, PopulationTransfer<T>::pack_populations);
  std::size_t to = accumulated;
  while (to < stencil_offset.size() && stencil_offset[to] < limit) ++to;
  accumulate(fine, to);
}

template <class T>
void FineToCoarse<T>::Set::finish(const Field<T>& fine, Field<T>& coarse,
                                  const NonEquilibriumRescale& rescale) {
  // Sent from every rank: one without border nodes of its own may still own fine nodes that
  // others' filters need.
  transfer.finish_parts(fine, PopulationTransfer<T>::pack_populations);
  accumulate(fine, stencil_offset.size());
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
  // One instance per form of the rescaling, so that BGK's is the plain loop.
  if (rescale.by_moment())
    store<true>(coarse, rescale);
  else
    store<false>(coarse, rescale);
}

template <class T>
template <bool by_moment>
void FineToCoarse<T>::Set::store(Field<T>& coarse, const NonEquilibriumRescale& rescale) const {
  using namespace node_simd;
  constexpr int Q = d3q15::Q;
  const double factor = rescale.factor;
  // TRT and MRT: f^eq + factor neq, then the other moment groups' terms (rescale.hpp).
  auto store_by_moment = [&](T* p, const Vec(&eq)[Q], int lane, const double* neq) {
    double g[Q], n[Q];
    for (int i = 0; i < Q; ++i) {
      n[i] = neq[i];
      g[i] = eq[i][lane] + factor * n[i];
    }
    rescale.add_moment_terms(g, n);
    for (int i = 0; i < Q; ++i) p[i * coarse.stride()] = T(g[i]);
  };
  const T* in = transfer.received().data();
  const T* sums = partial_transfer.received().data();
  const std::int64_t stride = coarse.stride();
  T* base = coarse.component(0);
  const std::size_t nodes = coarse_offset.size();
  // `lanes` restricted nodes at a time: their twins' moments and equilibria as vectors.
  for (std::size_t k = 0; k < nodes; k += lanes) {
    const int n = int(std::min<std::size_t>(lanes, nodes - k));
    for (std::size_t a = k + lanes; a < std::min(nodes, k + 2 * lanes); ++a)
      prefetch_node_write(coarse, coarse_offset[a]);
    Vec f[Q], eq[Q];
    for (int i = 0; i < Q; ++i)
      for (int l = 0; l < lanes; ++l) f[i][l] = double(in[twin[k + std::min(l, n - 1)] * Q + i]);
    equilibria(moments(f), eq);
    for (int l = 0; l < n; ++l) {
      const std::size_t c = k + l;
      T* p = base + coarse_offset[c];
      if (first_entry[c + 1] == first_entry[c]) {  // rescale the twin's own f - f^eq
        if constexpr (by_moment) {
          double neq[Q];
          for (int i = 0; i < Q; ++i) neq[i] = f[i][l] - eq[i][l];
          store_by_moment(p, eq, l, neq);
        } else {
          for (int i = 0; i < Q; ++i) p[i * stride] = T(eq[i][l] + factor * (f[i][l] - eq[i][l]));
        }
        continue;
      }
      // The filtered non-equilibrium part F[f - f^eq] (see the header): the fine ranks'
      // partial sums, in rank order.
      alignas(64) double neq[neq_values] = {};
      for (std::int64_t e = first_entry[c]; e < first_entry[c + 1]; ++e) {
        const T* g = sums + partial_at[e] * neq_values;
#pragma omp simd aligned(neq : 64)
        for (int i = 0; i < neq_values; ++i) neq[i] += double(g[i]);
      }
      if constexpr (by_moment)
        store_by_moment(p, eq, l, neq);
      else
        for (int i = 0; i < Q; ++i) p[i * stride] = T(eq[i][l] + factor * neq[i]);
    }
  }
}

template <class T>
std::size_t FineToCoarse<T>::Set::bytes() const {
  return transfer.bytes() + partial_transfer.bytes() +
         coarse_offset.size() * 2 * sizeof(std::int64_t) +
         (first_entry.size() + partial_at.size() + stencil_offset.size() + first_share.size()) *
             sizeof(std::int64_t) +
         shares.size() * sizeof(Share) + partial.size() * sizeof(double);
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
// each), its partial sum accumulated in double and sent and received, 16 values each (padded
// for SIMD).
template <class T>
std::size_t FineToCoarse<T>::bytes_for(const BlockGeometry& block, const Box& coarse) {
  const std::int64_t restricted = block.restricted_nodes_in(coarse);
  const std::int64_t border = restricted - block.restricted_nodes_in(coarse, true);
  return std::size_t(restricted) * (15 * sizeof(T) + 8) * 2 +
         std::size_t(border) * (27 * sizeof(Share) + 12 * 16 + 16 * 8 + 16 * sizeof(T) * 2);
}

template class FineToCoarse<double>;
template class FineToCoarse<float>;

}  // namespace winglbm
