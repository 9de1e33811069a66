#include "winglbm/refinement/fine_to_coarse.hpp"

#include <algorithm>
#include <stdexcept>
#include <utility>

#include "winglbm/lattice/d3q15.hpp"
#include "winglbm/parallel/index_exchange.hpp"

namespace winglbm {

namespace {

std::int64_t linear(const Index3& p, const Index3& n) {
  return (std::int64_t(p[2]) * n[1] + p[1]) * n[0] + p[0];
}

Index3 unlinear(std::int64_t g, const Index3& n) {
  return {int(g % n[0]), int((g / n[0]) % n[1]), int(g / (std::int64_t(n[0]) * n[1]))};
}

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

// The ten quantities whose filtered values give the filtered equilibrium exactly (it is
// linear in p and u and quadratic in u): p, u and the products u_a u_b.
constexpr int kSecond = 10;

template <class T>
void second_moments(const T* f, double* q) {
  double g[d3q15::Q];
  for (int i = 0; i < d3q15::Q; ++i) g[i] = f[i];
  const d3q15::Moments m = d3q15::moments(g);
  q[0] = m.p;
  q[1] = m.ux;
  q[2] = m.uy;
  q[3] = m.uz;
  q[4] = m.ux * m.ux;
  q[5] = m.uy * m.uy;
  q[6] = m.uz * m.uz;
  q[7] = m.ux * m.uy;
  q[8] = m.ux * m.uz;
  q[9] = m.uy * m.uz;
}

// F[f^eq(p, u)] from the filtered quantities Fq, eq. (A.4) term by term.
void filtered_equilibria(const double* q, double (&eq)[d3q15::Q]) {
  using namespace d3q15;
  const double uu15 = 1.5 * (q[4] + q[5] + q[6]);
#pragma GCC unroll 15
  for (int i = 0; i < Q; ++i) {
    const double cu = cx[i] * q[1] + cy[i] * q[2] + cz[i] * q[3];
    const double cucu = cx[i] * cx[i] * q[4] + cy[i] * cy[i] * q[5] + cz[i] * cz[i] * q[6] +
                        2 * (cx[i] * cy[i] * q[7] + cx[i] * cz[i] * q[8] + cy[i] * cz[i] * q[9]);
    eq[i] = E[i] * (3 * q[0] + 3 * cu + 4.5 * cucu - uu15);
  }
}

}  // namespace

template <class T>
FineToCoarse<T>::FineToCoarse(MPI_Comm comm, const BlockGeometry& block,
                              const Decomposition& coarse, const Decomposition& fine,
                              const Field<T>& coarse_layout, const Field<T>& fine_layout,
                              double tau_fine, double tau_coarse, RestrictionFilter filter)
    : factor_(NonEquilibriumRescale::to_coarse(tau_fine, tau_coarse).factor) {
  int size = 1;
  MPI_Comm_size(comm, &size);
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
    pending[which].twin.push_back(linear(q, nf));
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
            stencil.push_back({linear(m, nf), w});
            total += w;
          }
      for (std::size_t e = start; e < stencil.size(); ++e) stencil[e].weight /= total;
    }
    sets[which]->first_entry.push_back(std::int64_t(stencil.size()));
  });

  auto owner = [&](std::int64_t g) { return fine.owner_of(unlinear(g, nf)); };
  for (int which = 0; which < 2; ++which) {
    Set& set = *sets[which];
    const Pending& pend = pending[which];
    // 2. Every fine node needed, once per owner, sorted; the owners learn what to send.
    std::vector<std::vector<std::int64_t>> wanted(size);
    for (std::int64_t g : pend.twin) wanted[owner(g)].push_back(g);
    for (const Wanted& w : pend.stencil) wanted[owner(w.fine)].push_back(w.fine);
    for (auto& list : wanted) {
      std::sort(list.begin(), list.end());
      list.erase(std::unique(list.begin(), list.end()), list.end());
    }
    const std::vector<std::vector<std::int64_t>> asked = exchange_wanted(comm, wanted);
    std::vector<std::vector<std::int64_t>> send_offsets(size);
    for (int r = 0; r < size; ++r)
      for (std::int64_t g : asked[r]) {
        const Index3 q = unlinear(g, nf);
        if (!fine.box.contains(q))
          throw std::logic_error("FineToCoarse: asked for a fine node this rank does not own");
        send_offsets[r].push_back(
            fine_layout.index(q[0] - fine.box.lo[0], q[1] - fine.box.lo[1], q[2] - fine.box.lo[2]));
      }
    std::vector<std::int64_t> recv_nodes(size);
    for (int r = 0; r < size; ++r) recv_nodes[r] = std::int64_t(wanted[r].size());
    set.transfer =
        PopulationTransfer<T>(comm, /*tag=*/302 + which, std::move(send_offsets), recv_nodes);
    // 3. Buffer positions: sender segments in rank order, each sorted as asked.
    auto position = [&](std::int64_t g) {
      const int r = owner(g);
      const auto it = std::lower_bound(wanted[r].begin(), wanted[r].end(), g);
      return set.transfer.first_node_from(r) + (it - wanted[r].begin());
    };
    for (std::int64_t g : pend.twin) set.twin.push_back(position(g));
    for (const Wanted& w : pend.stencil) set.entries.push_back({position(w.fine), w.weight});
    for (const Entry& e : set.entries) set.filter_node.push_back(e.node);
    std::sort(set.filter_node.begin(), set.filter_node.end());
    set.filter_node.erase(std::unique(set.filter_node.begin(), set.filter_node.end()),
                          set.filter_node.end());
    if (!set.entries.empty())
      set.second.assign(std::size_t(set.transfer.received_nodes()) * kSecond, 0.0);
  }
}

