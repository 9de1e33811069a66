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
// (y, z) once the odd updates of the rows beside it are. One more order the test found: the
// line kernels sweep the ghost lanes x = -1 and n too, and the odd kernel's ghost lane of a
// row overwrites a slot that an edge wall node of a row beside it reads in its refill after
// the even sweep (what it pushed out, in its own slot): so the walls after the even sweep of a
// row come before the odd updates of the rows beside it. The pass goes plane by plane: the
// even sweep of plane z, the walls after it of plane z - 1, the odd sweep of z - 2, the walls
// after it of z - 3; in tiles of rows [y0, y1) of the odd sweep, the even sweep taking rows up
// to y1 + 1, its walls up to y1, the walls after the odd sweep up to y1 - 2 (each range going
// on from where the last tile's stopped).
// A row next to a neighbour rank along y or z (or this rank across a periodic y or z): its
// even update comes first, so that the pulled halo can fly during the pass; its walls after
// the even sweep wait for that halo, and so do the odd updates of it and of the rows next to
// it (after the pass, with the pushed halo); the walls after the odd sweep of those and the
// next wait for the push. Another rank along x has halo nodes in every row: two plain steps. Held
// rows (begin_pair) wait for finish_pair, and so do the walls after the odd sweep of the rows
// beside them.
#include <algorithm>
#include <cstdint>
#include <stdexcept>

#include "winglbm/lbm/level.hpp"
#include "winglbm/lbm/stream_collide_aa.hpp"

