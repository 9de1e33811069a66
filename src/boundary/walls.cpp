#include "winglbm/boundary/walls.hpp"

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
  for_each_node(Box{{0, 0, 0}, n}, [&](int x, int y, int z) {
    const Index3 g{dec.box.lo[0] + x, dec.box.lo[1] + y, dec.box.lo[2] + z};
    Node node{layout.index(x, y, z), int(refills_[0].size()), 0};
    for (int i = 1; i < Q; ++i) {
      const Index3 source{g[0] - cx[i], g[1] - cy[i], g[2] - cz[i]};
      if (inside(source)) continue;
      const Index3 partner_source{g[0] + cx[i], g[1] + cy[i], g[2] + cz[i]};
      const int o = opposite[i];
      if (inside(partner_source)) {  // f_i = f_opp(i) of this node, eq. (A.19)
        refills_[int(Parity::canonical)].push_back({canonical.at[i], canonical.at[o]});
        refills_[int(Parity::swapped)].push_back({swapped.at[i], swapped.at[o]});
      } else {
        // Edge or corner pair: the partner g_opp(i) this node pushed out, found at x - c_i
        // after a push, in its own slot i after an in-place even sweep.
        const std::int64_t pushed_out = PopulationSlots::offset_of(layout, o);
        refills_[int(Parity::canonical)].push_back({canonical.at[i], canonical.at[o] + pushed_out});
        refills_[int(Parity::swapped)].push_back({swapped.at[i], i * layout.stride()});
      }
      ++node.count;
    }
    if (node.count > 0) nodes_.push_back(node);
  });
}

template <class T>
void Walls<T>::apply(Field<T>& f, Parity parity) const {
  using namespace d3q15;
  const PopulationSlots slots = PopulationSlots::of(f, parity);
  const std::vector<Refill>& refills = refills_[int(parity)];
  T* base = f.component(0);
  for (const Node& node : nodes_) {
    T* p = base + node.index;
    for (int k = node.first; k < node.first + node.count; ++k)
      p[refills[k].to] = p[refills[k].from];  // eq. (A.19)
    T fi[Q];
    for (int i = 0; i < Q; ++i) fi[i] = p[slots.at[i]];
    const Moments m = moments(fi);
    add_force(fi, -m.ux, -m.uy, -m.uz);  // g = -u* Sh/dt, then eq. (A.9)
    for (int i = 0; i < Q; ++i) p[slots.at[i]] = fi[i];
  }
}

template class Walls<double>;
template class Walls<float>;

}  // namespace winglbm
