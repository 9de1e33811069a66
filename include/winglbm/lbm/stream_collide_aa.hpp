// In-place streaming with one population array: the AA pattern (Bailey et al. 2009; waLBerla
// and lbmpy call it in-place AA). Two sweeps alternate, each relaxing every owned node once
// with the same arithmetic as the fused push sweep (stream_collide.hpp); only where the values
// are stored differs. A[i](x) is the storage slot of population i at node x, i' = opposite[i].
//
// - Even sweep, from the canonical state (f_i(x) in A[i](x)): every node reads its own slots,
//   relaxes, and writes the post-collision g_i to A[i'](x). Afterwards the state is swapped:
//   the post-streaming f_i(y) lies in A[i'](y - c_i). Nothing has left the box: the slots of
//   ghost nodes that the next sweep reads are filled by the pull halo, the walls or the grid
//   interface.
// - Odd sweep, from the swapped state: node x reads f_i(x) from A[i'](x - c_i), relaxes, and
//   writes g_i to A[i](x + c_i), the canonical f_i(x + c_i). Node x reads and writes the same
//   15 slots, which belong to no other node, so the sweep is race-free in place; populations
//   that leave the box land in the ghost layer exactly as the push sweep leaves them.
//
// The line forms relax 64-byte lines of nodes as one SIMD vector, as the push sweep does; the
// even sweep's loads and stores are aligned, the odd sweep's are an unaligned load and store
// at one address per population (the lines of a row do not overlap). Ghost lanes and row
// padding are relaxed too; what they write lands only in slots of ghost or padding nodes.
#pragma once

#include <cstdint>

#include "winglbm/lattice/population_slots.hpp"
#include "winglbm/lbm/stream_collide.hpp"

namespace winglbm {

namespace detail {

template <class T>
struct UnalignedLine {
  typedef T type __attribute__((vector_size(64), aligned(sizeof(T))));
};

// `row` points at the row's ghost node x = -1 (the start of a 64-byte line).
template <class T, class Collision>
inline void collide_swap_row_lines(T* __restrict row, std::int64_t stride, int lines,
                                   const Collision& collision) {
  using namespace d3q15;
  using V = typename Line<T>::type;
  constexpr int lanes = 64 / sizeof(T);
  for (int j = 0; j < lines; ++j) {
    T* at = row + std::int64_t(j) * lanes;
    V f[Q];
#pragma GCC unroll 15
    for (int i = 0; i < Q; ++i) f[i] = *reinterpret_cast<const V*>(at + i * stride);
    collision.apply(f);
#pragma GCC unroll 15
    for (int i = 0; i < Q; ++i) *reinterpret_cast<V*>(at + opposite[i] * stride) = f[i];
  }
}

// The node-by-node form: the reference of the line form, and the fallback.
template <class T, class Collision>
inline void collide_swap_row(T* __restrict row, std::int64_t stride, int n,
                             const Collision& collision) {
  using namespace d3q15;
#pragma omp simd
  for (int x = 0; x < n; ++x) {
    T f[Q];
#pragma GCC unroll 15
    for (int i = 0; i < Q; ++i) f[i] = row[i * stride + x];
    collision.apply(f);
#pragma GCC unroll 15
    for (int i = 0; i < Q; ++i) row[opposite[i] * stride + x] = f[i];
  }
}

// `at[i]` = slot A[i] at offset +shift_i: where g_i goes and where f_{i'} comes from.
template <class T, class Collision>
inline void stream_collide_in_place_row_lines(T* row, const std::int64_t (&at)[d3q15::Q], int lines,
                                              const Collision& collision) {
  using namespace d3q15;
  using U = typename UnalignedLine<T>::type;
  using V = typename Line<T>::type;
  constexpr int lanes = 64 / sizeof(T);
  for (int j = 0; j < lines; ++j) {
    T* p = row + std::int64_t(j) * lanes;
    V f[Q];
#pragma GCC unroll 15
    for (int i = 0; i < Q; ++i) f[i] = *reinterpret_cast<const U*>(p + at[opposite[i]]);
    collision.apply(f);
#pragma GCC unroll 15
    for (int i = 0; i < Q; ++i) *reinterpret_cast<U*>(p + at[i]) = f[i];
  }
}

template <class T, class Collision>
inline void stream_collide_in_place_row(T* row, const std::int64_t (&at)[d3q15::Q], int n,
                                        const Collision& collision) {
  using namespace d3q15;
  for (int x = 0; x < n; ++x) {
    T f[Q];
#pragma GCC unroll 15
    for (int i = 0; i < Q; ++i) f[i] = row[at[opposite[i]] + x];
    collision.apply(f);
#pragma GCC unroll 15
    for (int i = 0; i < Q; ++i) row[at[i] + x] = f[i];
  }
}

template <class T>
bool whole_lines(const Field<T>& f) {
  constexpr int lanes = 64 / sizeof(T);
  return f.sy() % lanes == 0 && f.stride() % lanes == 0;
}

}  // namespace detail

// The even sweep: canonical -> swapped. `after_plane(z)` as in stream_collide.
template <class T, class Collision, class PlaneHook = NoPlaneHook>
void collide_swap(Field<T>& f, const Collision& collision_params,
                  SweepKernel kernel = SweepKernel::lines, PlaneHook&& after_plane = {}) {
  const Collision collision = collision_params;
  const Index3 n = f.interior();
  const bool lines = kernel == SweepKernel::lines && detail::whole_lines(f);
  constexpr int lanes = 64 / sizeof(T);
  for (int z = 0; z < n[2]; ++z) {
    for (int y = 0; y < n[1]; ++y) {
      if (lines)
        detail::collide_swap_row_lines(f.component(0) + f.index(-1, y, z), f.stride(),
                                       int(f.sy() / lanes), collision);
      else
        detail::collide_swap_row(f.component(0) + f.index(0, y, z), f.stride(), n[0], collision);
    }
    after_plane(z);
  }
}

// The odd sweep: swapped -> canonical, with the ghost slots it reads already filled.
template <class T, class Collision, class PlaneHook = NoPlaneHook>
void stream_collide_in_place(Field<T>& f, const Collision& collision_params,
                             SweepKernel kernel = SweepKernel::lines,
                             PlaneHook&& after_plane = {}) {
  const Collision collision = collision_params;
  const Index3 n = f.interior();
  const bool lines = kernel == SweepKernel::lines && detail::whole_lines(f);
  constexpr int lanes = 64 / sizeof(T);
  const PopulationSlots pushed = PopulationSlots::pushed(f);
  for (int z = 0; z < n[2]; ++z) {
    for (int y = 0; y < n[1]; ++y) {
      if (lines)
        detail::stream_collide_in_place_row_lines(f.component(0) + f.index(-1, y, z), pushed.at,
                                                  int(f.sy() / lanes), collision);
      else
        detail::stream_collide_in_place_row(f.component(0) + f.index(0, y, z), pushed.at, n[0],
                                            collision);
    }
    after_plane(z);
  }
}

}  // namespace winglbm