namespace winglbm {

namespace {

// part(a, b) for each run [a, b) of rows in [y0, y1) of plane z whose flag (per row, z-major,
// ny rows per plane) is `value`, in order.
template <class Part>
void for_each_run(const std::vector<char>& flags, char value, int ny, int y0, int y1, int z,
                  Part&& part) {
  const char* f = flags.data() + std::size_t(z) * ny;
  for (int y = y0; y < y1;) {
    if (f[y] != value) {
      ++y;
      continue;
    }
    int end = y + 1;
    while (end < y1 && f[end] == value) ++end;
    part(y, end);
    y = end;
  }
}

// part(y0, y1, z) for each run of flagged rows (flags 1) of every plane of nz.
template <class Part>
void for_each_flagged_run(const std::vector<char>& flags, int ny, int nz, Part&& part) {
  for (int z = 0; z < nz; ++z)
    for_each_run(flags, 1, ny, 0, ny, z, [&](int a, int b) { part(a, b, z); });
}

}  // namespace

template <class T>
bool Level<T>::can_step_pair() const {
  if (spec_.streaming != Streaming::aa || parity_ != Parity::canonical || pair_open_) return false;
  if (energy_requested_ || health_requested_) return false;
  // The same answer on every rank (their halos must agree): the thinnest box along y and z.
  for (int a = 1; a <= 2; ++a)
    for (int c = 0; c < dec_.dims[a]; ++c)
      if (split_lo(dec_.global[a], dec_.dims[a], c + 1) -
              split_lo(dec_.global[a], dec_.dims[a], c) <
          4)
        return false;
  // Another rank along x has halo nodes in every row; a periodic x on one rank is copied
  // row by row (PopulationHalo::copy_x_row).
  return dec_.dims[0] == 1 && (!dec_.periodic[0] || halo_.has_x_self());
}

template <class T>
void Level<T>::step_pair() {
  if (!can_step_pair()) {
    step();
    step();
    return;
  }
  begin_pair({});
  finish_pair();
}

template <class T>
void Level<T>::pair_rows(bool odd, int y0, int y1, int z) {
  if (y0 >= y1) return;
  using Move = typename PopulationHalo<T>::Move;
  RowBlock block{y0, y1, z, z + 1};
  block.hole = unswept_;
  const Move move = odd ? Move::push : Move::pull;
  const bool x_rows = halo_.has_x_self();
  int pending = -1;
  auto copy_pending = [&](int y, int) {  // each row's x copies right after it
    if (pending >= 0) halo_.copy_x_row(f_, pending, z, move);
    pending = y;
  };
  auto none = [](int, int) {};
  std::visit(
      [&](const auto& collision) {
        if (odd && x_rows)  // eq. (A.8)
          stream_collide_in_place_rows(f_, collision, block, SweepKernel::lines, copy_pending);
        else if (odd)
          stream_collide_in_place_rows(f_, collision, block, SweepKernel::lines, none);
        else if (x_rows)  // eq. (A.8), the collision half
          collide_swap_rows(f_, collision, block, SweepKernel::lines, copy_pending);
        else
          collide_swap_rows(f_, collision, block, SweepKernel::lines, none);
      },
      collision_);
  if (x_rows) copy_pending(-1, z);
}

template <class T>
void Level<T>::pair_walls(Parity parity, int y0, int y1, int z) {
  walls_.apply_rows(f_, parity, y0, y1, z, z + 1);                         // eq. (A.19)
  add_body_force_rows(PopulationSlots::of(f_, parity), y0, y1, z, z + 1);  // eq. (A.9)
}

template <class T>
void Level<T>::timed_halo(const std::function<void()>& part) {
  const double t0 = halo_timer_ ? MPI_Wtime() : 0;
  part();
  if (halo_timer_) *halo_timer_ += MPI_Wtime() - t0;
}

template <class T>
void Level<T>::begin_pair(const std::vector<char>& held) {
  if (pair_open_ || !can_step_pair())
    throw std::logic_error("Level::begin_pair: a pair is open, or this level cannot pair");
  using Move = typename PopulationHalo<T>::Move;
  const Index3 n = f_.interior();
  const int ny = n[1], nz = n[2];
  if (!held.empty() && std::int64_t(held.size()) != std::int64_t(ny) * nz)
    throw std::logic_error("Level::begin_pair: one flag per row");
  // A y or z side with a halo: a neighbour rank, or this rank across a periodic axis.
  bool linked[3][2] = {};  // [axis][high side]
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if (dec_.neighbour[direction_index(dx, dy, dz)] == MPI_PROC_NULL) continue;
        if (dy != 0) linked[1][dy > 0] = true;
        if (dz != 0) linked[2][dz > 0] = true;
      }
  pair_linked_ = linked[1][0] || linked[1][1] || linked[2][0] || linked[2][1];
  // Rows whose parts wait, within `d` rows or planes of a linked side: the walls after the
  // even sweep of the boundary rows (d = 0), the odd updates of them and the rows next to
  // them (1), the walls after the odd sweep of those and the next (2); and the held rows' odd
  // updates and the walls after the odd sweep of them and the rows beside them.
  auto near_link = [&](int y, int z, int d) {
    return (linked[2][0] && z <= d) || (linked[2][1] && z >= nz - 1 - d) ||
           (linked[1][0] && y <= d) || (linked[1][1] && y >= ny - 1 - d);
  };
  auto is_held = [&](int y, int z) {
    return y >= 0 && y < ny && z >= 0 && z < nz && !held.empty() && held[std::size_t(z) * ny + y];
  };
  std::vector<char> halo_row(std::size_t(ny) * nz, 0);  // the rows the pulled halo sends
  pair_late_odd_.assign(std::size_t(ny) * nz, 0);
  pair_late_walls_.assign(std::size_t(ny) * nz, 0);
  for (int z = 0; z < nz; ++z)
    for (int y = 0; y < ny; ++y) {
      bool held_beside = false;
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy) held_beside = held_beside || is_held(y + dy, z + dz);
      halo_row[std::size_t(z) * ny + y] = near_link(y, z, 0);
      pair_late_odd_[std::size_t(z) * ny + y] = near_link(y, z, 1) || is_held(y, z);
      pair_late_walls_[std::size_t(z) * ny + y] = near_link(y, z, 2) || held_beside;
    }
  // 1. The even updates of the rows the pulled halo sends, then the sends.
  if (pair_linked_) {
    timed_halo([&] { halo_.begin(Move::pull); });
    if (halo_.has_x_self()) halo_.begin_copying_x_by_planes();
    for_each_flagged_run(halo_row, ny, nz, [&](int a, int b, int z) { pair_rows(false, a, b, z); });
    complete_sweep_stores();
    timed_halo([&] { halo_.send(f_); });
  }
  // 2. The pass, tile by tile (rows [y0, y1) of the odd sweep), plane by plane.
  const int tile = pair_tile_rows_;
  int even_from = 0, walls_from = 0, odd_walls_from = 0;
  for (int y0 = 0; y0 < ny; y0 += tile) {
    const int y1 = std::min(ny, y0 + tile);
    const bool last = y1 == ny;
    const int even_to = last ? ny : y1 + 2, walls_to = last ? ny : y1 + 1,
              odd_walls_to = std::max(odd_walls_from, last ? ny : y1 - 1);
    for (int s = 0; s < nz + 3; ++s) {
      const int w = s - 1, o = s - 2, ow = s - 3;
      if (s < nz)
        for_each_run(halo_row, 0, ny, even_from, even_to, s,
                     [&](int a, int b) { pair_rows(false, a, b, s); });
      if (w >= 0 && w < nz)
        for_each_run(halo_row, 0, ny, walls_from, walls_to, w,
                     [&](int a, int b) { pair_walls(Parity::swapped, a, b, w); });
      if (o >= 0 && o < nz)
        for_each_run(pair_late_odd_, 0, ny, y0, y1, o,
                     [&](int a, int b) { pair_rows(true, a, b, o); });
      if (ow >= 0 && ow < nz)
        for_each_run(pair_late_walls_, 0, ny, odd_walls_from, odd_walls_to, ow,
                     [&](int a, int b) { pair_walls(Parity::canonical, a, b, ow); });
      if (pair_linked_ && s % 4 == 3) timed_halo([&] { halo_.test(); });
    }
    even_from = even_to;
    walls_from = walls_to;
    odd_walls_from = odd_walls_to;
  }
  // 3. The pulled halo and the boundary rows' walls: the first step is whole.
  if (pair_linked_) {
    complete_sweep_stores();
    timed_halo([&] { halo_.finish(f_); });
    for_each_flagged_run(halo_row, ny, nz,
                         [&](int a, int b, int z) { pair_walls(Parity::swapped, a, b, z); });
  }
  set_parity(Parity::swapped);
  pair_open_ = true;
}

