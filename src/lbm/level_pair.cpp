// Level::step_pair: the even and the odd in-place sweep of two steps in one pass over memory
// (temporal blocking; level.hpp). Bitwise step(); step(): every node's update reads the same
// values in either order, because of which slots each part of a step reads and writes.
//
// In place (lbm/stream_collide_aa.hpp), with x a node and i a direction:
//  * the even update of x (eq. A.8, collision half) reads and writes x's own slots only;
//  * the odd update of x reads and writes one set of slots, S(x), that no other node's odd
//    update touches: the slots of x's neighbours x - c_i (and its own) holding what streams
//    into x, and those it streams into. Those of x - c_i were written by the even update of
//    x - c_i;
//  * the walls after the even sweep (boundary/walls.hpp, swapped parity) and the body force
//    (A.9) at x read what the even updates of x's neighbours wrote there and write into S(x)
//    only; after the odd sweep (canonical) they read and write x's own slots, which the odd
//    updates of x's neighbours wrote, and the ghost slots x pushed out;
//  * a periodic x with one rank along it: the pulled copies of a row (after its even update)
//    fill the ghost ends that the odd updates of the rows beside it read; the pushed copies
//    (after its odd update) move what it pushed out of its ends into the rows beside it, where
//    the walls after the odd sweep and the next step read it (PopulationHalo::copy_x_row).
// So the odd update of row (y, z) may run once the even updates of the rows (y +- 1, z +- 1)
// and the walls and force after the even sweep at (y, z) are done; those at (y, z) once the
// even updates of the rows beside it are; and the walls and force after the odd sweep at
// (y, z) once the odd updates of the rows beside it are. The pass goes plane by plane: the
// even sweep of plane z, the walls after it of plane z - 1, the odd sweep of z - 2, the walls
// after it of z - 3; in tiles of rows, each tile taking one row more of the even sweep and of
// its walls, and one row fewer of the walls after the odd sweep, than its own rows, so that the
// next tile's first rows find what they need.
// A plane next to a neighbour rank along z (or this rank across a periodic z): its even update
// comes first, so that the pulled halo can fly during the pass; its walls after the even sweep
// and its odd update wait for that halo, after the pass, and then the pushed halo; the walls
// after the odd sweep of it and of the plane beside it wait for those.
#include <algorithm>
#include <climits>

#include "winglbm/lbm/level.hpp"
#include "winglbm/lbm/stream_collide_aa.hpp"

namespace winglbm {

template <class T>
bool Level<T>::can_step_pair() const {
  if (spec_.streaming != Streaming::aa || parity_ != Parity::canonical) return false;
  if (energy_requested_ || health_requested_) return false;
  // The same answer on every rank (their halos must agree): the thinnest box along z.
  int thinnest = INT_MAX;
  for (int c = 0; c < dec_.dims[2]; ++c)
    thinnest = std::min(thinnest, split_lo(dec_.global[2], dec_.dims[2], c + 1) -
                                      split_lo(dec_.global[2], dec_.dims[2], c));
  if (thinnest < 4) return false;
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0 && dz == 0) continue;
        const int r = dec_.neighbour[direction_index(dx, dy, dz)];
        if (r == MPI_PROC_NULL) continue;
        if (dy != 0) return false;                         // a halo across y: in every plane
        if (dz == 0 && r != dec_.rank) return false;       // another rank along x
        if (dz == 0 && !halo_.has_x_self()) return false;  // (not expected)
      }
  return true;
}

