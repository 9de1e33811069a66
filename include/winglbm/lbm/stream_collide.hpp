// The fused collide-and-stream sweep, eq. (A.8): every owned node is read once, relaxed by
// the collision operator, and each population is pushed to its neighbour x + c_i in the
// destination field. Populations that leave the box land in the destination's ghost layer,
// where the halo exchange (parallel/population_halo.hpp) and the walls pick them up.
// The kernel knows nothing of ranks, boundaries or forces.
#pragma once

#include <cstdint>

#include "winglbm/grid/field.hpp"
#include "winglbm/lattice/d3q15.hpp"

namespace winglbm {

template <class T, class Collision>
void stream_collide(const Field<T>& src, Field<T>& dst, const Collision& collision) {
  using namespace d3q15;
  const Index3 n = src.interior();
  const std::int64_t stride = src.stride();
  std::int64_t shift[Q];
  for (int i = 0; i < Q; ++i) shift[i] = cx[i] + cy[i] * src.sy() + cz[i] * src.sz();
  const T* __restrict in = src.component(0);
  T* __restrict out = dst.component(0);
  for (int z = 0; z < n[2]; ++z)
    for (int y = 0; y < n[1]; ++y) {
      const std::int64_t row = src.index(0, y, z);
#pragma omp simd
      for (int x = 0; x < n[0]; ++x) {
        const std::int64_t k = row + x;
        T f[Q];
#pragma GCC unroll 15
        for (int i = 0; i < Q; ++i) f[i] = in[i * stride + k];
        collision.apply(f);
#pragma GCC unroll 15
        for (int i = 0; i < Q; ++i) out[i * stride + k + shift[i]] = f[i];
      }
    }
}

}  // namespace winglbm
