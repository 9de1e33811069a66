// The grid interface's per-node work done for a SIMD vector of nodes at once, one lane per
// node: the vector type, and the gathers that bring listed nodes into lanes. The interface
// nodes lie on faces of the block, scattered through the fields, so the kernel's
// line-at-a-time sweep does not apply: here the lanes are any `lanes` listed nodes, gathered
// in and scattered out, and the operators of prolongation.hpp and restriction.hpp run on
// them as on one node (the equilibrium and moments of lattice/d3q15.hpp are templates over
// scalar and vector types).
#pragma once

#include <algorithm>
#include <cstdint>

#include "winglbm/lattice/d3q15.hpp"
#include "winglbm/lattice/population_slots.hpp"

namespace winglbm::node_simd {

// One vector register of doubles: 8 lanes with AVX-512, 4 otherwise. An 8-double vector on an
// AVX2 processor is two registers per value, as the sweep's 64-byte lines were there
// (lbm/stream_collide.hpp, kLineBytes; docs/design/kernel.md).
#if defined(__AVX512F__)
inline constexpr int lanes = 8;
#else
inline constexpr int lanes = 4;
#endif
typedef double Vec __attribute__((vector_size(lanes * sizeof(double))));

// Lane offsets for the nodes offsets[0 .. count) (count <= lanes); unused lanes repeat the
// last node, so that they read valid memory; they are not stored.
inline void lane_offsets(const std::int64_t* offsets, int count, std::int64_t (&off)[lanes]) {
  for (int l = 0; l < lanes; ++l) off[l] = offsets[std::min(l, count - 1)];
}

// The 15 populations of the lanes' nodes in a population field whose values lie where `at`
// says (base = component(0); lattice/population_slots.hpp). Consecutive nodes of a row have
// consecutive slots in either parity.
template <class T>
inline void gather(const T* base, const PopulationSlots& at, const std::int64_t (&off)[lanes],
                   Vec (&f)[d3q15::Q]) {
  if constexpr (sizeof(T) == sizeof(double)) {
    if (off[lanes - 1] == off[0] + lanes - 1) {  // consecutive nodes of a row: whole vectors
#pragma GCC unroll 15
      for (int i = 0; i < d3q15::Q; ++i)
        __builtin_memcpy(&f[i], base + off[0] + at.at[i], sizeof(Vec));
      return;
    }
  }
  // Node by node into memory, then whole vectors: cheaper than inserting lane by lane.
  alignas(64) double tmp[d3q15::Q][lanes];
  for (int l = 0; l < lanes; ++l) {
    const T* node = base + off[l];
#pragma GCC unroll 15
    for (int i = 0; i < d3q15::Q; ++i) tmp[i][l] = double(node[at.at[i]]);
  }
#pragma GCC unroll 15
  for (int i = 0; i < d3q15::Q; ++i) f[i] = *reinterpret_cast<const Vec*>(tmp[i]);
}

// Asks for the lines of the nodes offsets[0 .. count) of a field (grid/prefetch.hpp), each
// line once: nodes next to each other in a row share their lines.
template <class T>
inline void prefetch_lines(const T* base, const PopulationSlots& at, const std::int64_t* offsets,
                           std::size_t count) {
  constexpr std::int64_t per_line = 64 / sizeof(T);
  std::int64_t last = -1;
  for (std::size_t k = 0; k < count; ++k) {
    const std::int64_t line = offsets[k] / per_line;
    if (line == last) continue;
    last = line;
#pragma GCC unroll 15
    for (int i = 0; i < d3q15::Q; ++i) __builtin_prefetch(base + offsets[k] + at.at[i], 0, 3);
  }
}

}  // namespace winglbm::node_simd
