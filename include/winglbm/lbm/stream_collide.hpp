// The fused collide-and-stream sweep, eq. (A.8): every owned node is read once, relaxed by
// the collision operator, and each population is pushed to its neighbour x + c_i in the
// destination field. Populations that leave the box land in the destination's ghost layer,
// where the halo exchange (parallel/population_halo.hpp) and the walls pick them up.
// The kernel knows nothing of ranks, boundaries or forces.
//
// Contract: afterwards every slot of `dst` that an owned node streams into holds its value
// (owned nodes and ghost nodes alike). Every other slot (an owned node's population whose
// source is a ghost node, ghost slots no owned node streams into, row padding) is left
// undefined, and is filled by the halo exchange, the walls or the grid interface.
//
// The production sweep works on whole lines of one vector register (kLineBytes): it relaxes a
// line of nodes at a time as one SIMD vector and writes each population's destination line with a
// non-temporal store where that is faster (AVX-512: the destination is never read into the cache
// first, a third less memory traffic; store_line and docs/design/kernel.md). Populations that move
// along x land one lane to the side; a lane shift across two consecutive vectors re-aligns them to
// the destination lines.
#pragma once

#include <cstdint>

#if defined(__AVX512F__) || defined(__AVX__) || defined(__SSE2__)
#include <immintrin.h>
#endif

#include "winglbm/common/inline.hpp"
#include "winglbm/grid/field.hpp"
#include "winglbm/lattice/d3q15.hpp"
#include "winglbm/lbm/line.hpp"
#include "winglbm/lbm/row_tap.hpp"

