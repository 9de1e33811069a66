// No-slip walls on the non-periodic domain faces (paper, Appendix A.4).
//
// The wall lies on the outermost nodes. After streaming, the populations of a wall node that
// would have come from outside the domain are unknown; they are set by bounce-back from the
// opposite population that has just arrived from the fluid, eq. (A.19): f_i* = f_opp(i).
// At an edge or corner node some pairs (i, opp(i)) both come from outside; each of them then
// takes the population of its partner that this node pushed out through the wall (found in
// the ghost layer), which keeps the node's mass. Bounce-back leaves a slip velocity u*,
// eq. (A.6), on the wall node; the body force g = -u* (Sh/dt = 1 with dx = 1) added by
// eq. (A.9) cancels it, which the paper reports keeps the run stable for tau < 0.53.
// Only the faces marked as walls are treated: a fine block's interface face (whose outermost
// nodes the grid interface rebuilds entirely) is left alone.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "winglbm/grid/field.hpp"
#include "winglbm/lattice/d3q15.hpp"
#include "winglbm/lattice/population_slots.hpp"
#include "winglbm/parallel/decomposition.hpp"

namespace winglbm {

// [axis][0 low, 1 high]: true where the level's face is a no-slip wall.
using WallFaces = std::array<std::array<bool, 2>, 3>;

// Every face of every non-periodic axis a wall: a level without a fine-block interface.
inline WallFaces walls_on_non_periodic_faces(const Decomposition& d) {
  WallFaces w{};
  for (int a = 0; a < 3; ++a) w[a] = {!d.periodic[a], !d.periodic[a]};
  return w;
}

template <class T>
class Walls {
 public:
  Walls(const Decomposition& decomposition, const Field<T>& layout)
      : Walls(decomposition, layout, walls_on_non_periodic_faces(decomposition)) {}
  // `wall_faces` may mark only faces of non-periodic axes.
  Walls(const Decomposition& decomposition, const Field<T>& layout, const WallFaces& wall_faces);
  // Bounce-back and slip-cancelling force on every wall node this rank owns, on the state
  // stored with `parity` (lattice/population_slots.hpp). Swapped: after an in-place even sweep
  // and the pull halo, the bounced-back values go to the ghost slots the odd sweep reads.
  void apply(Field<T>& f, Parity parity = Parity::canonical) const;
  // The same on the wall nodes of rows y in [y_lo, y_hi) of planes z in [z_lo, z_hi) only
  // (local coordinates), for a sweep that treats its rows as it goes (Level::step_pair). In
  // swapped parity a node's refills and force touch only the slots its own odd-sweep update
  // reads; in canonical parity its own slots and the ghost slots it pushed out.
  void apply_rows(Field<T>& f, Parity parity, int y_lo, int y_hi, int z_lo, int z_hi) const;
  std::size_t owned_wall_nodes() const { return nodes_.size(); }
  // The owned nodes that are not wall nodes, as a box in local coordinates.
  const Box& fluid_box() const { return fluid_box_; }

 private:
  struct Refill {  // data[node index + to] = data[node index + from]
    std::int64_t to, from;
  };
  struct Pattern {  // the refills of one kind of wall node (a face's, an edge's, a corner's)
    int count = 0;
    Refill refills[2][d3q15::Q];  // [Parity]
  };
  struct Node {
    std::int64_t index;
    std::int64_t pattern;  // in patterns_
  };
  // nodes_[k0, k1) (k0 the first of a run or not in one), in order.
  void apply_nodes(Field<T>& f, Parity parity, std::size_t k0, std::size_t k1) const;
  std::vector<Pattern> patterns_;
  std::vector<Node> nodes_;
  std::vector<char> run_start_;  // per node: the first of a run of simd::lanes alike
  Box fluid_box_;
};

}  // namespace winglbm