template <class T>
void FineToCoarse<T>::Set::apply(const Field<T>& fine, Field<T>& coarse, double factor) {
  constexpr int Q = d3q15::Q;
  transfer.post(fine);
  transfer.wait();
  const T* in = transfer.received().data();
  for (std::int64_t k : filter_node) second_moments(in + k * Q, second.data() + k * kSecond);
  const std::int64_t stride = coarse.stride();
  T* base = coarse.component(0);
  for (std::size_t k = 0; k < coarse_offset.size(); ++k) {
    double f[Q], eq[Q], feq[Q];
    for (int i = 0; i < Q; ++i) f[i] = in[twin[k] * Q + i];
    equilibria(d3q15::moments(f), eq);
    T* p = base + coarse_offset[k];
    if (first_entry[k + 1] == first_entry[k]) {
      for (int i = 0; i < Q; ++i) p[i * stride] = T(eq[i] + factor * (f[i] - eq[i]));  // rescale
      continue;
    }
    // The filtered non-equilibrium part F[f] - F[f^eq(p, u)], both filtered linearly.
    double fq[kSecond] = {};
    for (int i = 0; i < Q; ++i) f[i] = 0;
    for (std::int64_t e = first_entry[k]; e < first_entry[k + 1]; ++e) {
      const double w = entries[e].weight;
      const T* g = in + entries[e].node * Q;
      const double* q = second.data() + entries[e].node * kSecond;
      for (int i = 0; i < Q; ++i) f[i] += w * double(g[i]);
      for (int j = 0; j < kSecond; ++j) fq[j] += w * q[j];
    }
    filtered_equilibria(fq, feq);
    for (int i = 0; i < Q; ++i) p[i * stride] = T(eq[i] + factor * (f[i] - feq[i]));
  }
}

template <class T>
std::size_t FineToCoarse<T>::Set::bytes() const {
  return transfer.bytes() + coarse_offset.size() * 3 * sizeof(std::int64_t) +
         entries.size() * sizeof(Entry) + filter_node.size() * sizeof(std::int64_t) +
         second.size() * sizeof(double);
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
