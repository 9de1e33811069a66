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
// The line forms relax lines of nodes (kLineBytes) as one SIMD vector, as the push sweep does; the
// even sweep's loads and stores are aligned, the odd sweep's are an unaligned load and store
// at one address per population (the lines of a row do not overlap). Ghost lanes and row
// padding are relaxed too; what they write lands only in slots of ghost or padding nodes.
#pragma once

#include <cstdint>

#include "winglbm/lattice/population_slots.hpp"
#include "winglbm/lbm/row_ends.hpp"
#include "winglbm/lbm/row_lanes.hpp"
#include "winglbm/lbm/row_moments.hpp"
#include "winglbm/lbm/row_tap.hpp"
#include "winglbm/lbm/stream_collide.hpp"

namespace winglbm {

namespace detail {

template <class T>
struct UnalignedLine {
  typedef T type __attribute__((vector_size(kLineBytes), aligned(sizeof(T))));
};

// Where a sweep reads node x's population i (row[load[i] + x]) and writes its g_i
// (row[store[i] + x]), `row` at the row's node x = 0 (node form) or x = -1 (line form).
struct InPlaceSlots {
  std::int64_t load[d3q15::Q], store[d3q15::Q];

  template <class T>
  static InPlaceSlots even(const Field<T>& f) {  // A[i](x) -> A[i'](x)
    InPlaceSlots s;
    for (int i = 0; i < d3q15::Q; ++i) {
      s.load[i] = i * f.stride();
      s.store[i] = d3q15::opposite[i] * f.stride();
    }
    return s;
  }
  template <class T>
  static InPlaceSlots odd(const Field<T>& f) {  // A[i'](x - c_i) -> A[i](x + c_i)
    const PopulationSlots pushed = PopulationSlots::pushed(f);
    InPlaceSlots s;
    for (int i = 0; i < d3q15::Q; ++i) {
      s.load[i] = pushed.at[d3q15::opposite[i]];
      s.store[i] = pushed.at[i];
    }
    return s;
  }
};

// The lines kPrefetchBytes ahead of line p in each of the sweep's 15 streams, for writing
// (lbm/line.hpp). A node loads where some node of its line stores (A[i'](x - c_i) of
// population i is A[k](x + c_k) of k = i'), so the store slots cover every line it reads.
template <class T>
inline void prefetch_streams_ahead(const T* p, const InPlaceSlots& at) {
#pragma GCC unroll 15
  for (int i = 0; i < d3q15::Q; ++i) prefetch_line_ahead(p + at.store[i]);
}

// No values handed to the lines of a row (relax_in_place_row_lines' default).
struct NoLinePatch {
  template <class V>
  void operator()(int, V*) const {}
};

// Where a part of a row before lines it leaves (RowBlock::hole) asks for the lines after them
// instead: line j >= from prefetches `by` values further on (relax_in_place_row_lines' default:
// never), so that the part after the hole finds its first lines on the way and the hole's lines
// are not fetched.
struct PrefetchJump {
  int from = INT32_MAX;
  std::int64_t by = 0;
};

// The handed values of a row's end nodes (lbm/row_ends.hpp), put in their lanes of the lines
// just loaded: x = 0 is lane 1 of line 0, x = nx - 1 lane nx % lanes of line nx / lanes (a
// row's lines start at its ghost node x = -1). A vector select per population: the other lanes
// keep the loaded bits.
template <class T>
struct RowEndLanes {
  using V = typename Line<T>::type;
  using I = typename Line<T>::index;
  static constexpr int lanes = kLineBytes / sizeof(T);
  I lo_mask, hi_mask;
  int hi_line;
  const T* lo = nullptr;  // the row's handed values, or nullptr
  const T* hi = nullptr;