namespace winglbm {

namespace detail {

// Stores one line of the push sweep: non-temporal (the line is not read into the cache first)
// with AVX-512, ordinary otherwise. Measured 2026-12-17 (docs/design/kernel.md): on the AVX-512
// hosts the non-temporal stores saved a third of the traffic; on an AVX2 Zen 2 they halved the
// push sweep (15 destination streams at once against the few write-combining buffers there:
// 23.7 against 45.0 MLUPS double on one core), so there it stores ordinarily.
template <class T>
inline void store_line(T* p, const typename Line<T>::type& v) {
#if defined(__AVX512F__)
  if constexpr (sizeof(T) == 8)
    _mm512_stream_pd(reinterpret_cast<double*>(p), reinterpret_cast<const __m512d&>(v));
  else
    _mm512_stream_ps(reinterpret_cast<float*>(p), reinterpret_cast<const __m512&>(v));
#else
  // A plain vector store. (Not an __m256 read through a pointer to `v`: with 64-byte lines
  // GCC 12.2 for Zen 2 stored wrong values that way, test_lbm_stream_collide_aa caught it.)
  *reinterpret_cast<typename Line<T>::type*>(p) = v;
#endif
}

inline void store_fence() {
#if defined(__SSE2__) || defined(__AVX__) || defined(__AVX512F__)
  _mm_sfence();  // non-temporal stores are weakly ordered: complete them before the halo
#endif
}

template <class T, int shift>
inline typename Line<T>::index lane_shift_mask() {
  // shift = +1: [prev[last], cur[0 .. last-1]]; shift = -1: [prev[1 .. last], cur[0]]
  constexpr int lanes = kLineBytes / sizeof(T);
  typename Line<T>::index m{};
  for (int k = 0; k < lanes; ++k) m[k] = shift > 0 ? lanes - 1 + k : 1 + k;
  return m;
}

// Lines [j0, j1) of one row: `in` and `out` point at the row's ghost node x = -1, which
// starts a line (grid/field.hpp pads rows to whole lines); `row_shift[i]` is the y/z part of
// c_i's offset; `prev` carries the last line's populations from one range to the next (zero
// before line 0). Tapped (lbm/row_tap.hpp): each line's f^eq - f also in tap[j Q + i] and,
// with `kept`, its loaded populations in kept[j Q + i], the populations bitwise the same.
template <bool tapped, class T, class Collision>
WINGLBM_INLINE void stream_collide_lines(const T* __restrict in, T* __restrict out,
                                         std::int64_t stride,
                                         const std::int64_t (&row_shift)[d3q15::Q], int j0, int j1,
                                         const Collision& collision,
                                         typename Line<T>::type (&prev)[d3q15::Q],
                                         typename Line<T>::type* tap = nullptr,
                                         typename Line<T>::type* kept = nullptr) {
  using namespace d3q15;
  using V = typename Line<T>::type;
  constexpr int lanes = kLineBytes / sizeof(T);
  const auto right = lane_shift_mask<T, +1>();
  const auto left = lane_shift_mask<T, -1>();
  for (int j = j0; j < j1; ++j) {
    const std::int64_t at = std::int64_t(j) * lanes;
    V f[Q];
    // The lines this sweep reads next, for reading (its stores are the processor's kind,
    // store_line: a prefetch for writing would fetch lines a streaming store need not).
#pragma GCC unroll 15
    for (int i = 0; i < Q; ++i)
      __builtin_prefetch(reinterpret_cast<const char*>(in + i * stride + at) + kPrefetchBytes, 0,
                         3);
#pragma GCC unroll 15
    for (int i = 0; i < Q; ++i) f[i] = *reinterpret_cast<const V*>(in + i * stride + at);
    if constexpr (tapped) {
      if (kept)
#pragma GCC unroll 15
        for (int i = 0; i < Q; ++i) kept[std::int64_t(j) * Q + i] = f[i];
      collision.apply(f, tap + std::int64_t(j) * Q);
    } else {
      collision.apply(f);
    }
#pragma GCC unroll 15
    for (int i = 0; i < Q; ++i) {
      T* dst = out + i * stride + row_shift[i];
      if (cx[i] == 0) {
        store_line<T>(dst + at, f[i]);
      } else if (cx[i] > 0) {
        store_line<T>(dst + at, __builtin_shuffle(prev[i], f[i], right));
      } else if (j > 0) {
        store_line<T>(dst + at - lanes, __builtin_shuffle(prev[i], f[i], left));
      }
      prev[i] = f[i];
    }
  }
}

// The last line of the populations moving to -x, after a row's last line `prev`: its final
// lane lies beyond the row.
template <class T>
WINGLBM_INLINE void store_last_left_lines(T* __restrict out, std::int64_t stride,
                                          const std::int64_t (&row_shift)[d3q15::Q], int lines,
                                          const typename Line<T>::type (&prev)[d3q15::Q]) {
  using namespace d3q15;
  using V = typename Line<T>::type;
  constexpr int lanes = kLineBytes / sizeof(T);
  const auto left = lane_shift_mask<T, -1>();
#pragma GCC unroll 15
  for (int i = 0; i < Q; ++i)
    if (cx[i] < 0)
      store_line<T>(out + i * stride + row_shift[i] + std::int64_t(lines - 1) * lanes,
                    __builtin_shuffle(prev[i], V{}, left));
}

// One row, untapped.
template <class T, class Collision>
inline void stream_collide_row_lines(const T* __restrict in, T* __restrict out, std::int64_t stride,
                                     const std::int64_t (&row_shift)[d3q15::Q], int lines,
                                     const Collision& collision) {
  typename Line<T>::type prev[d3q15::Q] = {};
  stream_collide_lines<false>(in, out, stride, row_shift, 0, lines, collision, prev);
  store_last_left_lines(out, stride, row_shift, lines, prev);
}

// The same row tapped on lines [0, head) and [tail, lines) (head <= tail).
template <class T, class Collision>
inline void stream_collide_row_lines_tapped(const T* __restrict in, T* __restrict out,
                                            std::int64_t stride,
                                            const std::int64_t (&row_shift)[d3q15::Q], int lines,
                                            const Collision& collision, int head, int tail,
                                            typename Line<T>::type* tap,
                                            typename Line<T>::type* kept) {
  typename Line<T>::type prev[d3q15::Q] = {};
  stream_collide_lines<true>(in, out, stride, row_shift, 0, head, collision, prev, tap, kept);
  stream_collide_lines<false>(in, out, stride, row_shift, head, tail, collision, prev);
  stream_collide_lines<true>(in, out, stride, row_shift, tail, lines, collision, prev, tap, kept);
  store_last_left_lines(out, stride, row_shift, lines, prev);
}

// The plain node-by-node form of the same sweep: the reference the line kernel is tested
// against, and the fallback for fields whose rows are not whole lines.
template <class T, class Collision>
inline void stream_collide_row(const T* __restrict in, T* __restrict out, std::int64_t stride,
                               const std::int64_t (&shift)[d3q15::Q], int n,
                               const Collision& collision) {
  using namespace d3q15;
#pragma omp simd
  for (int x = 0; x < n; ++x) {
    T f[Q];
#pragma GCC unroll 15
    for (int i = 0; i < Q; ++i) f[i] = in[i * stride + x];
    collision.apply(f);
#pragma GCC unroll 15
    for (int i = 0; i < Q; ++i) out[i * stride + x + shift[i]] = f[i];
  }
}

// The same with every node's f^eq - f in the tap's buffer (lbm/row_tap.hpp, RowTap::at) and,
// with `kept`, its loaded populations in kept (likewise).
template <class T, class Collision>
inline void stream_collide_row_tapped(const T* __restrict in, T* __restrict out,
                                      std::int64_t stride, const std::int64_t (&shift)[d3q15::Q],
                                      int n, const Collision& collision, RowTap<T>& tap,
                                      typename Line<T>::type* kept) {
  using namespace d3q15;
  for (int x = 0; x < n; ++x) {
    T f[Q], d[Q];
    for (int i = 0; i < Q; ++i) f[i] = in[i * stride + x];
    if (kept)
      for (int i = 0; i < Q; ++i) kept[RowTap<T>::at(x, i)][(x + 1) % RowTap<T>::lanes] = f[i];
    collision.apply(f, d);
    for (int i = 0; i < Q; ++i) {
      out[i * stride + x + shift[i]] = f[i];
      tap.row_buffer()[RowTap<T>::at(x, i)][(x + 1) % RowTap<T>::lanes] = d[i];
    }
  }
}

}  // namespace detail

enum class SweepKernel { lines, nodes };

// A block of owned rows: rows y in [y_lo, y_hi) of planes z in [z_lo, z_hi). Every node's
// update is independent of the others', so any set of blocks that tiles the box, swept in any
// order, gives the full sweep's result bitwise (Level::step sweeps the rows that feed the halo
// first and the rest while the messages fly).
struct RowBlock {
  int y_lo, y_hi, z_lo, z_hi;
  // Nodes the in-place sweeps leave as they are (Level::leave_unswept): local nodes of `hole`,
  // in the lines form the whole lines among them. The push sweeps relax every node.
  Box hole{};