template <class T>
void Level<T>::step_pair() {
  if (!can_step_pair()) {
    step();
    step();
    return;
  }
  using Move = typename PopulationHalo<T>::Move;
  const Index3 n = f_.interior();
  const int ny = n[1], nz = n[2];
  // A z side with a halo: a neighbour rank, or this rank across a periodic z.
  bool linked[2] = {false, false};  // [high side]
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx)
      for (int side = 0; side < 2; ++side)
        linked[side] =
            linked[side] || dec_.neighbour[direction_index(dx, dy, side ? 1 : -1)] != MPI_PROC_NULL;
  const bool x_rows = halo_.has_x_self();
  // Planes whose parts wait for the halo, within `d` planes of a linked side: the walls after
  // the even sweep of the boundary plane (d = 0), the odd updates of it and the plane next to
  // it (1), the walls after the odd sweep of those and the next (2).
  auto near_link = [&](int z, int d) {
    return (linked[0] && z <= d) || (linked[1] && z >= nz - 1 - d);
  };
  auto halo_plane = [&](int z) { return near_link(z, 0); };
  auto late_odd = [&](int z) { return near_link(z, 1); };
  auto late_odd_walls = [&](int z) { return near_link(z, 2); };
  const PopulationSlots swapped = PopulationSlots::of(f_, Parity::swapped);
  const PopulationSlots canonical = PopulationSlots::of(f_, Parity::canonical);
  auto halo = [&](auto&& part) {
    const double t0 = halo_timer_ ? MPI_Wtime() : 0;
    part();
    if (halo_timer_) *halo_timer_ += MPI_Wtime() - t0;
  };
  std::visit(
      [&](const auto& collision) {
        // The kernel over rows [y0, y1) of plane z, each row's x copies right after it.
        auto rows = [&](bool odd, int y0, int y1, int z) {
          if (y0 >= y1) return;
          const RowBlock block{y0, y1, z, z + 1};
          const Move move = odd ? Move::push : Move::pull;
          int pending = -1;
          auto copy_pending = [&](int y, int) {
            if (pending >= 0) halo_.copy_x_row(f_, pending, z, move);
            pending = y;
          };
          auto none = [](int, int) {};
          if (odd && x_rows)
            stream_collide_in_place_rows(f_, collision, block, SweepKernel::lines, copy_pending);
          else if (odd)
            stream_collide_in_place_rows(f_, collision, block, SweepKernel::lines, none);
          else if (x_rows)
            collide_swap_rows(f_, collision, block, SweepKernel::lines, copy_pending);
          else
            collide_swap_rows(f_, collision, block, SweepKernel::lines, none);
          if (x_rows) copy_pending(-1, z);
        };
        auto even_walls = [&](int y0, int y1, int z) {  // eq. (A.19), then (A.9)
          walls_.apply_rows(f_, Parity::swapped, y0, y1, z, z + 1);
          add_body_force_rows(swapped, y0, y1, z, z + 1);
        };
        auto odd_walls = [&](int y0, int y1, int z) {
          walls_.apply_rows(f_, Parity::canonical, y0, y1, z, z + 1);
          add_body_force_rows(canonical, y0, y1, z, z + 1);
        };
        // 1. The even updates of the planes the pulled halo sends, then the sends.
        const bool any_link = linked[0] || linked[1];
        if (any_link) {
          halo([&] { halo_.begin(Move::pull); });
          if (x_rows) halo_.begin_copying_x_by_planes();
          for (int z : {0, nz - 1})
            if (halo_plane(z)) rows(false, 0, ny, z);
          complete_sweep_stores();
          halo([&] { halo_.send(f_); });
        }
        // 2. The pass, tile by tile (rows [y0, y1) of the odd sweep), plane by plane.
        const int tile = pair_tile_rows_;
        int even_from = 0, walls_from = 0, odd_walls_from = 0;
        for (int y0 = 0; y0 < ny; y0 += tile) {
          const int y1 = std::min(ny, y0 + tile);
          const bool last = y1 == ny;
          const int even_to = last ? ny : y1 + 2, walls_to = last ? ny : y1 + 1,
                    odd_walls_to = last ? ny : y1 - 1;
          for (int s = 0; s < nz + 3; ++s) {
            if (s < nz && !halo_plane(s)) rows(false, even_from, even_to, s);
            const int w = s - 1, o = s - 2, ow = s - 3;
            if (w >= 0 && w < nz && !halo_plane(w)) even_walls(walls_from, walls_to, w);
            if (o >= 0 && o < nz && !late_odd(o)) rows(true, y0, y1, o);
            if (ow >= 0 && ow < nz && !late_odd_walls(ow))
              odd_walls(odd_walls_from, std::max(odd_walls_from, odd_walls_to), ow);
            if (any_link && s % 4 == 3) halo([&] { halo_.test(); });
          }
          even_from = even_to;
          walls_from = walls_to;
          odd_walls_from = std::max(odd_walls_from, odd_walls_to);
        }
        if (!any_link) return;
        // 3. The pulled halo; the boundary planes' walls and odd updates; the pushed halo; the
        //    walls after the odd sweep that waited for it.
        complete_sweep_stores();
        halo([&] { halo_.finish(f_); });
        for (int z : {0, nz - 1})
          if (halo_plane(z)) even_walls(0, ny, z);
        halo([&] { halo_.begin(Move::push); });
        if (x_rows) halo_.begin_copying_x_by_planes();
        for (int z = 0; z < nz; ++z)
          if (late_odd(z)) rows(true, 0, ny, z);
        complete_sweep_stores();
        halo([&] { halo_.send(f_); });
        halo([&] { halo_.finish(f_); });
        for (int z = 0; z < nz; ++z)
          if (late_odd_walls(z)) odd_walls(0, ny, z);
      },
      collision_);
  set_parity(Parity::canonical);
}

template void Level<double>::step_pair();
template void Level<float>::step_pair();
template bool Level<double>::can_step_pair() const;
template bool Level<float>::can_step_pair() const;

}  // namespace winglbm
