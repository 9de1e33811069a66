#include "winglbm/refinement/prolongation.hpp"

#include <array>

#include "winglbm/refinement/interface_plan.hpp"
#include "winglbm/refinement/lagrange.hpp"

namespace winglbm {

void append_prolongation_stencil(const BlockGeometry& block, const Index3& pos,
                                 std::vector<StencilNode>& stencil) {
  const Index3 nc = block.coarse_nodes();
  std::array<AxisStencil, 3> s;
  for (int a = 0; a < 3; ++a) s[a] = axis_stencil(pos[a], nc[a], block.periodic[a]);
  for (int k = 0; k < s[2].count; ++k)
    for (int j = 0; j < s[1].count; ++j)
      for (int i = 0; i < s[0].count; ++i)
        stencil.push_back({linear_index({s[0].node[i], s[1].node[j], s[2].node[k]}, nc),
                           s[0].weight[i] * s[1].weight[j] * s[2].weight[k]});
}

TimeWeights time_weights(TimeInterpolation time, int substep, int coarse_times) {
  TimeWeights w;
  if (substep != 1) return w;  // t + 2: I(t+2) itself
  if (time == TimeInterpolation::quadratic && coarse_times >= 2) {
    w.previous = -1.0 / 8;
    w.current = 3.0 / 4;
    w.next = 3.0 / 8;
  } else {
    w.current = 0.5;
    w.next = 0.5;
  }
  return w;
}

}  // namespace winglbm
