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

// What the filter stencils' owners send: f - f^eq(p, u) of each node, computed where the node
// lives, so that the filter itself is a plain weighted sum; `neq_values` per node, the last
// one zero (padding: whole SIMD vectors in the filter).
constexpr int neq_values = 16;

template <class T>
void pack_non_equilibrium(const Field<T>& field, const std::int64_t* offsets, std::size_t count,
                          T* out) {
  using namespace node_simd;
  const T* base = field.component(0);
  const std::int64_t stride = field.stride();
  for (std::size_t k = 0; k < count; k += lanes) {
    const int n = int(std::min<std::size_t>(lanes, count - k));
    if (k + 2 * lanes < count)
      prefetch_lines(base, stride, offsets + k + 2 * lanes,
                     std::min<std::size_t>(lanes, count - k - 2 * lanes));
    std::int64_t off[lanes];
    lane_offsets(offsets + k, n, off);
    Vec f[d3q15::Q], eq[d3q15::Q];
    gather(base, stride, off, f);
    equilibria(moments(f), eq);
    for (int l = 0; l < n; ++l) {
      T* o = out + (k + l) * neq_values;
      for (int i = 0; i < d3q15::Q; ++i) o[i] = T(f[i][l] - eq[i][l]);
      o[d3q15::Q] = T(0);
    }
  }
}

}  // namespace

template <class T>
FineToCoarse<T>::FineToCoarse(MPI_Comm comm, const BlockGeometry& block,
                              const Decomposition& coarse, const Decomposition& fine,
                              const Field<T>& coarse_layout, const Field<T>& fine_layout,
                              double tau_fine, double tau_coarse, RestrictionFilter filter)
    : factor_(NonEquilibriumRescale::to_coarse(tau_fine, tau_coarse).factor) {
  const Index3 nf = block.fine_nodes();
  const double w1[3] = {0.25, 0.5, 0.25};

  // 1. The restricted coarse nodes this rank owns, border layer and interior apart: twin and
  //    filter stencil (global fine indices), in an order fixed by the geometry so that sums
  //    do not depend on the decomposition.
  struct Wanted {
    std::int64_t fine;
    double weight;
  };
  struct Pending {
    std::vector<std::int64_t> twin;
    std::vector<Wanted> stencil;
  } pending[2];  // [0] border, [1] interior
  Set* sets[2] = {&border_, &interior_};
  for_each_node(Box{{0, 0, 0}, coarse_layout.interior()}, [&](int x, int y, int z) {
    const Index3 c{coarse.box.lo[0] + x, coarse.box.lo[1] + y, coarse.box.lo[2] + z};
    if (!block.is_restricted(c)) return;
    const int which = on_border(block, c) ? 0 : 1;
    Index3 q;
    for (int a = 0; a < 3; ++a) q[a] = block.fine_index(a, 2 * c[a]);
    sets[which]->coarse_offset.push_back(coarse_layout.index(x, y, z));
    pending[which].twin.push_back(linear_index(q, nf));
    std::vector<Wanted>& stencil = pending[which].stencil;
    if (which == 0 && filter == RestrictionFilter::full_weighting) {
      double total = 0;
      const std::size_t start = stencil.size();
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            Index3 m{q[0] + dx, q[1] + dy, q[2] + dz};
            bool inside = true;
            for (int a = 0; a < 3; ++a) {
              if (block.faces[a][0] == FaceKind::periodic)
                m[a] = (m[a] + nf[a]) % nf[a];
              else if (m[a] < 0 || m[a] >= nf[a])
                inside = false;  // beyond a wall face (interface faces are >= 2 away)
            }
            if (!inside) continue;
            const double w = w1[dx + 1] * w1[dy + 1] * w1[dz + 1];
            stencil.push_back({linear_index(m, nf), w});
            total += w;
          }
      for (std::size_t e = start; e < stencil.size(); ++e) stencil[e].weight /= total;
    }
    sets[which]->first_entry.push_back(std::int64_t(stencil.size()));
  });

  auto owner = [&](std::int64_t g) { return fine.owner_of(from_linear_index(g, nf)); };
  for (int which = 0; which < 2; ++which) {
    Set& set = *sets[which];
    const Pending& pend = pending[which];
    // 2. Every fine node needed, once per owner and kind (populations of the twins, f - f^eq
    //    of the filter stencils' nodes), sorted; the owners learn what to send. 3. Buffer
    //    positions: sender segments in rank order, each sorted as asked.
    auto plan = [&](const std::vector<std::int64_t>& nodes, int tag, int values,
                    PopulationTransfer<T>& transfer) {
      WantedPlan p = plan_level_nodes(comm, nodes, fine, fine_layout, nf, "FineToCoarse");
      transfer =
          PopulationTransfer<T>(comm, tag, std::move(p.send_offsets), p.recv_nodes(), values);
      std::vector<std::int64_t> position;
      position.reserve(nodes.size());
      for (std::int64_t g : nodes) {
        const int r = owner(g);
        position.push_back(transfer.first_node_from(r) + p.index_in(r, g));
      }
      return position;
    };
    set.twin = plan(pend.twin, 302 + 2 * which, d3q15::Q, set.transfer);
    std::vector<std::int64_t> stencil_nodes;
    for (const Wanted& w : pend.stencil) stencil_nodes.push_back(w.fine);
    const std::vector<std::int64_t> at =
        plan(stencil_nodes, 303 + 2 * which, neq_values, set.neq_transfer);
    for (std::size_t e = 0; e < at.size(); ++e)
      set.entries.push_back({at[e], pend.stencil[e].weight});
  }
}

