// Collision operators. Each is a small struct with one `apply` that relaxes the 15
// populations of one node in place; the sweep (lbm/stream_collide.hpp) is written once for
// any of them, so TRT or an MRT operator can sit beside BGK without touching the streaming.
#pragma once

#include "winglbm/lattice/d3q15.hpp"

namespace winglbm {

// Single-relaxation-time BGK collision with the He-Luo incompressible equilibrium:
// f_i <- f_i - (f_i - f_i^eq(p, u)) / tau, eqs. (A.3)-(A.6).
template <class T>
struct BGK {
  T omega;  // 1 / tau

  explicit BGK(double tau) : omega(T(1.0 / tau)) {}

  void apply(T (&f)[d3q15::Q]) const {
    using namespace d3q15;
    T s = 0, ux = 0, uy = 0, uz = 0;
#pragma GCC unroll 15
    for (int i = 0; i < Q; ++i) {
      s += f[i];
      ux += T(cx[i]) * f[i];
      uy += T(cy[i]) * f[i];
      uz += T(cz[i]) * f[i];
    }
    // sum f = 3p, so the 3p of eq. (A.4) is s.
    const T uu = T(1.5) * (ux * ux + uy * uy + uz * uz);
#pragma GCC unroll 15
    for (int i = 0; i < Q; ++i) {
      const T cu = T(cx[i]) * ux + T(cy[i]) * uy + T(cz[i]) * uz;
      const T feq = T(E[i]) * (s + T(3) * cu + T(4.5) * cu * cu - uu);
      f[i] += omega * (feq - f[i]);
    }
  }
};

}  // namespace winglbm
