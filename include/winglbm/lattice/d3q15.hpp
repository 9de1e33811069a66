// The D3Q15 lattice of the paper (Appendix A.2), in the paper's velocity order: index i here
// is the paper's c_{i+1}. Lattice units: dx = dt = 1, particle speed c = 1.
#pragma once

#include <array>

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

// He & Luo incompressible equilibrium, eq. (A.4).
template <class T>
inline T equilibrium(int i, T p, T ux, T uy, T uz) {
  const T cu = T(cx[i]) * ux + T(cy[i]) * uy + T(cz[i]) * uz;
  const T uu = ux * ux + uy * uy + uz * uz;
  return T(E[i]) * (T(3) * p + T(3) * cu + T(4.5) * cu * cu - T(1.5) * uu);
}

// The kernels' forms of eqs. (A.4) and (A.6), for a scalar or a SIMD vector V of lanes:
// written per velocity at compile time, so that no multiplication by a zero component of c_i
// is left for the processor to do.
template <class V>
struct Velocity {
  V x, y, z;
};

template <class V>
inline Velocity<V> velocity(const V (&f)[Q]) {
  return {(f[1] + f[7] + f[9] + f[10] + f[12]) - (f[4] + f[8] + f[11] + f[13] + f[14]),
          (f[2] + f[7] + f[8] + f[10] + f[13]) - (f[5] + f[9] + f[11] + f[12] + f[14]),
          (f[3] + f[7] + f[8] + f[9] + f[14]) - (f[6] + f[10] + f[11] + f[12] + f[13])};
}

template <int s, class V>
inline V signed_component(V u) {
  if constexpr (s > 0)
    return u;
  else
    return -u;
}

// c_i . u
template <int i, class V>
inline V c_dot(const Velocity<V>& u) {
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

// eq. (A.4) given 3p and (3/2) u.u; S is the scalar type of the lanes of V.
template <int i, class S, class V>
inline V equilibrium_from(V three_p, const Velocity<V>& u, V uu15) {
  const V cu = c_dot<i>(u);
  return S(E[i]) * (three_p + S(3) * cu + S(4.5) * cu * cu - uu15);
}

struct Moments {
  double p = 0, ux = 0, uy = 0, uz = 0;
};

// p = (1/3) sum f_i (eq. A.5), u = sum c_i f_i (eq. A.6).
template <class T>
inline Moments moments(const T* f) {
  Moments m;
  double s = 0;
  for (int i = 0; i < Q; ++i) {
    s += f[i];
    m.ux += cx[i] * double(f[i]);
    m.uy += cy[i] * double(f[i]);
    m.uz += cz[i] * double(f[i]);
  }
  m.p = s / 3.0;
  return m;
}

// The forcing step, eq. (A.9) with dx = 1: f_i += 3 E_i c_i . g. It changes u by g and
// leaves p unchanged.
template <class T>
inline void add_force(T* f, double gx, double gy, double gz) {
  for (int i = 0; i < Q; ++i) f[i] += T(3.0 * E[i] * (cx[i] * gx + cy[i] * gy + cz[i] * gz));
}

}  // namespace winglbm::d3q15
