// The sweeps' unit of work: a line of consecutive nodes' values of one population, one SIMD
// register (lbm/stream_collide.hpp, stream_collide_aa.hpp, row_tap.hpp).
#pragma once

namespace winglbm {

namespace detail {

// A line is one vector register: 64 bytes with AVX-512, 32 otherwise. On an AVX2 host a
// 64-byte line is two registers per population, 30 for a node's 15 against the 16 registers
// there are, and the sweep spilled (docs/design/kernel.md). The field's rows are padded to
// 64 bytes (grid/field.hpp), whole lines either way.
#if defined(__AVX512F__)
inline constexpr int kLineBytes = 64;
#else
inline constexpr int kLineBytes = 32;
#endif

// How far ahead of a sweep, in each population's stream, the sweeps prefetch: 6 cache lines
// of 64 bytes (lbm/stream_collide_aa.hpp for writing, lbm/stream_collide.hpp for reading). The
// hardware prefetchers alone kept 15 streams per core well below what the memory gives; with
// it `bench --cells 160` (AMD EPYC guest, 2026-12-24, in turn with the build before, medians of
// six runs) went from 158 to 187 MLUPS on 1 rank and from 188 to 202 on 2 in double, 313 -> 355
// and 377 -> 384 in float, and the whole paper-grid flapping run from 137 to 214 MLUPS; 4 to 8
// lines ahead measured alike, 1 and 2 less (docs/design/kernel.md).
inline constexpr int kPrefetchBytes = 6 * 64;

// Prefetches, for writing, the cache line kPrefetchBytes after p (a hint: never faults).
template <class T>
inline void prefetch_line_ahead(const T* p) {
  __builtin_prefetch(reinterpret_cast<const char*>(p) + kPrefetchBytes, 1, 3);
}

template <class T>
struct Line;  // one line of T as a SIMD vector (GCC/Clang vector extension)
template <>
struct Line<double> {
  typedef double type __attribute__((vector_size(kLineBytes)));
  typedef long long index __attribute__((vector_size(kLineBytes)));
};
template <>
struct Line<float> {
  typedef float type __attribute__((vector_size(kLineBytes)));
  typedef int index __attribute__((vector_size(kLineBytes)));
};

}  // namespace detail

}  // namespace winglbm