  template <class T>
  static RowBlock all(const Field<T>& f) {
    return {0, f.interior()[1], 0, f.interior()[2]};
  }
};

// No work between planes (the default of stream_collide's after_plane).
struct NoPlaneHook {
  void operator()(int) const {}
};
// No work before a row (the default of the sweeps' before_row).
struct NoRowHook {
  void operator()(int, int) const {}
};

// Completes the line kernel's non-temporal stores: call it after the sweeps of a step and
// before anything else (the halo, another rank) reads what they wrote.
inline void complete_sweep_stores() { detail::store_fence(); }

namespace detail {

// The sweep over the rows of `rows`, after_plane(z) after each of its planes and before_row(y, z)
// before each row, no fence.
template <class T, class Collision, class PlaneHook, class RowHook>
void stream_collide_block(const Field<T>& src, Field<T>& dst, const Collision& collision_params,
                          const RowBlock& rows, SweepKernel kernel, PlaneHook&& after_plane,
                          RowHook&& before_row, RowTap<T>* tap) {
  using namespace d3q15;
  // A local copy: its parameters then cannot alias the stores and stay in registers.
  const Collision collision = collision_params;
  const Index3 n = src.interior();
  const std::int64_t stride = src.stride();
  constexpr int lanes = kLineBytes / sizeof(T);
  const bool whole_lines = src.sy() % lanes == 0 && src.stride() % lanes == 0;
  std::int64_t shift[Q], row_shift[Q];
  for (int i = 0; i < Q; ++i) {
    row_shift[i] = cy[i] * src.sy() + cz[i] * src.sz();
    shift[i] = cx[i] + row_shift[i];
  }
  const int row_lines = int(src.sy() / lanes);
  for (int z = rows.z_lo; z < rows.z_hi; ++z) {
    for (int y = rows.y_lo; y < rows.y_hi; ++y) {
      before_row(y, z);
      if constexpr (Collision::taps_non_equilibrium) {
        int head = 0, tail = row_lines;
        if (tap && tap->lines_of(y, z, row_lines, head, tail)) {
          typename Line<T>::type* kept = tap->kept_of(y, z);
          if (kernel == SweepKernel::lines && whole_lines) {
            const std::int64_t row = src.index(-1, y, z);
            stream_collide_row_lines_tapped(src.component(0) + row, dst.component(0) + row, stride,
                                            row_shift, row_lines, collision, head, tail,
                                            tap->row_buffer(), kept);
          } else {
            const std::int64_t row = src.index(0, y, z);
            stream_collide_row_tapped(src.component(0) + row, dst.component(0) + row, stride, shift,
                                      n[0], collision, *tap, kept);
          }
          tap->done(y, z, tap->row_buffer(), kept);
          continue;
        }
      }
      if (kernel == SweepKernel::lines && whole_lines) {
        const std::int64_t row = src.index(-1, y, z);
        stream_collide_row_lines(src.component(0) + row, dst.component(0) + row, stride, row_shift,
                                 int(src.sy() / lanes), collision);
      } else {
        const std::int64_t row = src.index(0, y, z);
        stream_collide_row(src.component(0) + row, dst.component(0) + row, stride, shift, n[0],
                           collision);
      }
    }
    after_plane(z);
  }
}

}  // namespace detail

// The whole box. `after_plane(z)` runs once the sweep has read every node of plane z of `src`
// (src is never written): work that reads those nodes finds their lines still in the cache
// (the restriction packs the fine nodes it needs this way, two_level_grid.cpp). `before_row(y,
// z)` runs just before the sweep reads row (y, z): work that reads the row brings it into the
// cache for the kernel (the kinetic energy, lbm/row_energy.hpp). `tap`: lbm/row_tap.hpp
// (ignored by an operator without one).
template <class T, class Collision, class PlaneHook = NoPlaneHook, class RowHook = NoRowHook>
void stream_collide(const Field<T>& src, Field<T>& dst, const Collision& collision,
                    SweepKernel kernel = SweepKernel::lines, PlaneHook&& after_plane = {},
                    RowHook&& before_row = {}, RowTap<T>* tap = nullptr) {
  detail::stream_collide_block(src, dst, collision, RowBlock::all(src), kernel, after_plane,
                               before_row, tap);
  complete_sweep_stores();
}

// The rows of `rows` only, with no store fence (complete_sweep_stores).
template <class T, class Collision, class RowHook = NoRowHook>
void stream_collide_rows(const Field<T>& src, Field<T>& dst, const Collision& collision,
                         const RowBlock& rows, SweepKernel kernel = SweepKernel::lines,
                         RowHook&& before_row = {}, RowTap<T>* tap = nullptr) {
  detail::stream_collide_block(src, dst, collision, rows, kernel, NoPlaneHook{}, before_row, tap);
}

}  // namespace winglbm
