// One SIMD register of doubles, for the loops that put one node per lane (the grid interface,
// refinement/node_simd.hpp; the walls, boundary/walls.cpp): 8 lanes with AVX-512, 4 otherwise.
// An 8-double vector on an AVX2 processor is two registers per value, as the sweep's 64-byte
// lines were there (lbm/stream_collide.hpp, kLineBytes; docs/design/kernel.md).
#pragma once

namespace winglbm::simd {

#if defined(__AVX512F__)
inline constexpr int lanes = 8;
#else
inline constexpr int lanes = 4;
#endif
typedef double Vec __attribute__((vector_size(lanes * sizeof(double))));

}  // namespace winglbm::simd
