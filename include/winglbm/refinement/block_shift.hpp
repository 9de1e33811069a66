// Moving the fine block with a free-flying body (paper section 3.2 with the multi-block grid
// of section 4): between coarse steps the block is shifted by whole coarse cells, so that its
// nodes stay on coarse nodes and every interface keeps its shape.
//
// The fine populations of the shifted block (`to`) come from two places:
//  * a node the old block (`from`) covered keeps its populations, moved bit for bit to its new
//    index (a copy on this rank, or a message from the rank that owned it);
//  * a node the old block did not cover is filled from the coarse level by the interface's
//    prolongation (prolongation.hpp): the spatial interpolation (up to 4 x 4 x 4 coarse
//    nodes) and the change of lattice; no time interpolation, since both levels are at the
//    same time between coarse steps.
// The caller restricts the whole old block to the coarse level first (the coarse nodes it
// uncovers then hold the fine solution) and rebuilds the interface plans afterwards.
#pragma once

#include <mpi.h>

#include <array>
#include <cstdint>

#include "winglbm/grid/field.hpp"
#include "winglbm/lattice/population_slots.hpp"
#include "winglbm/parallel/decomposition.hpp"
#include "winglbm/refinement/block_geometry.hpp"
#include "winglbm/refinement/prolongation.hpp"

namespace winglbm {

struct BlockShiftCounts {
  std::int64_t kept = 0;      // nodes whose populations moved from the old block (this rank)
  std::int64_t received = 0;  // of those, from another rank
  std::int64_t filled = 0;    // nodes filled from the coarse level (this rank)
};

// Writes every owned node of `next` (the fine level's layout, decomposition `fine`) with the
// populations of block `to`, given the populations `now` of block `from` and the coarse
// level, whose populations lie where `coarse_at` says (Level::slots(); `now` and `next` in
// canonical order, as the fine level is between coarse steps). `from` and `to` must have the
// same fine node counts and faces (throws std::invalid_argument otherwise). Collective over
// `comm`, whose rank numbers are those of both decompositions.
template <class T>
BlockShiftCounts shift_fine_populations(MPI_Comm comm, const BlockGeometry& from,
                                        const BlockGeometry& to, const Decomposition& coarse_dec,
                                        const Field<T>& coarse, const PopulationSlots& coarse_at,
                                        const Decomposition& fine_dec, const Field<T>& now,
                                        Field<T>& next, const Prolongation& prolongation);

// The shift (fine cells per axis, even) that brings the block of `block` back around
// `centre` (domain fine positions): zero on an axis where the centre is within one coarse
// cell (2 fine cells) of the block centre, else the whole coarse cells that centre it again
// (nearest image on a periodic axis).
Index3 follow_shift(const BlockGeometry& block, const std::array<double, 3>& centre);
// The offset (fine cells per axis) of `centre` from the block centre, the nearest image on a
// periodic axis; 0 on an axis the block spans (it never shifts along it). follow_shift shifts
// where its size exceeds 2.
std::array<double, 3> offset_from_block_centre(const BlockGeometry& block,
                                               const std::array<double, 3>& centre);

}  // namespace winglbm
