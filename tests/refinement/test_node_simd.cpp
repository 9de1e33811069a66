// The SIMD helpers of the grid interface (refinement/node_simd.hpp) against their scalar
// definitions: the in-register transpose is the matrix transpose, the block load gives the
// node's 15 values and a zero, and an interpolation summed on whole vectors of a node's values
// (CoarseToFine::complete) is bitwise Prolongation::interpolate_space, the scalar reference
// (the same products and sums per value, so the same roundings).
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <vector>

#include "winglbm/refinement/node_simd.hpp"
#include "winglbm/refinement/prolongation.hpp"

using namespace winglbm;
using namespace winglbm::node_simd;

namespace {

double value(int i, int l) { return 100.0 * i + l + 0.5; }

}  // namespace

TEST(NodeSimd, TransposeIsTheMatrixTranspose) {
  Vec a[lanes];
  for (int i = 0; i < lanes; ++i)
    for (int l = 0; l < lanes; ++l) a[i][l] = value(i, l);
  transpose(a);
  for (int i = 0; i < lanes; ++i)
    for (int l = 0; l < lanes; ++l) EXPECT_EQ(a[l][i], value(i, l)) << "i " << i << " l " << l;
}

TEST(NodeSimd, ToNodesAndBackToLanes) {
  Vec c[node_values];
  for (int i = 0; i < node_values; ++i)
    for (int l = 0; l < lanes; ++l) c[i][l] = value(i, l);
  Vec nodes[lanes][node_blocks];
  to_nodes(c, nodes);
  for (int l = 0; l < lanes; ++l)
    for (int i = 0; i < node_values; ++i)
      EXPECT_EQ(nodes[l][i / lanes][i % lanes], value(i, l)) << "i " << i << " l " << l;
  Vec back[node_values];
  to_lanes(nodes, back);
  for (int i = 0; i < node_values; ++i)
    for (int l = 0; l < lanes; ++l) EXPECT_EQ(back[i][l], value(i, l));
}

template <class T>
void expect_blocks_are_the_values() {
  // Two nodes' values back to back: the second node's first value must not leak into the
  // first node's last block.
  std::vector<T> v(2 * d3q15::Q);
  for (std::size_t k = 0; k < v.size(); ++k) v[k] = T(k + 1);
  for (int b = 0; b < node_blocks; ++b) {
    const Vec x = load_node_block(v.data(), b);
    for (int j = 0; j < lanes; ++j) {
      const int i = b * lanes + j;
      EXPECT_EQ(x[j], i < d3q15::Q ? double(v[i]) : 0.0) << "value " << i;
    }
  }
}

TEST(NodeSimd, BlockLoadGivesTheFifteenValuesAndAZero) {
  expect_blocks_are_the_values<double>();
  expect_blocks_are_the_values<float>();
}

TEST(NodeSimd, VectorInterpolationIsBitwiseTheScalarOne) {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> u(-1, 1);
  const int coarse_nodes = 40;
  std::vector<double> values(coarse_nodes * d3q15::Q);
  for (double& x : values) x = 1.0 / 9 + 0.01 * u(random);
  // Stencils of 1, 4 and 16 nodes with cubic-Lagrange-like weights.
  for (int size : {1, 4, 16}) {
    std::vector<StencilNode> stencil;
    for (int k = 0; k < size; ++k)
      stencil.push_back({std::int64_t(random() % coarse_nodes), u(random)});
    double reference[d3q15::Q];
    Prolongation::interpolate_space(stencil.data(), stencil.data() + stencil.size(), values.data(),
                                    reference);
    Vec I[node_blocks] = {};
    for (const StencilNode& e : stencil)
      for (int b = 0; b < node_blocks; ++b)
        I[b] += e.weight * load_node_block(values.data() + e.node * d3q15::Q, b);
    for (int i = 0; i < d3q15::Q; ++i)
      EXPECT_EQ(I[i / lanes][i % lanes], reference[i]) << size << " nodes, value " << i;
  }
}
