// Moving the fine block with a free-flying body (paper section 3.2 with the multi-block grid
// of section 4): between coarse steps the block is shifted by whole coarse cells, so that its
// nodes stay on coarse nodes and every interface keeps its shape.
//
// The fine populations of the shifted block (`to`) come from two places:
//  * a node the old block (`from`) covered keeps its populations, moved bit for bit to its new
//    index (a copy on this rank, or a message from the rank that owned it);
//  * a node the old block did not cover is filled from the coarse level as the interface
//    is: cubic 4-point Lagrange interpolation of the coarse populations along each axis on
//    which it lies between coarse nodes (tensor product, up to 4 x 4 x 4 coarse nodes,
//    one-sided next to a wall, wrapped on a periodic axis: lagrange.hpp), then the change of
//    lattice f = f^eq + tau_f / (2 tau_c) (f_I - f^eq) (rescale.hpp; per moment group for
//    MRT, as the interface does). Error O(dx^4) in space;
//    no time interpolation, since both levels are at the same time between coarse steps.
// The caller restricts the whole old block to the coarse level first (the coarse nodes it
// uncovers then hold the fine solution) and rebuilds the interface plans afterwards.
#pragma once

#include <mpi.h>

#include <array>
#include <cstdint>

#include "winglbm/collision/spec.hpp"
#include "winglbm/grid/field.hpp"
#include "winglbm/parallel/decomposition.hpp"
#include "winglbm/refinement/block_geometry.hpp"

namespace winglbm {

struct BlockShiftCounts {
  std::int64_t kept = 0;      // nodes whose populations moved from the old block (this rank)
  std::int64_t received = 0;  // of those, from another rank
  std::int64_t filled = 0;    // nodes filled from the coarse level (this rank)
};

// Writes every owned node of `next` (the fine level's layout, decomposition `fine`) with the
// populations of block `to`, given the populations `now` of block `from` and the coarse
// level. `from` and `to` must have the same fine node counts and faces (throws
// std::invalid_argument otherwise). Collective over `comm`, whose rank numbers are those of
// both decompositions.
template <class T>
BlockShiftCounts shift_fine_populations(MPI_Comm comm, const BlockGeometry& from,
                                        const BlockGeometry& to, const Decomposition& coarse_dec,
                                        const Field<T>& coarse, const Decomposition& fine_dec,
                                        const Field<T>& now, Field<T>& next, double tau_fine,
                                        double tau_coarse, const CollisionSpec& collision = {});

// The shift (fine cells per axis, even) that brings the block of `block` back around
// `centre` (domain fine positions): zero on an axis where the centre is within one coarse
// cell (2 fine cells) of the block centre, else the whole coarse cells that centre it again
// (nearest image on a periodic axis).
Index3 follow_shift(const BlockGeometry& block, const std::array<double, 3>& centre);

}  // namespace winglbm