  static RowEndLanes for_row_length(int nx) {
    RowEndLanes e;
    for (int l = 0; l < lanes; ++l) {
      e.lo_mask[l] = l == 1 ? -1 : 0;
      e.hi_mask[l] = l == nx % lanes ? -1 : 0;
    }
    e.hi_line = nx / lanes;
    return e;
  }
  void operator()(int j, V* f) const {
    if (j == 0 && lo) take(lo_mask, lo, f);
    if (j == hi_line && hi) take(hi_mask, hi, f);
  }
  static void take(const I& mask, const T* v, V* f) {
#pragma GCC unroll 15
    for (int i = 0; i < d3q15::Q; ++i) {
      V b;
      for (int l = 0; l < lanes; ++l) b[l] = v[i];
      f[i] = mask ? b : f[i];
    }
  }
};

// One row of lines; the loads and stores are aligned in the even sweep and not in
// the odd one (the processor's unaligned access costs nothing on aligned addresses).
// `patch(j, f)` sees line j's loaded values before they are relaxed.
template <class T, class Collision, class Patch = NoLinePatch>
inline void relax_in_place_row_lines(T* row, const InPlaceSlots& at, int lines,
                                     const Collision& collision, const Patch& patch = {},
                                     PrefetchJump jump = {}) {
  using namespace d3q15;
  using U = typename UnalignedLine<T>::type;
  using V = typename Line<T>::type;
  constexpr int lanes = kLineBytes / sizeof(T);
  for (int j = 0; j < lines; ++j) {
    T* p = row + std::int64_t(j) * lanes;
    V f[Q];
    prefetch_streams_ahead(p + (j >= jump.from ? jump.by : 0), at);
#pragma GCC unroll 15
    for (int i = 0; i < Q; ++i) f[i] = *reinterpret_cast<const U*>(p + at.load[i]);
    patch(j, f);
    collision.apply(f);
#pragma GCC unroll 15
    for (int i = 0; i < Q; ++i) *reinterpret_cast<U*>(p + at.store[i]) = f[i];
  }
}

// A row of lines as relax_in_place_row_lines does, bitwise, with each node's mass and |u|^2
// before relaxing (lane_moments) at mass[j lanes + l], u2[j lanes + l] for lane l of line j.
template <class T, class Collision, class Patch = NoLinePatch>
inline void relax_in_place_row_lines_moments(T* row, const InPlaceSlots& at, int lines,
                                             const Collision& collision, double* mass, double* u2,
                                             const Patch& patch = {}, PrefetchJump jump = {}) {
  using namespace d3q15;
  using U = typename UnalignedLine<T>::type;
  using V = typename Line<T>::type;
  constexpr int lanes = kLineBytes / sizeof(T);  // 4, 8 or 16 nodes
  for (int j = 0; j < lines; ++j) {
    T* p = row + std::int64_t(j) * lanes;
    V f[Q];
    prefetch_streams_ahead(p + (j >= jump.from ? jump.by : 0), at);
#pragma GCC unroll 15
    for (int i = 0; i < Q; ++i) f[i] = *reinterpret_cast<const U*>(p + at.load[i]);
    patch(j, f);
    double* m = mass + std::int64_t(j) * lanes;
    double* s = u2 + std::int64_t(j) * lanes;
    if constexpr (lanes == 8) {
      RowLanes fi[Q];
#pragma GCC unroll 15
      for (int i = 0; i < Q; ++i) fi[i] = __builtin_convertvector(f[i], RowLanes);
      lane_moments(fi, m, s);
    } else if constexpr (lanes == 16) {  // float, AVX-512: two groups of eight
      RowLanes lo[Q], hi[Q];
#pragma GCC unroll 15
      for (int i = 0; i < Q; ++i) {
        lo[i] = __builtin_convertvector(__builtin_shufflevector(f[i], f[i], 0, 1, 2, 3, 4, 5, 6, 7),
                                        RowLanes);
        hi[i] = __builtin_convertvector(
            __builtin_shufflevector(f[i], f[i], 8, 9, 10, 11, 12, 13, 14, 15), RowLanes);
      }
      lane_moments(lo, m, s);
      lane_moments(hi, m + 8, s + 8);
    } else {  // double on 32-byte lines: four nodes in a group of eight padded with zeros
      static_assert(lanes == 4, "lines of 4, 8 or 16 nodes");
      const V zero{};
      RowLanes fi[Q];
#pragma GCC unroll 15
      for (int i = 0; i < Q; ++i)
        fi[i] = __builtin_shufflevector(f[i], zero, 0, 1, 2, 3, 4, 5, 6, 7);
      double m8[8], s8[8];
      lane_moments(fi, m8, s8);
      for (int l = 0; l < 4; ++l) {
        m[l] = m8[l];
        s[l] = s8[l];
      }
    }
    collision.apply(f);
#pragma GCC unroll 15
    for (int i = 0; i < Q; ++i) *reinterpret_cast<U*>(p + at.store[i]) = f[i];
  }
}

// Lines [j0, j1) of a row as relax_in_place_row_lines does, bitwise, with each line's
// f^eq - f (before relaxing) in tap[j Q + i] (lbm/row_tap.hpp) and, with `kept`, its loaded
// populations in kept[j Q + i].
template <class T, class Collision, class Patch = NoLinePatch>
inline void relax_in_place_row_lines_tapped(T* row, const InPlaceSlots& at, int j0, int j1,
                                            const Collision& collision,
                                            typename Line<T>::type* __restrict tap,
                                            typename Line<T>::type* __restrict kept,
                                            const Patch& patch = {}) {
  using namespace d3q15;
  using U = typename UnalignedLine<T>::type;
  using V = typename Line<T>::type;
  constexpr int lanes = kLineBytes / sizeof(T);
  for (int j = j0; j < j1; ++j) {
    T* p = row + std::int64_t(j) * lanes;
    V f[Q];
    prefetch_streams_ahead(p, at);
#pragma GCC unroll 15
    for (int i = 0; i < Q; ++i) f[i] = *reinterpret_cast<const U*>(p + at.load[i]);
    patch(j, f);
    if (kept)
#pragma GCC unroll 15
      for (int i = 0; i < Q; ++i) kept[std::int64_t(j) * Q + i] = f[i];
    collision.apply(f, tap + std::int64_t(j) * Q);
#pragma GCC unroll 15
    for (int i = 0; i < Q; ++i) *reinterpret_cast<U*>(p + at.store[i]) = f[i];
  }
}

// The node-by-node form: the reference of the line form, and the fallback.
template <class T, class Collision>
inline void relax_in_place_row(T* row, const InPlaceSlots& at, int n, const Collision& collision) {
  using namespace d3q15;
  for (int x = 0; x < n; ++x) {
    T f[Q];
#pragma GCC unroll 15
    for (int i = 0; i < Q; ++i) f[i] = row[at.load[i] + x];
    collision.apply(f);
#pragma GCC unroll 15
    for (int i = 0; i < Q; ++i) row[at.store[i] + x] = f[i];
  }
}

// The node form with every node's f^eq - f in the tap's buffer (RowTap::at) and, with
// `kept`, its loaded populations in kept (likewise).
template <class T, class Collision>
inline void relax_in_place_row_tapped(T* row, const InPlaceSlots& at, int n,
                                      const Collision& collision, RowTap<T>& tap,
                                      typename Line<T>::type* kept) {
  using namespace d3q15;
  constexpr int lanes = RowTap<T>::lanes;
  for (int x = 0; x < n; ++x) {
    T f[Q], d[Q];
    for (int i = 0; i < Q; ++i) f[i] = row[at.load[i] + x];
    if (kept)
      for (int i = 0; i < Q; ++i) kept[RowTap<T>::at(x, i)][(x + 1) % lanes] = f[i];
    collision.apply(f, d);
    for (int i = 0; i < Q; ++i) {
      row[at.store[i] + x] = f[i];
      tap.row_buffer()[RowTap<T>::at(x, i)][(x + 1) % lanes] = d[i];
    }
  }
}

// The sweep over the rows of `rows`, after_plane(z) after each of its planes; with a tap
// (and an operator that has one), the tapped lines' f^eq - f (and a keeping row's loaded
// populations) handed to tap->done row by row.
// With `moments` (lbm/row_moments.hpp), every row's nodes' mass and |u|^2 before relaxing
// handed to moments->done row by row. With `ends` (lbm/row_ends.hpp), the handed end nodes'
// values relaxed (tapped, their moments taken) instead of those in their slots: the line forms
// put them in their lanes as they load a line; a row whose moments are read from memory (a
// tapped row's) or that is relaxed node by node has them stored in their slots first.
template <class T, class Collision, class PlaneHook, class RowHook>
void relax_in_place(Field<T>& f, const InPlaceSlots& at, const Collision& collision_params,
                    const RowBlock& rows, SweepKernel kernel, PlaneHook&& after_plane,
                    RowHook&& before_row, RowTap<T>* tap = nullptr, RowMoments* moments = nullptr,
                    const RowEnds<T>* ends = nullptr) {
  // A local copy: its parameters then cannot alias the stores and stay in registers.
  const Collision collision = collision_params;
  const Index3 n = f.interior();
  constexpr int lanes = kLineBytes / sizeof(T);
  const bool lines = kernel == SweepKernel::lines && f.sy() % lanes == 0 && f.stride() % lanes == 0;
  const int row_lines = int(f.sy() / lanes);
  RowEndLanes<T> end_lanes = RowEndLanes<T>::for_row_length(n[0]);
  // The hole's whole lines [hole_lo, hole_hi) (line j holds nodes j lanes - 1 to j lanes +
  // lanes - 2), and its nodes [hole.lo[0], hole.hi[0]) in the node form.
  const Box& hole = rows.hole;
  const int hole_lo = (hole.lo[0] + lanes) / lanes, hole_hi = (hole.hi[0] + 1) / lanes;
  const bool line_hole = !hole.empty() && hole_hi > hole_lo;
  if (moments) {
    moments->mass.resize(std::size_t(row_lines) * lanes + 1);
    moments->u2.resize(std::size_t(row_lines) * lanes + 1);
  }
  for (int z = rows.z_lo; z < rows.z_hi; ++z) {
    for (int y = rows.y_lo; y < rows.y_hi; ++y) {
      before_row(y, z);  // a node's slots are its own until its row is relaxed
      if (ends) {
        end_lanes.lo = ends->at(0, y, z);
        end_lanes.hi = ends->at(1, y, z);
        // The next row's handed values, asked for a row ahead: else each row waits for its
        // own from memory (docs/design/refinement.md).
        if (y + 1 < rows.y_hi)
          for (int side = 0; side < 2; ++side)
            if (const T* v = ends->at(side, y + 1, z))
              for (std::size_t b = 0; b < RowEnds<T>::stride * sizeof(T); b += 64)
                __builtin_prefetch(reinterpret_cast<const char*>(v) + b, 0, 3);
      }
      const bool handed = end_lanes.lo || end_lanes.hi;
      auto store_ends = [&] {  // for a row not relaxed by lines, or its moments from memory
        if (!handed) return;
        ends->store_rows(f, at.load, y, y + 1, z, z + 1);
        end_lanes.lo = end_lanes.hi = nullptr;
      };
      // The moments of a row not relaxed by plain lines, from memory before it is.
      auto moments_from_memory = [&] {
        if (!moments) return;
        const T* node0 = f.component(0) + f.index(0, y, z);
        const T* p[d3q15::Q];
        for (int i = 0; i < d3q15::Q; ++i) p[i] = node0 + at.load[i];
        row_moments(p, n[0], moments->mass.data() + 1, moments->u2.data() + 1);
      };
      auto hand_moments = [&] {
        if (moments) moments->done(y, z, moments->mass.data() + 1, moments->u2.data() + 1);
      };
      if constexpr (Collision::taps_non_equilibrium) {
        int head = 0, tail = row_lines;
        if (tap && tap->lines_of(y, z, row_lines, head, tail)) {
          if (moments || !lines) store_ends();
          moments_from_memory();
          typename Line<T>::type* kept = tap->kept_of(y, z);
          if (lines) {
            T* row = f.component(0) + f.index(-1, y, z);
            using V = typename Line<T>::type;
            const auto middle = [&](int j, V* v) { end_lanes(j + head, v); };
            relax_in_place_row_lines_tapped(row, at, 0, head, collision, tap->row_buffer(), kept,
                                            end_lanes);
            relax_in_place_row_lines(row + std::int64_t(head) * lanes, at, tail - head, collision,
                                     middle);
            relax_in_place_row_lines_tapped(row, at, tail, row_lines, collision, tap->row_buffer(),
                                            kept, end_lanes);
          } else {
            relax_in_place_row_tapped(f.component(0) + f.index(0, y, z), at, n[0], collision, *tap,
                                      kept);
          }
          tap->done(y, z, tap->row_buffer(), kept);
          hand_moments();
          continue;
        }
      }
      const bool in_hole =
          !hole.empty() && y >= hole.lo[1] && y < hole.hi[1] && z >= hole.lo[2] && z < hole.hi[2];
      // Lines [j0, j1) of the row, with each node's moments where asked.
      auto relax_lines = [&](int j0, int j1, PrefetchJump jump) {
        T* row = f.component(0) + f.index(-1, y, z) + std::int64_t(j0) * lanes;
        using V = typename Line<T>::type;
        const auto shifted = [&](int j, V* v) { end_lanes(j + j0, v); };
        if (moments) {
          double* mass = moments->mass.data() + std::int64_t(j0) * lanes;
          double* u2 = moments->u2.data() + std::int64_t(j0) * lanes;
          if (handed)
            relax_in_place_row_lines_moments(row, at, j1 - j0, collision, mass, u2, shifted, jump);
          else
            relax_in_place_row_lines_moments(row, at, j1 - j0, collision, mass, u2, NoLinePatch{},
                                             jump);
        } else if (handed) {
          relax_in_place_row_lines(row, at, j1 - j0, collision, shifted, jump);
        } else {
          relax_in_place_row_lines(row, at, j1 - j0, collision, NoLinePatch{}, jump);
        }
      };
      if (lines && in_hole && line_hole) {
        // the lines before the hole ask for those after it (kPrefetchBytes ahead)
        constexpr int ahead = kPrefetchBytes / kLineBytes;
        relax_lines(0, hole_lo, {hole_lo - ahead, std::int64_t(hole_hi - hole_lo) * lanes});
        relax_lines(hole_hi, row_lines, {});
        // The left nodes hand zero moments: they lie under a finer level, where the energy
        // weighs nothing and the health check looks at none (row_energy.hpp, row_health.hpp).
        if (moments)
          for (int k = hole_lo * lanes; k < hole_hi * lanes; ++k)
            moments->mass[std::size_t(k)] = moments->u2[std::size_t(k)] = 0;
      } else if (lines) {
        relax_lines(0, row_lines, {});
      } else {
        store_ends();
        moments_from_memory();
        T* row = f.component(0) + f.index(0, y, z);
        if (in_hole) {
          if (moments)
            for (int x = hole.lo[0]; x < hole.hi[0]; ++x)
              moments->mass[std::size_t(x) + 1] = moments->u2[std::size_t(x) + 1] = 0;
          relax_in_place_row(row, at, hole.lo[0], collision);
          relax_in_place_row(row + hole.hi[0], at, n[0] - hole.hi[0], collision);
        } else {
          relax_in_place_row(row, at, n[0], collision);
        }
      }
      hand_moments();
    }
    after_plane(z);
  }
}

}  // namespace detail

// The even sweep: canonical -> swapped. `after_plane(z)` and `before_row(y, z)` as in
// stream_collide.
// `tap`: lbm/row_tap.hpp (ignored by an operator without one); `moments`: lbm/row_moments.hpp;
// `ends`: lbm/row_ends.hpp.
template <class T, class Collision, class PlaneHook = NoPlaneHook, class RowHook = NoRowHook>
void collide_swap(Field<T>& f, const Collision& collision, SweepKernel kernel = SweepKernel::lines,
                  PlaneHook&& after_plane = {}, RowHook&& before_row = {}, RowTap<T>* tap = nullptr,
                  RowMoments* moments = nullptr, const RowEnds<T>* ends = nullptr) {
  detail::relax_in_place(f, detail::InPlaceSlots::even(f), collision, RowBlock::all(f), kernel,
                         after_plane, before_row, tap, moments, ends);
}

// The odd sweep: swapped -> canonical, with the ghost slots it reads already filled.
template <class T, class Collision, class PlaneHook = NoPlaneHook, class RowHook = NoRowHook>
void stream_collide_in_place(Field<T>& f, const Collision& collision,
                             SweepKernel kernel = SweepKernel::lines, PlaneHook&& after_plane = {},
                             RowHook&& before_row = {}, RowMoments* moments = nullptr,
                             const RowEnds<T>* ends = nullptr) {
  detail::relax_in_place(f, detail::InPlaceSlots::odd(f), collision, RowBlock::all(f), kernel,
                         after_plane, before_row, static_cast<RowTap<T>*>(nullptr), moments, ends);
}

// The same sweeps over the rows of `rows` only (RowBlock, stream_collide.hpp).
template <class T, class Collision, class RowHook = NoRowHook>
void collide_swap_rows(Field<T>& f, const Collision& collision, const RowBlock& rows,
                       SweepKernel kernel = SweepKernel::lines, RowHook&& before_row = {},
                       RowTap<T>* tap = nullptr, RowMoments* moments = nullptr,
                       const RowEnds<T>* ends = nullptr) {
  detail::relax_in_place(f, detail::InPlaceSlots::even(f), collision, rows, kernel, NoPlaneHook{},
                         before_row, tap, moments, ends);
}
template <class T, class Collision, class RowHook = NoRowHook>
void stream_collide_in_place_rows(Field<T>& f, const Collision& collision, const RowBlock& rows,
                                  SweepKernel kernel = SweepKernel::lines,
                                  RowHook&& before_row = {}, RowMoments* moments = nullptr,
                                  const RowEnds<T>* ends = nullptr) {
  detail::relax_in_place(f, detail::InPlaceSlots::odd(f), collision, rows, kernel, NoPlaneHook{},
                         before_row, static_cast<RowTap<T>*>(nullptr), moments, ends);
}

}  // namespace winglbm