template <class T>
void Level<T>::finish_pair() {
  if (!pair_open_) throw std::logic_error("Level::finish_pair without begin_pair");
  using Move = typename PopulationHalo<T>::Move;
  const Index3 n = f_.interior();
  const int ny = n[1], nz = n[2];
  // The odd updates that waited, the pushed halo, the walls after the odd sweep that waited.
  if (pair_linked_) {
    timed_halo([&] { halo_.begin(Move::push); });
    if (halo_.has_x_self()) halo_.begin_copying_x_by_planes();
  }
  for_each_flagged_run(pair_late_odd_, ny, nz,
                       [&](int a, int b, int z) { pair_rows(true, a, b, z); });
  complete_sweep_stores();
  if (pair_linked_) {
    timed_halo([&] { halo_.send(f_); });
    timed_halo([&] { halo_.finish(f_); });
  }
  for_each_flagged_run(pair_late_walls_, ny, nz,
                       [&](int a, int b, int z) { pair_walls(Parity::canonical, a, b, z); });
  set_parity(Parity::canonical);
  pair_open_ = false;
}

#define WINGLBM_LEVEL_PAIR(T)                                   \
  template void Level<T>::step_pair();                          \
  template bool Level<T>::can_step_pair() const;                \
  template void Level<T>::begin_pair(const std::vector<char>&); \
  template void Level<T>::finish_pair();                        \
  template void Level<T>::pair_rows(bool, int, int, int);       \
  template void Level<T>::pair_walls(Parity, int, int, int);    \
  template void Level<T>::timed_halo(const std::function<void()>&);
WINGLBM_LEVEL_PAIR(double)
WINGLBM_LEVEL_PAIR(float)
#undef WINGLBM_LEVEL_PAIR

}  // namespace winglbm
