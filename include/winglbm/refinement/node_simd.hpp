// The grid interface's per-node work (moments, equilibria, non-equilibrium parts) done for a
// SIMD vector of nodes at once, one lane per node. The interface nodes lie on faces of the
// block, scattered through the fields, so the kernel's line-at-a-time sweep does not apply:
// here the lanes are any `lanes` listed nodes, gathered in and scattered out. Every operation
// is the one of the scalar forms (d3q15::moments, equilibria in rescale.hpp) in the same
// order, so each lane gets the scalar result to the last bit, whichever nodes share a vector
// (and so whatever the decomposition).
//
// Why: per node the interface does ~100 flops of scalar code; measured on the fine 61^3
// block (1 rank), f - f^eq of the restriction's 56,502 stencil nodes took 1.49 ms scalar.
#pragma once

#include <algorithm>
#include <cstdint>

#include "winglbm/lattice/d3q15.hpp"

namespace winglbm::node_simd {

inline constexpr int lanes = 8;
typedef double Vec __attribute__((vector_size(lanes * sizeof(double))));

struct VecMoments {
  Vec p, ux, uy, uz;
};

// d3q15::moments (eqs. A.5, A.6), lane by lane.
inline VecMoments moments(const Vec (&f)[d3q15::Q]) {
  using namespace d3q15;
  Vec s{}, ux{}, uy{}, uz{};
#pragma GCC unroll 15
  for (int i = 0; i < Q; ++i) {
    s += f[i];
    ux += double(cx[i]) * f[i];
    uy += double(cy[i]) * f[i];
    uz += double(cz[i]) * f[i];
  }
  return {s / 3.0, ux, uy, uz};
}

// equilibria (rescale.hpp, eq. A.4), lane by lane.
inline void equilibria(const VecMoments& m, Vec (&eq)[d3q15::Q]) {
  using namespace d3q15;
  const Vec three_p = 3 * m.p, uu15 = 1.5 * (m.ux * m.ux + m.uy * m.uy + m.uz * m.uz);
#pragma GCC unroll 15
  for (int i = 0; i < Q; ++i) {
    const Vec cu = double(cx[i]) * m.ux + double(cy[i]) * m.uy + double(cz[i]) * m.uz;
    eq[i] = E[i] * (three_p + 3 * cu + 4.5 * cu * cu - uu15);
  }
}

// Lane offsets for the nodes offsets[0 .. count) (count <= lanes); unused lanes repeat the
// last node, so that they read valid memory; they are not stored.
inline void lane_offsets(const std::int64_t* offsets, int count, std::int64_t (&off)[lanes]) {
  for (int l = 0; l < lanes; ++l) off[l] = offsets[std::min(l, count - 1)];
}

// The 15 populations of the lanes' nodes in a field of component stride `stride`.
template <class T>
inline void gather(const T* base, std::int64_t stride, const std::int64_t (&off)[lanes],
                   Vec (&f)[d3q15::Q]) {
  if constexpr (sizeof(T) == sizeof(double)) {
    if (off[lanes - 1] == off[0] + lanes - 1) {  // consecutive nodes of a row: whole vectors
#pragma GCC unroll 15
      for (int i = 0; i < d3q15::Q; ++i)
        __builtin_memcpy(&f[i], base + off[0] + i * stride, sizeof(Vec));
      return;
    }
  }
  // Node by node into memory, then whole vectors: cheaper than inserting lane by lane.
  alignas(64) double tmp[d3q15::Q][lanes];
  for (int l = 0; l < lanes; ++l) {
    const T* node = base + off[l];
#pragma GCC unroll 15
    for (int i = 0; i < d3q15::Q; ++i) tmp[i][l] = double(node[i * stride]);
  }
#pragma GCC unroll 15
  for (int i = 0; i < d3q15::Q; ++i) f[i] = *reinterpret_cast<const Vec*>(tmp[i]);
}

// Asks for the lines of the nodes offsets[0 .. count) of a field (grid/prefetch.hpp), each
// line once: nodes next to each other in a row share their lines.
template <class T>
inline void prefetch_lines(const T* base, std::int64_t stride, const std::int64_t* offsets,
                           std::size_t count) {
  constexpr std::int64_t per_line = 64 / sizeof(T);
  std::int64_t last = -1;
  for (std::size_t k = 0; k < count; ++k) {
    const std::int64_t line = offsets[k] / per_line;
    if (line == last) continue;
    last = line;
#pragma GCC unroll 15
    for (int i = 0; i < d3q15::Q; ++i) __builtin_prefetch(base + offsets[k] + i * stride, 0, 3);
  }
}

}  // namespace winglbm::node_simd
