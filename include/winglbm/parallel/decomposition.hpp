// One grid level split into boxes over an MPI Cartesian communicator (DESIGN.md section 4).
// Each rank owns one box; the boxes tile the level's nodes exactly.
#pragma once

#include <mpi.h>

#include <array>
#include <cstdint>
#include <vector>

#include "winglbm/grid/box.hpp"

namespace winglbm {

// Direction index of an offset (dx, dy, dz) in {-1, 0, 1}^3; 13 is (0, 0, 0).
inline constexpr int direction_index(int dx, int dy, int dz) {
  return (dx + 1) + 3 * (dy + 1) + 9 * (dz + 1);
}

// The rank grid for `nranks` ranks over a level of `global` nodes: the components of
// `requested` that are > 0 are kept, the others are chosen to minimise the total box
// surface (the halo volume). Throws ConfigError naming parallel.ranks when the product
// does not match `nranks` or a box would have fewer than `min_nodes` nodes along an axis.
Index3 choose_rank_grid(int nranks, const Index3& global, const Index3& requested,
                        int min_nodes = 2);

// Nodes [lo, hi) of part `k` of `p` equal parts of `n` nodes (sizes differ by at most one).
inline int split_lo(int n, int p, int k) { return int(std::int64_t(n) * k / p); }

// The part of `p` equal parts of `n` nodes that holds node `g` (the inverse of split_lo).
inline int split_part(int n, int p, int g) {
  int k = int(std::int64_t(g) * p / n);
  while (k + 1 < p && split_lo(n, p, k + 1) <= g) ++k;
  while (k > 0 && split_lo(n, p, k) > g) --k;
  return k;
}

// The box of the part at Cartesian coordinates `c` of a level of `global` nodes split into
// `dims` parts per axis (split_lo along each axis).
inline Box box_of(const Index3& global, const Index3& dims, const Index3& c) {
  Box b;
  for (int a = 0; a < 3; ++a) {
    b.lo[a] = split_lo(global[a], dims[a], c[a]);
    b.hi[a] = split_lo(global[a], dims[a], c[a] + 1);
  }
  return b;
}

// The Cartesian coordinates of `rank` in a communicator that MPI_Cart_create made without
// reordering: MPI numbers such ranks row-major (the last coordinate fastest). Lets a plan
// know every rank's box before any communicator exists.
inline Index3 cart_coords(const Index3& dims, int rank) {
  return {rank / (dims[1] * dims[2]), (rank / dims[2]) % dims[1], rank % dims[2]};
}

struct Decomposition {
  MPI_Comm comm = MPI_COMM_NULL;  // Cartesian communicator (owned)
  Index3 dims{1, 1, 1};
  Index3 coords{0, 0, 0};
  Index3 global{0, 0, 0};
  std::array<bool, 3> periodic{true, true, true};
  Box box;  // this rank's nodes, global indices
  // neighbour[direction_index(d)]: the rank owning the nodes beyond this box in direction d,
  // MPI_PROC_NULL beyond a non-periodic domain face.
  std::array<int, 27> neighbour{};
  int rank = 0;
  int size = 1;

  Decomposition() = default;
  Decomposition(MPI_Comm parent, const Index3& global, const std::array<bool, 3>& periodic,
                const Index3& rank_grid);
  Decomposition(const Decomposition&) = delete;
  Decomposition& operator=(const Decomposition&) = delete;
  ~Decomposition();

  // The rank that owns global node `node`. The Cartesian communicator is made without
  // reordering, so this is also the node owner's rank in the parent communicator: the
  // grid interface (refinement/) uses it to address ranks of another level.
  int owner_of(const Index3& node) const;

 private:
  std::vector<int> rank_of_coords_;  // x-fastest table of MPI_Cart_rank
};

}  // namespace winglbm
