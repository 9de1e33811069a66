// Where the fine block lies in the domain, and what that makes of every node of both levels
// (paper section 4; DESIGN.md sections 2 and 3).
//
// Positions are in fine lattice units over the whole domain of W cells per axis. The coarse
// level (spacing 2) covers the domain: coarse node j sits at 2j, so a periodic axis has W/2
// coarse nodes and a walled axis W/2 + 1 (walls on the outermost nodes). The fine block is
// `extent` fine cells, extent + 1 fine nodes, from `origin`; origin and extent are even, so
// the block's outermost nodes coincide with coarse nodes. Where the block reaches a wall it
// is clipped there and that face of the fine level is a wall face; an extent of at least W
// on a periodic axis makes the fine level periodic along it (W fine nodes). Other faces are
// interfaces, whose outermost fine layer is filled from the coarse level; a block may wrap
// around a periodic axis. The origin is a run-time value: a free-flying body moves the block,
// and the interface plans are rebuilt from a new geometry.
#pragma once

#include <array>
#include <cstdint>

#include "winglbm/grid/box.hpp"
#include "winglbm/lbm/level.hpp"

namespace winglbm {

struct BlockGeometry {
  Index3 domain_cells{0, 0, 0};  // W per axis, fine cells
  std::array<bool, 3> periodic{true, true, true};
  Index3 origin{0, 0, 0};  // domain fine position of fine node 0 (even; in [0, W))
  Index3 extent{0, 0, 0};  // fine cells of the block per axis (even)
  std::array<std::array<FaceKind, 2>, 3> faces{};  // of the fine level

  // Nodes per axis of the coarse level, of the fine level, and of the whole domain at the
  // fine spacing (what a uniform fine level would have).
  Index3 coarse_nodes() const;
  Index3 fine_nodes() const;
  Index3 domain_fine_nodes() const;

  // Domain fine position (wrapped into [0, W) on a periodic axis) of fine node q on `axis`.
  int fine_position(int axis, int q) const;
  // The fine node index on `axis` at domain fine position `pos`, or -1 if the block does not
  // reach it.
  int fine_index(int axis, int pos) const;

  // A fine node on the outermost layer of an interface face: rebuilt from the coarse level.
  bool is_interface_node(const Index3& q) const;
  // A coarse node whose populations are replaced from its coincident fine node: every coarse
  // node the block covers except those on an interface face (their fine twins are only
  // interpolated from the coarse level, so restricting them would feed the coarse level its
  // own data back).
  bool is_restricted(const Index3& coarse) const;

  // Volume weights that partition the domain exactly: a fine node weighs the part of its
  // unit cell inside the block, a coarse node the part of its cell (side 2) outside it, and
  // cells are cut at the walls. Sum of p with these weights is the total mass counted once.
  double fine_weight(const Index3& q) const;
  double coarse_weight(const Index3& coarse) const;
  // The same weights as products of factors along each axis, for sums over many nodes:
  // fine_weight(q) = prod_a fine_factor(a, q_a); coarse_weight(c) = prod_a cell_factor(a, c_a)
  // - prod_a inside_factor(a, c_a) (the node's cell, less its part inside the block).
  double fine_factor(int axis, int q) const;
  double cell_factor(int axis, int coarse) const;
  double inside_factor(int axis, int coarse) const;

  std::int64_t fine_cells() const;    // fine nodes
  std::int64_t coarse_cells() const;  // coarse nodes (the whole domain)

  // Counts in one rank's box, for memory estimates: the interface nodes in a box of fine
  // nodes; the restricted nodes in a box of coarse nodes and (deep) those of them whose
  // neighbours are all restricted too (or beyond a wall).
  std::int64_t interface_nodes_in(const Box& fine) const;
  std::int64_t restricted_nodes_in(const Box& coarse, bool deep = false) const;
  // Whether coarse index c on `axis` lies in the restricted range of that axis (restricted
  // nodes are the product of these ranges); an index beyond a wall gives `beyond_wall`.
  bool restricted_along(int axis, int c, bool beyond_wall) const;
  // The nodes of a box of coarse nodes whose swept values nothing reads (the coarse sweep may
  // leave them, Level::leave_unswept): restricted, off the walls, and with every neighbour
  // restricted too, so that what they stream reaches only restricted nodes, whose states the
  // restriction replaces before anything reads them (refinement/two_level_grid.cpp, step).
  // Empty where they are not one box: a block wrapping around a periodic axis, or spanning it.
  Box unread_coarse_box(const Box& coarse) const;
};

// The block of `extent` fine cells per axis whose low corner is at domain fine position `lo`
// (both even; lo may be negative or beyond W: clipped at a wall, wrapped on a periodic axis).
// Throws std::invalid_argument for odd values, a domain too small for the 4-point stencils
// (W >= 8) or a block with fewer than 4 fine cells along an axis after clipping.
BlockGeometry place_block(const Index3& domain_cells, const std::array<bool, 3>& periodic,
                          const Index3& lo, const Index3& extent);

// The even origin that centres a block of `extent` cells on `centre` (fine positions).
Index3 centred_origin(const std::array<double, 3>& centre, const Index3& extent);

// The fine level's spec (nodes, periodicity, interface faces) for this block; tau, rank grid
// and body force are left for the caller.
LevelSpec fine_level_shape(const BlockGeometry& block);
// The coarse level's: the whole domain at spacing 2.
LevelSpec coarse_level_shape(const BlockGeometry& block);

}  // namespace winglbm
