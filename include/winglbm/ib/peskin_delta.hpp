// Peskin's 4-point regularised delta function (Peskin 2002; paper eqs. (A.11), (A.12)), the
// kernel of both the interpolation (A.10), (A.16) and the spreading (A.14) of the immersed
// boundary. Header-only: it sits in the innermost loop over Lagrangian points.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>

namespace winglbm::ib {

// w(r) of eq. (A.12), r in units of the lattice spacing; support |r| < 2.
inline double peskin_delta4(double r) {
  const double a = std::abs(r);
  if (a <= 1.0) return 0.125 * (3.0 - 2.0 * a + std::sqrt(1.0 + 4.0 * a - 4.0 * a * a));
  if (a <= 2.0) return 0.125 * (5.0 - 2.0 * a - std::sqrt(-7.0 + 12.0 * a - 4.0 * a * a));
  return 0.0;
}

// W(x, y, z) of eq. (A.11): r is a physical offset x - X, dx the lattice spacing. W has the
// dimension 1/dx^3, so that sum_x W(x - X) dx^3 = 1.
inline double peskin_W(const Eigen::Vector3d& r, double dx = 1.0) {
  const double inv = 1.0 / dx;
  return inv * peskin_delta4(r.x() * inv) * inv * peskin_delta4(r.y() * inv) * inv *
         peskin_delta4(r.z() * inv);
}

// The four non-zero weights along one axis for a point at lattice coordinate s (node i sits
// at s = i): nodes first .. first + 3 with first = floor(s) - 1. With f = s - floor(s) the
// four arguments of (A.12) are 1 + f, f, 1 - f, 2 - f, and all four share the square root
// sqrt(1 + 4f - 4f^2), so one sqrt per axis replaces four and the branches disappear.
// The node at r = 2 (f = 0) gets weight 0 exactly.
struct DeltaSupport1D {
  int first = 0;
  std::array<double, 4> w{0.0, 0.0, 0.0, 0.0};
};

inline DeltaSupport1D peskin_support_1d(double s) {
  const double fl = std::floor(s);
  const double f = s - fl;
  const double q = std::sqrt(1.0 + 4.0 * f - 4.0 * f * f);
  DeltaSupport1D d;
  d.first = static_cast<int>(fl) - 1;
  d.w[0] = 0.125 * (3.0 - 2.0 * f - q);  // r = 1 + f, outer branch of (A.12)
  d.w[1] = 0.125 * (3.0 - 2.0 * f + q);  // r = f
  d.w[2] = 0.125 * (1.0 + 2.0 * f + q);  // r = 1 - f
  d.w[3] = 0.125 * (1.0 + 2.0 * f - q);  // r = 2 - f, outer branch
  return d;
}

// The 4 x 4 x 4 support of a Lagrangian point. weight(i, j, k) is W(x - X) dx^3 for the node
// (first[0] + i, first[1] + j, first[2] + k): the interpolation weight of (A.10) and (A.16)
// directly; spreading (A.14) multiplies it by Delta V / dx^3.
struct DeltaSupport {
  std::array<int, 3> first{0, 0, 0};
  std::array<std::array<double, 4>, 3> w{};  // w[axis][j]
  double weight(int i, int j, int k) const { return w[0][i] * w[1][j] * w[2][k]; }
};

// X in lattice coordinates of a grid whose node (i, j, k) sits at origin + (i, j, k) dx.
// The defaults (dx = 1, origin 0) are the fine level's global node indices.
inline DeltaSupport peskin_support(const Eigen::Vector3d& X, double dx = 1.0,
                                   const Eigen::Vector3d& origin = Eigen::Vector3d::Zero()) {
  DeltaSupport d;
  for (int a = 0; a < 3; ++a) {
    const DeltaSupport1D s = peskin_support_1d((X[a] - origin[a]) / dx);
    d.first[a] = s.first;
    d.w[a] = s.w;
  }
  return d;
}

}  // namespace winglbm::ib