template <class T>
void FineToCoarse<T>::Set::start() {
  transfer.begin_parts();
  neq_transfer.begin_parts();
}

template <class T>
void FineToCoarse<T>::Set::pack_until(const Field<T>& fine, std::int64_t limit) {
  transfer.pack_until(fine, limit, PopulationTransfer<T>::pack_populations);
  neq_transfer.pack_until(fine, limit, pack_non_equilibrium<T>);
}

template <class T>
void FineToCoarse<T>::Set::finish(const Field<T>& fine, Field<T>& coarse, double factor) {
  using namespace node_simd;
  constexpr int Q = d3q15::Q;
  // Sent from every rank: one without border nodes of its own may still own fine nodes that
  // others' filters need.
  transfer.finish_parts(fine, PopulationTransfer<T>::pack_populations);
  neq_transfer.finish_parts(fine, pack_non_equilibrium<T>);
  transfer.wait();
  neq_transfer.wait();
  const T* in = transfer.received().data();
  const T* nq = neq_transfer.received().data();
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
        for (int i = 0; i < Q; ++i) p[i * stride] = T(eq[i][l] + factor * (f[i][l] - eq[i][l]));
        continue;
      }
      // The filtered non-equilibrium part F[f - f^eq] (see the header).
      alignas(64) double neq[neq_values] = {};
      for (std::int64_t e = first_entry[c]; e < first_entry[c + 1]; ++e) {
        const double w = entries[e].weight;
        const T* g = nq + entries[e].node * neq_values;
#pragma omp simd aligned(neq : 64)
        for (int i = 0; i < neq_values; ++i) neq[i] += w * double(g[i]);
      }
      for (int i = 0; i < Q; ++i) p[i * stride] = T(eq[i][l] + factor * neq[i]);
    }
  }
}

template <class T>
std::size_t FineToCoarse<T>::Set::bytes() const {
  return transfer.bytes() + neq_transfer.bytes() + coarse_offset.size() * 3 * sizeof(std::int64_t) +
         entries.size() * sizeof(Entry);
}

template <class T>
std::int64_t FineToCoarse<T>::filtered_nodes() const {
  std::int64_t n = 0;
  for (std::size_t k = 0; k + 1 < border_.first_entry.size(); ++k)
    n += border_.first_entry[k + 1] > border_.first_entry[k];
  return n;
}

template class FineToCoarse<double>;
template class FineToCoarse<float>;

}  // namespace winglbm
