#include "winglbm/refinement/restriction.hpp"

#include "winglbm/refinement/interface_plan.hpp"

namespace winglbm {

Index3 twin_of(const BlockGeometry& block, const Index3& c) {
  Index3 q;
  for (int a = 0; a < 3; ++a) q[a] = block.fine_index(a, 2 * c[a]);
  return q;
}

namespace {
constexpr double w1[3] = {0.25, 0.5, 0.25};  // full weighting along one axis
}  // namespace

std::vector<StencilNode> full_weighting_stencil(const BlockGeometry& block, const Index3& q) {
  const Index3 nf = block.fine_nodes();
  std::array<bool, 3> periodic;
  for (int a = 0; a < 3; ++a) periodic[a] = block.faces[a][0] == FaceKind::periodic;
  std::vector<StencilNode> stencil;
  double total = 0;
  // Interface faces are >= 2 nodes away from a twin; beyond a wall face neighbours are missing.
  for_each_neighbour(q, nf, periodic, [&](const Index3& m, int dx, int dy, int dz) {
    const double w = w1[dx + 1] * w1[dy + 1] * w1[dz + 1];
    stencil.push_back({linear_index(m, nf), w});
    total += w;
  });
  for (StencilNode& e : stencil) e.weight /= total;
  return stencil;
}

std::array<AxisStencil, 3> full_weighting_axes(const BlockGeometry& block, const Index3& q) {
  const Index3 nf = block.fine_nodes();
  std::array<AxisStencil, 3> axes;
  for (int a = 0; a < 3; ++a) {
    AxisStencil& s = axes[a];
    const bool periodic = block.faces[a][0] == FaceKind::periodic;
    double total = 0;
    for (int d = -1; d <= 1; ++d) {
      int m = q[a] + d;
      if (periodic)
        m = (m + nf[a]) % nf[a];
      else if (m < 0 || m >= nf[a])
        continue;
      s.node[std::size_t(s.count)] = m;
      s.weight[std::size_t(s.count++)] = w1[d + 1];
      total += w1[d + 1];
    }
    for (int k = 0; k < s.count; ++k) s.weight[std::size_t(k)] /= total;
  }
  return axes;
}

}  // namespace winglbm
