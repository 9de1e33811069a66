#include "winglbm/analysis/qcriterion.hpp"

namespace winglbm {

namespace {

// Q at a node anywhere: central differences where both neighbours are there, one-sided
// second-order ones at the edges of the data.
double q_at(const Field<double>& u, const FaceGhosts& ghost, double h, int x, int y, int z) {
  const Index3 n = u.interior();
  const Index3 p{x, y, z};
  double g[3][3];  // g[i][j] = du_i / dx_j
  for (int j = 0; j < 3; ++j) {
    Index3 lo = p, hi = p, lo2 = p, hi2 = p;
    const bool has_lo = p[j] > 0 || ghost[j][0], has_hi = p[j] < n[j] - 1 || ghost[j][1];
    lo[j] -= 1;
    hi[j] += 1;
    lo2[j] -= 2;
    hi2[j] += 2;
    for (int i = 0; i < 3; ++i) {
      const double c = u(i, x, y, z);
      if (has_lo && has_hi) {
        g[i][j] = (u(i, hi[0], hi[1], hi[2]) - u(i, lo[0], lo[1], lo[2])) / (2 * h);
      } else if (has_hi) {  // (-3 u0 + 4 u1 - u2) / 2h
        g[i][j] = (-3 * c + 4 * u(i, hi[0], hi[1], hi[2]) - u(i, hi2[0], hi2[1], hi2[2])) / (2 * h);
      } else if (has_lo) {
        g[i][j] = (3 * c - 4 * u(i, lo[0], lo[1], lo[2]) + u(i, lo2[0], lo2[1], lo2[2])) / (2 * h);
      } else {
        g[i][j] = 0;
      }
    }
  }
  double tr = 0;  // (du_i/dx_j)(du_j/dx_i)
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) tr += g[i][j] * g[j][i];
  return -tr;  // eq. (13)
}

// store(x, y, z, Q) for every owned node, in for_each_node's order. Where a node has both
// neighbours on every axis (all but the edges of the data) the central differences of q_at
// are taken straight from the components' rows: the same expressions, so the same values,
// without q_at's per-axis tests and index arithmetic.
template <class Store>
void each_q(const Field<double>& u, const FaceGhosts& ghost, double h, Store store) {
  const Index3 n = u.interior();
  const double* c[3] = {u.component(0), u.component(1), u.component(2)};
  const std::int64_t s[3] = {1, u.sy(), u.sz()};
  for (int z = 0; z < n[2]; ++z)
    for (int y = 0; y < n[1]; ++y) {
      const bool inner = (y > 0 || ghost[1][0]) && (y < n[1] - 1 || ghost[1][1]) &&
                         (z > 0 || ghost[2][0]) && (z < n[2] - 1 || ghost[2][1]);
      for (int x = 0; x < n[0]; ++x) {
        if (!inner || !(x > 0 || ghost[0][0]) || !(x < n[0] - 1 || ghost[0][1])) {
          store(x, y, z, q_at(u, ghost, h, x, y, z));
          continue;
        }
        const std::int64_t k = u.index(x, y, z);
        double g[3][3];  // g[i][j] = du_i / dx_j
        for (int j = 0; j < 3; ++j)
          for (int i = 0; i < 3; ++i) g[i][j] = (c[i][k + s[j]] - c[i][k - s[j]]) / (2 * h);
        double tr = 0;
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j) tr += g[i][j] * g[j][i];
        store(x, y, z, -tr);  // eq. (13)
      }
    }
}

}  // namespace

Field<double> q_criterion(const Field<double>& u, const FaceGhosts& ghost, double h) {
  Field<double> q(1, u.interior(), Field<double>::Uninitialised{});  // every owned node written
  each_q(u, ghost, h, [&](int x, int y, int z, double v) { q(0, x, y, z) = v; });
  return q;
}

void q_criterion(const Field<double>& u, const FaceGhosts& ghost, double h, float* out) {
  std::size_t k = 0;
  each_q(u, ghost, h, [&](int, int, int, double v) { out[k++] = float(v); });
}

}  // namespace winglbm
