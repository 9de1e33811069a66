// The D3Q15 lattice of the paper (Appendix A.2), in the paper's velocity order: index i here
// is the paper's c_{i+1}. Lattice units: dx = dt = 1, particle speed c = 1.
#pragma once

#include <array>
#include <utility>

#include "winglbm/common/inline.hpp"

namespace winglbm::d3q15 {

inline constexpr int Q = 15;

// eq. (A.2)
inline constexpr int cx[Q] = {0, 1, 0, 0, -1, 0, 0, 1, -1, 1, 1, -1, 1, -1, -1};
inline constexpr int cy[Q] = {0, 0, 1, 0, 0, -1, 0, 1, 1, -1, 1, -1, -1, 1, -1};
inline constexpr int cz[Q] = {0, 0, 0, 1, 0, 0, -1, 1, 1, 1, -1, -1, -1, -1, 1};

inline constexpr int c(int i, int axis) { return axis == 0 ? cx[i] : axis == 1 ? cy[i] : cz[i]; }

// E_i of eq. (A.4): 2/9 at rest, 1/9 along the axes, 1/72 along the cube diagonals.
inline constexpr double E[Q] = {2.0 / 9,  1.0 / 9,  1.0 / 9,  1.0 / 9,  1.0 / 9,
                                1.0 / 9,  1.0 / 9,  1.0 / 72, 1.0 / 72, 1.0 / 72,
                                1.0 / 72, 1.0 / 72, 1.0 / 72, 1.0 / 72, 1.0 / 72};

// opposite[i]: the index of -c_i (bounce-back, eq. (A.19)).
inline constexpr int opposite[Q] = {0, 4, 5, 6, 1, 2, 3, 11, 12, 13, 14, 7, 8, 9, 10};

// The equilibrium and the moments, eqs. (A.4)-(A.6), written once for a scalar or a SIMD
// vector V of lanes (GCC vector extension; S is the scalar type of its lanes). Every form
// below calls these, so a lane of a vector gets the scalar result to the last bit. The
// equilibrium is written per velocity at compile time, so that no multiplication by a zero
// component of c_i is left for the processor to do.
template <class V>
struct Velocity {
  V x, y, z;
};

// u = sum c_i f_i (eq. A.6), grouped as the kernels sum it.
template <class V>
WINGLBM_INLINE Velocity<V> velocity(const V (&f)[Q]) {
  return {(f[1] + f[7] + f[9] + f[10] + f[12]) - (f[4] + f[8] + f[11] + f[13] + f[14]),
          (f[2] + f[7] + f[8] + f[10] + f[13]) - (f[5] + f[9] + f[11] + f[12] + f[14]),
          (f[3] + f[7] + f[8] + f[9] + f[14]) - (f[6] + f[10] + f[11] + f[12] + f[13])};
}

template <int s, class V>
WINGLBM_INLINE V signed_component(V u) {
  if constexpr (s > 0)
    return u;
  else
    return -u;
}

// c_i . u
template <int i, class V>
WINGLBM_INLINE V c_dot(const Velocity<V>& u) {
  if constexpr (cx[i] == 0 && cy[i] == 0 && cz[i] == 0)
    return V{};
  else if constexpr (cy[i] == 0 && cz[i] == 0)
    return signed_component<cx[i]>(u.x);
  else if constexpr (cx[i] == 0 && cz[i] == 0)
    return signed_component<cy[i]>(u.y);
  else if constexpr (cx[i] == 0 && cy[i] == 0)
    return signed_component<cz[i]>(u.z);
  else
    return signed_component<cx[i]>(u.x) + signed_component<cy[i]>(u.y) +
           signed_component<cz[i]>(u.z);
}

// He & Luo incompressible equilibrium, eq. (A.4), given 3p, c_i . u and (3/2) u.u.
template <class S, class V>
WINGLBM_INLINE V equilibrium_of(S e_i, V three_p, V cu, V uu15) {
  return e_i * (three_p + S(3) * cu + S(4.5) * cu * cu - uu15);
}

// The same for a velocity i known at compile time.
template <int i, class S, class V>
WINGLBM_INLINE V equilibrium_from(V three_p, const Velocity<V>& u, V uu15) {
  return equilibrium_of(S(E[i]), three_p, c_dot<i>(u), uu15);
}

// What the collision needs of a node: 3p = sum f_i (eq. A.5), u (eq. A.6) and (3/2) u.u.
template <class V>
struct KernelMoments {
  V three_p;
  Velocity<V> u;
  V uu15;
};

template <class S, class V>
WINGLBM_INLINE KernelMoments<V> kernel_moments(const V (&f)[Q]) {
  const Velocity<V> u = velocity(f);
  V s = f[0];
#pragma GCC unroll 15
  for (int i = 1; i < Q; ++i) s += f[i];
  return {s, u, S(1.5) * (u.x * u.x + u.y * u.y + u.z * u.z)};
}

// p and u of a node, summed velocity by velocity in the order of c_i (the interface's and
// the diagnostics' form).
template <class V>
struct MomentsOf {
  V p{}, ux{}, uy{}, uz{};
};
using Moments = MomentsOf<double>;

// p = (1/3) sum f_i (eq. A.5), u = sum c_i f_i (eq. A.6); V: double or a vector of doubles,
// T: the stored type (float populations are summed in double).
template <class V, class T>
inline MomentsOf<V> moments_of(const T* f) {
  V s{}, ux{}, uy{}, uz{};
#pragma GCC unroll 15
  for (int i = 0; i < Q; ++i) {
    s += V(f[i]);
    ux += double(cx[i]) * V(f[i]);
    uy += double(cy[i]) * V(f[i]);
    uz += double(cz[i]) * V(f[i]);
  }
  return {s / 3.0, ux, uy, uz};
}

template <class T>
inline Moments moments(const T* f) {
  return moments_of<double>(f);
}

// All 15 equilibria of eq. (A.4) for the moments m, in a loop the compiler unrolls (the
// interface's form).
template <class V>
inline void equilibria(const MomentsOf<V>& m, V (&eq)[Q]) {
  const V three_p = 3 * m.p, uu15 = 1.5 * (m.ux * m.ux + m.uy * m.uy + m.uz * m.uz);
#pragma GCC unroll 15
  for (int i = 0; i < Q; ++i) {
    const V cu = double(cx[i]) * m.ux + double(cy[i]) * m.uy + double(cz[i]) * m.uz;
    eq[i] = equilibrium_of(E[i], three_p, cu, uu15);
  }
}

// The same for one velocity chosen at run time (initial states).
template <class T>
inline T equilibrium(int i, T p, T ux, T uy, T uz) {
  const T cu = T(cx[i]) * ux + T(cy[i]) * uy + T(cz[i]) * uz;
  return equilibrium_of(T(E[i]), T(3) * p, cu, T(1.5) * (ux * ux + uy * uy + uz * uz));
}

// The forcing step, eq. (A.9) with dx = 1: f_i += 3 E_i c_i . g. It changes u by g and
// leaves p unchanged.
template <class T>
inline void add_force(T* f, double gx, double gy, double gz) {
  for (int i = 0; i < Q; ++i) f[i] += T(3.0 * E[i] * (cx[i] * gx + cy[i] * gy + cz[i] * gz));
}

}  // namespace winglbm::d3q15
