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

namespace detail {

// One row of owned nodes; `in` and `out` are function parameters so that `__restrict`
// reliably tells the compiler the two fields do not overlap.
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

}  // namespace detail

template <class T, class Collision>
void stream_collide(const Field<T>& src, Field<T>& dst, const Collision& collision_params) {
  using namespace d3q15;
  // A local copy: its parameters then cannot alias the stores and stay in registers.
  const Collision collision = collision_params;
  const Index3 n = src.interior();
  const std::int64_t stride = src.stride();
  std::int64_t shift[Q];
  for (int i = 0; i < Q; ++i) shift[i] = cx[i] + cy[i] * src.sy() + cz[i] * src.sz();
  for (int z = 0; z < n[2]; ++z)
    for (int y = 0; y < n[1]; ++y) {
      const std::int64_t row = src.index(0, y, z);
      detail::stream_collide_row(src.component(0) + row, dst.component(0) + row, stride, shift,
                                 n[0], collision);
    }
}

}  // namespace winglbm
