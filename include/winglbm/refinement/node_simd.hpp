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

#include "winglbm/common/simd.hpp"
#include "winglbm/lattice/d3q15.hpp"
#include "winglbm/lattice/population_slots.hpp"

namespace winglbm::node_simd {

// One vector register of doubles (common/simd.hpp).
using simd::lanes;
using simd::Vec;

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

// The transpose of a lanes x lanes block of values in place (a[i][l] -> a[l][i]), in
// registers: log2(lanes) rounds of pairwise shuffles. Going through memory instead (lane by lane
// into an array, then whole vectors) stalls: a vector load of values stored one by one cannot
// be forwarded from the store buffer.
inline void transpose(Vec (&a)[lanes]) {
  typedef long long Mask __attribute__((vector_size(sizeof(Vec))));
#if defined(__AVX512F__)
  constexpr int rounds = 3;
  const Mask lo[rounds] = {
      {0, 8, 2, 10, 4, 12, 6, 14}, {0, 1, 8, 9, 4, 5, 12, 13}, {0, 1, 2, 3, 8, 9, 10, 11}};
  const Mask hi[rounds] = {
      {1, 9, 3, 11, 5, 13, 7, 15}, {2, 3, 10, 11, 6, 7, 14, 15}, {4, 5, 6, 7, 12, 13, 14, 15}};
#else
  constexpr int rounds = 2;
  const Mask lo[rounds] = {{0, 4, 2, 6}, {0, 1, 4, 5}};
  const Mask hi[rounds] = {{1, 5, 3, 7}, {2, 3, 6, 7}};
#endif
  // Round r exchanges h x h sub-blocks (h = 2^r) between rows i and i + h.
#pragma GCC unroll 3
  for (int r = 0; r < rounds; ++r) {
    const int h = 1 << r;
#pragma GCC unroll 8
    for (int i = 0; i < lanes; ++i) {
      if (i & h) continue;
      const Vec x = a[i], y = a[i + h];
      a[i] = __builtin_shuffle(x, y, lo[r]);
      a[i + h] = __builtin_shuffle(x, y, hi[r]);
    }
  }
}

// Values per node as whole vectors: the 15 populations and a zero.
inline constexpr int node_values = 16;
inline constexpr int node_blocks = node_values / lanes;

// From lanes to nodes: c[i][l] (value i of node l) into nodes[l][b], the values b * lanes ...
// b * lanes + lanes - 1 of node l.
inline void to_nodes(const Vec (&c)[node_values], Vec (&nodes)[lanes][node_blocks]) {
#pragma GCC unroll 4
  for (int b = 0; b < node_blocks; ++b) {
    Vec a[lanes];
#pragma GCC unroll 8
    for (int l = 0; l < lanes; ++l) a[l] = c[b * lanes + l];
    transpose(a);
#pragma GCC unroll 8
    for (int l = 0; l < lanes; ++l) nodes[l][b] = a[l];
  }
}

// And back: nodes[l][b] into c[i][l].
inline void to_lanes(const Vec (&nodes)[lanes][node_blocks], Vec (&c)[node_values]) {
#pragma GCC unroll 4
  for (int b = 0; b < node_blocks; ++b) {
    Vec a[lanes];
#pragma GCC unroll 8
    for (int l = 0; l < lanes; ++l) a[l] = nodes[l][b];
    transpose(a);
#pragma GCC unroll 8
    for (int l = 0; l < lanes; ++l) c[b * lanes + l] = a[l];
  }
}

// Values b * lanes ... of the 15 at `values` (one node's populations, node-major storage) as
// doubles, a zero after the 15th. The last block is loaded ending at the 15th value and
// shifted, so that nothing past the node's values is read.
template <class T>
inline Vec load_node_block(const T* values, int b) {
  constexpr int Q = d3q15::Q;
  typedef T Raw __attribute__((vector_size(lanes * sizeof(T))));
  const int start = b * lanes;
  const bool last = start + lanes > Q;
  Raw raw;
  __builtin_memcpy(&raw, values + (last ? Q - lanes : start), sizeof(Raw));
  const Vec v = __builtin_convertvector(raw, Vec);
  if (!last) return v;
  typedef long long Mask __attribute__((vector_size(sizeof(Vec))));
#if defined(__AVX512F__)
  const Mask shift{1, 2, 3, 4, 5, 6, 7, 8};
#else
  const Mask shift{1, 2, 3, 4};
#endif
  return __builtin_shuffle(v, Vec{}, shift);  // lanes 1 .. lanes - 1, then a zero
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
