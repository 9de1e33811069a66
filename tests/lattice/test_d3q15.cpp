// The D3Q15 lattice against its defining properties (paper eq. (A.2), (A.4)-(A.6)): the
// reference values are the closed-form isotropy identities of a lattice that recovers the
// Navier-Stokes equations (e.g. Krueger et al., The Lattice Boltzmann Method, 2017, sec. 3.4),
// not anything computed by winglbm.
#include <gtest/gtest.h>

#include "winglbm/lattice/d3q15.hpp"

using namespace winglbm::d3q15;

namespace {
int delta(int a, int b) { return a == b ? 1 : 0; }
}  // namespace

TEST(D3Q15, VelocitiesAreThePapersColumns) {
  // eq. (A.2), column by column: rest, 6 axis directions, 8 cube diagonals.
  const int paper[3][15] = {{0, 1, 0, 0, -1, 0, 0, 1, -1, 1, 1, -1, 1, -1, -1},
                            {0, 0, 1, 0, 0, -1, 0, 1, 1, -1, 1, -1, -1, 1, -1},
                            {0, 0, 0, 1, 0, 0, -1, 1, 1, 1, -1, -1, -1, -1, 1}};
  for (int i = 0; i < Q; ++i)
    for (int a = 0; a < 3; ++a) EXPECT_EQ(c(i, a), paper[a][i]) << "i=" << i;
}

TEST(D3Q15, OppositeReversesTheVelocity) {
  for (int i = 0; i < Q; ++i) {
    for (int a = 0; a < 3; ++a) EXPECT_EQ(c(opposite[i], a), -c(i, a));
    EXPECT_EQ(opposite[opposite[i]], i);
  }
}

TEST(D3Q15, WeightsSumToOne) {
  double s = 0;
  for (int i = 0; i < Q; ++i) s += E[i];
  EXPECT_NEAR(s, 1.0, 1e-15);
}

TEST(D3Q15, MomentIdentitiesUpToFourthOrder) {
  for (int a = 0; a < 3; ++a) {
    double m1 = 0;
    for (int i = 0; i < Q; ++i) m1 += E[i] * c(i, a);
    EXPECT_NEAR(m1, 0.0, 1e-15);
    for (int b = 0; b < 3; ++b) {
      double m2 = 0;
      for (int i = 0; i < Q; ++i) m2 += E[i] * c(i, a) * c(i, b);
      EXPECT_NEAR(m2, delta(a, b) / 3.0, 1e-15);  // c_s^2 = 1/3
      for (int g = 0; g < 3; ++g) {
        double m3 = 0;
        for (int i = 0; i < Q; ++i) m3 += E[i] * c(i, a) * c(i, b) * c(i, g);
        EXPECT_NEAR(m3, 0.0, 1e-15);
        for (int d = 0; d < 3; ++d) {
          double m4 = 0;
          for (int i = 0; i < Q; ++i) m4 += E[i] * c(i, a) * c(i, b) * c(i, g) * c(i, d);
          const double iso =
              (delta(a, b) * delta(g, d) + delta(a, g) * delta(b, d) + delta(a, d) * delta(b, g)) /
              9.0;
          EXPECT_NEAR(m4, iso, 1e-15) << a << b << g << d;
        }
      }
    }
  }
}

TEST(D3Q15, EquilibriumMoments) {
  const double p = 0.34, u[3] = {0.031, -0.047, 0.012};
  double s = 0, m1[3] = {0, 0, 0}, m2[3][3] = {};
  for (int i = 0; i < Q; ++i) {
    const double f = equilibrium<double>(i, p, u[0], u[1], u[2]);
    s += f;
    for (int a = 0; a < 3; ++a) {
      m1[a] += c(i, a) * f;
      for (int b = 0; b < 3; ++b) m2[a][b] += c(i, a) * c(i, b) * f;
    }
  }
  EXPECT_NEAR(s, 3 * p, 1e-15);  // so that eq. (A.5) returns p
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(m1[a], u[a], 1e-15);  // eq. (A.6)
    for (int b = 0; b < 3; ++b) EXPECT_NEAR(m2[a][b], p * delta(a, b) + u[a] * u[b], 1e-15);
  }
  const Moments m = [&] {
    double f[Q];
    for (int i = 0; i < Q; ++i) f[i] = equilibrium<double>(i, p, u[0], u[1], u[2]);
    return moments(f);
  }();
  EXPECT_NEAR(m.p, p, 1e-15);
  EXPECT_NEAR(m.uy, u[1], 1e-15);
}

TEST(D3Q15, ForcingStepChangesVelocityByG) {
  // eq. (A.9): f_i += 3 E_i c_i . g changes u by g (dx = 1) and leaves p.
  double f[Q];
  for (int i = 0; i < Q; ++i) f[i] = equilibrium<double>(i, 1.0 / 3, 0.01, 0.0, -0.02);
  add_force(f, 1e-3, -2e-3, 5e-4);
  const Moments m = moments(f);
  EXPECT_NEAR(m.p, 1.0 / 3, 1e-15);
  EXPECT_NEAR(m.ux, 0.011, 1e-15);
  EXPECT_NEAR(m.uy, -0.002, 1e-15);
  EXPECT_NEAR(m.uz, -0.0195, 1e-15);
}
