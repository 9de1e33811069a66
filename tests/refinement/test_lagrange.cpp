// The 1-D interpolation of the coarse-to-fine interface (refinement/lagrange.hpp): weights
// that reproduce every cubic exactly at every fine position of an axis, centred in the
// interior, one-sided next to the walls of a non-periodic axis, wrapped on a periodic one.
// Reference: the cubic polynomials themselves.
#include <gtest/gtest.h>

#include <cmath>

#include "winglbm/refinement/lagrange.hpp"

using namespace winglbm;

namespace {

double cubic(double x, int k) {
  const double a[4][4] = {{1, 0, 0, 0}, {0.3, -2, 0, 0}, {-1, 0.5, 0.25, 0}, {2, -1, 0.1, 0.03}};
  return a[k][0] + a[k][1] * x + a[k][2] * x * x + a[k][3] * x * x * x;
}

}  // namespace

TEST(Lagrange, CentredMidpointWeights) {
  const AxisStencil s = axis_stencil(9, 20, false);
  ASSERT_EQ(s.count, 4);
  EXPECT_EQ(s.node[0], 3);
  EXPECT_EQ(s.node[3], 6);
  const double w[4] = {-1.0 / 16, 9.0 / 16, 9.0 / 16, -1.0 / 16};
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(s.weight[k], w[k], 1e-15);
}

TEST(Lagrange, OneSidedNextToAWall) {
  const AxisStencil lo = axis_stencil(1, 10, false), hi = axis_stencil(17, 10, false);
  const double w[4] = {5.0 / 16, 15.0 / 16, -5.0 / 16, 1.0 / 16};
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(lo.node[k], k);
    EXPECT_NEAR(lo.weight[k], w[k], 1e-15);
    EXPECT_EQ(hi.node[3 - k], 9 - k);
    EXPECT_NEAR(hi.weight[3 - k], w[k], 1e-15);
  }
}

TEST(Lagrange, ExactForCubicsAtEveryFinePositionOfAWalledAxis) {
  const int nc = 9;  // coarse nodes at 0, 2, ..., 16
  for (int k = 0; k < 4; ++k)
    for (int pos = 0; pos <= 2 * (nc - 1); ++pos) {
      const AxisStencil s = axis_stencil(pos, nc, false);
      EXPECT_EQ(s.count, pos % 2 ? 4 : 1);
      double v = 0, wsum = 0;
      for (int m = 0; m < s.count; ++m) {
        ASSERT_GE(s.node[m], 0);
        ASSERT_LT(s.node[m], nc);
        v += s.weight[m] * cubic(2.0 * s.node[m], k);
        wsum += s.weight[m];
      }
      EXPECT_NEAR(v, cubic(pos, k), 1e-12) << "degree " << k << " at " << pos;
      EXPECT_NEAR(wsum, 1.0, 1e-15);
    }
}

TEST(Lagrange, PeriodicAxisWrapsWithTheErrorOfACubic) {
  // A periodic axis of 8 coarse nodes: the stencil of position 1 reaches node 7 (= -1). On
  // smooth periodic data the centred rule's error is f''''(x) 9/24 (nodes at -3, -1, 1, 3).
  const int nc = 8;
  const AxisStencil s = axis_stencil(1, nc, true);
  EXPECT_EQ(s.node[0], nc - 1);
  EXPECT_EQ(s.node[1], 0);
  const AxisStencil t = axis_stencil(1 + 2 * nc, nc, true), u = axis_stencil(-2 * nc + 1, nc, true);
  for (int m = 0; m < 4; ++m) {
    EXPECT_EQ(t.node[m], s.node[m]);
    EXPECT_EQ(u.node[m], s.node[m]);
  }
  const double k = 2 * M_PI / (2 * nc);
  for (int pos = 0; pos < 2 * nc; ++pos) {
    const AxisStencil p = axis_stencil(pos, nc, true);
    double v = 0;
    for (int m = 0; m < p.count; ++m) v += p.weight[m] * std::sin(k * 2 * p.node[m]);
    EXPECT_NEAR(v, std::sin(k * pos), 0.4 * std::pow(k, 4)) << pos;
  }
}
