// The D3Q15 moment basis of d'Humieres, Ginzburg, Krafczyk, Lallemand & Luo (2002), Phil.
// Trans. R. Soc. A 360:437, appendix A, in this code's velocity order (lattice/d3q15.hpp):
//   rho = 1              e = c^2 - 2              epsilon = (15 c^4 - 55 c^2 + 32) / 2
//   j_a = c_a            q_a = (5 c^2 - 13) c_a / 2
//   3p_xx = 3 c_x^2 - c^2, p_ww = c_y^2 - c_z^2, p_xy = c_x c_y, p_yz = c_y c_z,
//   p_xz = c_x c_z, m_xyz = c_x c_y c_z.
// The rows are orthogonal; their squared norms are 15, 18, 360, 10, 40, 12, 4, 8, 8.
// Only the 11 non-conserved moments are formed: the collision and the interface never change
// rho and j, so their rows are not needed. Written out per population so that no multiplication
// by a zero entry is left for the processor; V is a scalar or a SIMD vector of scalars S.
#pragma once

#include "winglbm/common/inline.hpp"
#include "winglbm/lattice/d3q15.hpp"

namespace winglbm::moment_basis {

// Squared norms of the rows, for projections m_k M_k / |M_k|^2.
inline constexpr double norm_e = 18, norm_epsilon = 360, norm_q = 40, norm_pxx = 12, norm_pww = 4,
                        norm_pxy = 8, norm_m = 8;

template <class V>
struct NonConserved {
  V e, epsilon, qx, qy, qz, pxx, pww, pxy, pyz, pxz, m;
};

// M_k . n for the 11 non-conserved rows.
template <class S, class V>
WINGLBM_INLINE NonConserved<V> non_conserved(const V (&n)[d3q15::Q]) {
  const V axis = (n[1] + n[4]) + (n[2] + n[5]) + (n[3] + n[6]);
  const V diag = ((n[7] + n[8]) + (n[9] + n[10])) + ((n[11] + n[12]) + (n[13] + n[14]));
  // Sums over the diagonals of c_a n and of c_a c_b n, c_x c_y c_z n.
  const V dx = (n[7] - n[8]) + (n[9] + n[10]) - (n[11] - n[12]) - (n[13] + n[14]);
  const V dy = (n[7] + n[8]) - (n[9] - n[10]) - (n[11] + n[12]) + (n[13] - n[14]);
  const V dz = (n[7] + n[8]) + (n[9] - n[10]) - (n[11] + n[12]) - (n[13] - n[14]);
  NonConserved<V> m;
  m.e = diag - axis - S(2) * n[0];
  m.epsilon = S(16) * n[0] - S(4) * axis + diag;
  m.qx = dx - S(4) * (n[1] - n[4]);
  m.qy = dy - S(4) * (n[2] - n[5]);
  m.qz = dz - S(4) * (n[3] - n[6]);
  const V ax = n[1] + n[4], ay = n[2] + n[5], az = n[3] + n[6];
  m.pxx = S(2) * ax - ay - az;
  m.pww = ay - az;
  m.pxy = (n[7] - n[8]) - (n[9] - n[10]) + (n[11] - n[12]) - (n[13] - n[14]);
  m.pyz = (n[7] + n[8]) - (n[9] + n[10]) + (n[11] + n[12]) - (n[13] + n[14]);
  m.pxz = (n[7] - n[8]) + (n[9] - n[10]) + (n[11] - n[12]) + (n[13] - n[14]);
  m.m = (n[7] - n[8]) - (n[9] + n[10]) - (n[11] - n[12]) + (n[13] + n[14]);
  return m;
}

// f -= sum_k w_k M_k over the non-conserved rows (M^T w).
template <class S, class V>
WINGLBM_INLINE void subtract_rows(V (&f)[d3q15::Q], const NonConserved<V>& w) {
  f[0] -= S(16) * w.epsilon - S(2) * w.e;
  const V axis = w.e + S(4) * w.epsilon;  // e = -1, epsilon = -4 on every axis velocity
  f[1] -= S(2) * w.pxx - S(4) * w.qx - axis;
  f[4] -= S(2) * w.pxx + S(4) * w.qx - axis;
  f[2] -= (w.pww - w.pxx) - S(4) * w.qy - axis;
  f[5] -= (w.pww - w.pxx) + S(4) * w.qy - axis;
  f[3] -= -(w.pww + w.pxx) - S(4) * w.qz - axis;
  f[6] -= -(w.pww + w.pxx) + S(4) * w.qz - axis;
  // Diagonal (sx, sy, sz): e + epsilon + s.q + sx sy p_xy + sy sz p_yz + sx sz p_xz + sx sy sz m.
  const V even = w.e + w.epsilon;
  f[7] -= even + (w.qx + w.qy + w.qz) + (w.pxy + w.pyz + w.pxz) + w.m;     // (+,+,+)
  f[8] -= even + (-w.qx + w.qy + w.qz) + (-w.pxy + w.pyz - w.pxz) - w.m;   // (-,+,+)
  f[9] -= even + (w.qx - w.qy + w.qz) + (-w.pxy - w.pyz + w.pxz) - w.m;    // (+,-,+)
  f[10] -= even + (w.qx + w.qy - w.qz) + (w.pxy - w.pyz - w.pxz) - w.m;    // (+,+,-)
  f[11] -= even + (-w.qx - w.qy - w.qz) + (w.pxy + w.pyz + w.pxz) - w.m;   // (-,-,-)
  f[12] -= even + (w.qx - w.qy - w.qz) + (-w.pxy + w.pyz - w.pxz) + w.m;   // (+,-,-)
  f[13] -= even + (-w.qx + w.qy - w.qz) + (-w.pxy - w.pyz + w.pxz) + w.m;  // (-,+,-)
  f[14] -= even + (-w.qx - w.qy + w.qz) + (w.pxy - w.pyz - w.pxz) + w.m;   // (-,-,+)
}

}  // namespace winglbm::moment_basis
