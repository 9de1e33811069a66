#include "winglbm/boundary/walls.hpp"

#include <algorithm>

#include "winglbm/common/simd.hpp"
#include "winglbm/lattice/d3q15.hpp"

namespace winglbm {

template <class T>
Walls<T>::Walls(const Decomposition& dec, const Field<T>& layout, const WallFaces& wall) {
  using namespace d3q15;
  const Index3 n = layout.interior();
  // A source beyond an interface face counts as inside: that face is not the walls' concern.
  auto inside = [&](const Index3& g) {
    for (int a = 0; a < 3; ++a)
      if ((wall[a][0] && g[a] < 0) || (wall[a][1] && g[a] >= dec.global[a])) return false;
    return true;
  };
  fluid_box_ = Box{{0, 0, 0}, n};
  for (int a = 0; a < 3; ++a) {
    if (wall[a][0] && dec.box.lo[a] == 0) fluid_box_.lo[a] = 1;
    if (wall[a][1] && dec.box.hi[a] == dec.global[a]) fluid_box_.hi[a] = n[a] - 1;
  }
  const PopulationSlots canonical = PopulationSlots::of(layout, Parity::canonical);
  const PopulationSlots swapped = PopulationSlots::of(layout, Parity::swapped);
  // A node's refills are offsets from its index, the same for every node of a face (or of an
  // edge, a corner): stored once per kind, in patterns_ (a handful), not per node.
  auto same = [](const Refill& a, const Refill& b) { return a.to == b.to && a.from == b.from; };
  for_each_node(Box{{0, 0, 0}, n}, [&](int x, int y, int z) {
    const Index3 g{dec.box.lo[0] + x, dec.box.lo[1] + y, dec.box.lo[2] + z};
    Refill mine[2][Q];
    int count = 0;
    for (int i = 1; i < Q; ++i) {
      const Index3 source{g[0] - cx[i], g[1] - cy[i], g[2] - cz[i]};
      if (inside(source)) continue;
      const Index3 partner_source{g[0] + cx[i], g[1] + cy[i], g[2] + cz[i]};
      const int o = opposite[i];
      if (inside(partner_source)) {  // f_i = f_opp(i) of this node, eq. (A.19)
        mine[int(Parity::canonical)][count] = {canonical.at[i], canonical.at[o]};
        mine[int(Parity::swapped)][count] = {swapped.at[i], swapped.at[o]};
      } else {
        // Edge or corner pair: the partner g_opp(i) this node pushed out, found at x - c_i
        // after a push, in its own slot i after an in-place even sweep.
        const std::int64_t pushed_out = PopulationSlots::offset_of(layout, o);
        mine[int(Parity::canonical)][count] = {canonical.at[i], canonical.at[o] + pushed_out};
        mine[int(Parity::swapped)][count] = {swapped.at[i], i * layout.stride()};
      }
      ++count;
    }
    if (count == 0) return;
    auto is_mine = [&](const Pattern& q) {
      return q.count == count && std::equal(mine[0], mine[0] + count, q.refills[0], same) &&
             std::equal(mine[1], mine[1] + count, q.refills[1], same);
    };
    auto found = std::find_if(patterns_.begin(), patterns_.end(), is_mine);
    if (found == patterns_.end()) {
      Pattern pattern;
      pattern.count = count;
      for (int p = 0; p < 2; ++p) std::copy(mine[p], mine[p] + count, pattern.refills[p]);
      found = patterns_.insert(patterns_.end(), pattern);
    }
    nodes_.push_back({layout.index(x, y, z), found - patterns_.begin()});
  });
  // Runs of `lanes` consecutive nodes of a row with the same refills (a face's nodes, not its
  // edges): apply() treats each as one vector of nodes.
  auto alike = [&](const Node& a, const Node& b) {
    return b.index == a.index + 1 && b.pattern == a.pattern;
  };
  run_start_.assign(nodes_.size(), 0);
  constexpr std::size_t lanes = simd::lanes;
  for (std::size_t k = 0; k + lanes <= nodes_.size();) {
    std::size_t l = 1;
    while (l < lanes && alike(nodes_[k + l - 1], nodes_[k + l])) ++l;
    if (l == lanes) {
      run_start_[k] = 1;
      k += lanes;
    } else {
      k += l;
    }
  }
}

template <class T>
void Walls<T>::apply(Field<T>& f, Parity parity) const {
  apply_nodes(f, parity, 0, nodes_.size());
}

template <class T>
void Walls<T>::apply_rows(Field<T>& f, Parity parity, int y_lo, int y_hi, int z_lo,
                          int z_hi) const {
  if (y_lo >= y_hi) return;
  // nodes_ is in index order and a run lies within a row: the rows' nodes are a range per
  // plane, from row y_lo to the ghost row y_hi ends it (index(0, y_hi, z) < index(0, 0, z + 1)).
  auto first_at = [&](std::int64_t index) {
    return std::size_t(std::lower_bound(nodes_.begin(), nodes_.end(), index,
                                        [](const Node& n, std::int64_t i) { return n.index < i; }) -
                       nodes_.begin());
  };
  for (int z = z_lo; z < z_hi; ++z)
    apply_nodes(f, parity, first_at(f.index(0, y_lo, z)), first_at(f.index(0, y_hi, z)));
}

template <class T>
void Walls<T>::apply_nodes(Field<T>& f, Parity parity, std::size_t k0, std::size_t k1) const {
  using namespace d3q15;
  using simd::lanes;
  using simd::Vec;
  typedef T Values __attribute__((vector_size(lanes * sizeof(T))));  // lanes nodes' T values
  const PopulationSlots slots = PopulationSlots::of(f, parity);
  const int side = int(parity);
  T* base = f.component(0);
  for (std::size_t k = k0; k < k1;) {
    const Node& node = nodes_[k];
    T* p = base + node.index;
    const Pattern& pattern = patterns_[std::size_t(node.pattern)];
    const Refill* refills = pattern.refills[side];
    if (run_start_[k]) {
      // `lanes` nodes of a row at once: no node's refills read another's slots (each reads and
      // writes its own populations' slots, or the ghost slot of one it pushed out), so this is
      // the node-by-node loop below, lane by lane.
      for (int r = 0; r < pattern.count; ++r)
        __builtin_memcpy(p + refills[r].to, p + refills[r].from, sizeof(Values));  // eq. (A.19)
      Values fi[Q];
      Vec fv[Q];
#pragma GCC unroll 15
      for (int i = 0; i < Q; ++i) {
        __builtin_memcpy(&fi[i], p + slots.at[i], sizeof(Values));
        fv[i] = __builtin_convertvector(fi[i], Vec);
      }
      const MomentsOf<Vec> m = moments_of<Vec>(fv);
      const Vec gx = -m.ux, gy = -m.uy, gz = -m.uz;  // g = -u* Sh/dt, then eq. (A.9)
#pragma GCC unroll 15
      for (int i = 0; i < Q; ++i) {
        const Vec df = 3.0 * E[i] * (cx[i] * gx + cy[i] * gy + cz[i] * gz);  // as add_force
        fi[i] += __builtin_convertvector(df, Values);
        __builtin_memcpy(p + slots.at[i], &fi[i], sizeof(Values));
      }
      k += lanes;
      continue;
    }
    for (int r = 0; r < pattern.count; ++r) p[refills[r].to] = p[refills[r].from];  // eq. (A.19)
    T fi[Q];
    for (int i = 0; i < Q; ++i) fi[i] = p[slots.at[i]];
    const Moments m = moments(fi);
    add_force(fi, -m.ux, -m.uy, -m.uz);  // g = -u* Sh/dt, then eq. (A.9)
    for (int i = 0; i < Q; ++i) p[slots.at[i]] = fi[i];
    ++k;
  }
}

template class Walls<double>;
template class Walls<float>;

}  // namespace winglbm
