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
