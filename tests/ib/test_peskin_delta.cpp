// Peskin's 4-point delta (paper eqs. (A.11), (A.12)) against the properties it was built to
// have (Peskin, Acta Numerica 11, 2002, section 6): the reference values are those analytic
// identities and closed-form values of (A.12), nothing computed by winglbm.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "winglbm/ib/peskin_delta.hpp"

using Eigen::Vector3d;
using winglbm::ib::peskin_delta4;
using winglbm::ib::peskin_support;
using winglbm::ib::peskin_support_1d;
using winglbm::ib::peskin_W;

namespace {

// Random lattice positions, fractional parts spread over [0, 1) and far from the origin, as
// the fine block's node indices are.
std::vector<Vector3d> random_points(int count, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Vector3d> xs;
  for (int i = 0; i < count; ++i)
    xs.emplace_back(37.0 + 50 * u(gen), 5.0 + u(gen), 81 + 9 * u(gen));
  return xs;
}

}  // namespace

TEST(PeskinDelta4, ClosedFormValues) {
  // (A.12) at r = 0, 1/2, 1, 3/2, 2 by hand.
  EXPECT_DOUBLE_EQ(peskin_delta4(0.0), 0.5);
  EXPECT_DOUBLE_EQ(peskin_delta4(0.5), (2.0 + std::sqrt(2.0)) / 8.0);
  EXPECT_DOUBLE_EQ(peskin_delta4(1.0), 0.25);
  EXPECT_DOUBLE_EQ(peskin_delta4(1.5), (2.0 - std::sqrt(2.0)) / 8.0);
  EXPECT_DOUBLE_EQ(peskin_delta4(2.0), 0.0);
  EXPECT_EQ(peskin_delta4(2.0001), 0.0);
  EXPECT_EQ(peskin_delta4(-7.0), 0.0);
}

TEST(PeskinDelta4, EvenAndContinuousAtOneAndTwo) {
  for (double r : {0.1, 0.7, 1.0, 1.3, 1.9, 2.5}) EXPECT_EQ(peskin_delta4(-r), peskin_delta4(r));
  // Both branches of (A.12) give 1/4 at |r| = 1, and the outer one 0 at |r| = 2; the
  // function is continuous there (the jump is round-off of a sqrt of slope 1).
  const double e = 1e-10;
  EXPECT_NEAR(peskin_delta4(1.0 - e), peskin_delta4(1.0 + e), 1e-9);
  EXPECT_NEAR(peskin_delta4(-1.0 - e), peskin_delta4(-1.0 + e), 1e-9);
  EXPECT_NEAR(peskin_delta4(2.0 - e), 0.0, 1e-9);
  EXPECT_NEAR(peskin_delta4(-2.0 + e), 0.0, 1e-9);
}

TEST(PeskinDelta4, SupportHelperMatchesDirectEvaluation) {
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> u(-20.0, 20.0);
  for (int n = 0; n < 2000; ++n) {
    const double s = u(gen);
    const auto d = peskin_support_1d(s);
    for (int j = 0; j < 4; ++j) EXPECT_NEAR(d.w[j], peskin_delta4(d.first + j - s), 1e-15);
    // Nodes just outside the 4-node window carry no weight.
    EXPECT_EQ(peskin_delta4(d.first - 1 - s), 0.0);
    EXPECT_EQ(peskin_delta4(d.first + 4 - s), 0.0);
  }
  // On a node the window is centred on it, with zero weight at r = 2.
  const auto d = peskin_support_1d(5.0);
  EXPECT_EQ(d.first, 4);
  EXPECT_DOUBLE_EQ(d.w[0], 0.25);
  EXPECT_DOUBLE_EQ(d.w[1], 0.5);
  EXPECT_DOUBLE_EQ(d.w[2], 0.25);
  EXPECT_DOUBLE_EQ(d.w[3], 0.0);
}

TEST(PeskinDelta4, EvenAndOddNodesEachCarryOneHalf) {
  // Peskin's even-odd condition: sum_{j even} w(r - j) = sum_{j odd} w(r - j) = 1/2.
  for (double f = 0.0; f < 1.0; f += 1.0 / 64) {
    const auto d = peskin_support_1d(10.0 + f);
    EXPECT_NEAR(d.w[0] + d.w[2], 0.5, 1e-15) << "f=" << f;
    EXPECT_NEAR(d.w[1] + d.w[3], 0.5, 1e-15) << "f=" << f;
  }
}

TEST(PeskinDelta4, SumOfSquaresIsThreeEighths) {
  // Peskin's quadratic condition sum_j w(r - j)^2 = 3/8, which fixes the 4-point function.
  for (double f = 0.0; f < 1.0; f += 1.0 / 64) {
    const auto d = peskin_support_1d(-3.0 + f);
    double s = 0;
    for (double w : d.w) s += w * w;
    EXPECT_NEAR(s, 0.375, 1e-15) << "f=" << f;
  }
}

TEST(PeskinDelta4, SecondMomentIsNotConstant) {
  // The standard 4-point function has no second-moment condition: sum_j (j - s)^2 w(j - s)
  // is 1/2 on a node and (5 - 2 sqrt 2) / 4 half-way between nodes (by hand from (A.12)).
  // Recorded here so nobody relies on it.
  auto m2 = [](double s) {
    const auto d = peskin_support_1d(s);
    double m = 0;
    for (int j = 0; j < 4; ++j) m += (d.first + j - s) * (d.first + j - s) * d.w[j];
    return m;
  };
  EXPECT_NEAR(m2(3.0), 0.5, 1e-15);
  EXPECT_NEAR(m2(3.5), (5.0 - 2.0 * std::sqrt(2.0)) / 4.0, 1e-15);
}

TEST(PeskinDelta4, PartitionOfUnityAndZeroFirstMomentIn3D) {
  // sum_x W(x - X) dx^3 = 1 and sum_x (x - X) W(x - X) dx^3 = 0 for any X, evaluated with
  // (A.11) directly over a window wider than the support (so the helper is not trusted).
  for (double dx : {1.0, 0.37}) {
    const Vector3d origin(0.25, -3.0, 1.5);
    for (const Vector3d& p : random_points(200, 11)) {
      const Vector3d X = origin + dx * p;
      double sum = 0;
      Vector3d m1 = Vector3d::Zero();
      const int i0 = static_cast<int>(std::floor(p.x())) - 3;
      const int j0 = static_cast<int>(std::floor(p.y())) - 3;
      const int k0 = static_cast<int>(std::floor(p.z())) - 3;
      for (int k = k0; k < k0 + 8; ++k)
        for (int j = j0; j < j0 + 8; ++j)
          for (int i = i0; i < i0 + 8; ++i) {
            const Vector3d x = origin + dx * Vector3d(i, j, k);
            const double w = peskin_W(x - X, dx) * dx * dx * dx;
            sum += w;
            m1 += (x - X) * w;
          }
      EXPECT_NEAR(sum, 1.0, 1e-13) << "dx=" << dx;
      EXPECT_LT(m1.norm(), 1e-12 * dx) << "dx=" << dx;
    }
  }
}

TEST(PeskinDelta4, SupportWeightsSumToOneWithZeroFirstMoment) {
  for (const Vector3d& X : random_points(500, 3)) {
    const auto d = peskin_support(X);
    double sum = 0;
    Vector3d m1 = Vector3d::Zero();
    for (int k = 0; k < 4; ++k)
      for (int j = 0; j < 4; ++j)
        for (int i = 0; i < 4; ++i) {
          const Vector3d x(d.first[0] + i, d.first[1] + j, d.first[2] + k);
          sum += d.weight(i, j, k);
          m1 += (x - X) * d.weight(i, j, k);
          EXPECT_NEAR(d.weight(i, j, k), peskin_W(x - X), 1e-15);
        }
    EXPECT_NEAR(sum, 1.0, 1e-14);
    EXPECT_LT(m1.norm(), 1e-13);
  }
}

TEST(PeskinDelta4, InterpolatesALinearFieldExactly) {
  // u(x) = a + B x: (A.10) reproduces u(X) because the weights sum to 1 and have zero first
  // moment. Also on a grid with dx != 1 and an offset origin.
  const Vector3d a(0.3, -1.2, 2.0);
  Eigen::Matrix3d B;
  B << 0.5, -0.25, 1.0, 2.0, 0.1, -0.7, -1.5, 0.4, 0.9;
  for (double dx : {1.0, 0.5}) {
    const Vector3d origin(-1.0, 2.0, 0.125);
    for (const Vector3d& p : random_points(300, 5)) {
      const Vector3d X = origin + dx * p;
      const auto d = peskin_support(X, dx, origin);
      Vector3d u = Vector3d::Zero();
      for (int k = 0; k < 4; ++k)
        for (int j = 0; j < 4; ++j)
          for (int i = 0; i < 4; ++i) {
            const Vector3d x =
                origin + dx * Vector3d(d.first[0] + i, d.first[1] + j, d.first[2] + k);
            u += (a + B * x) * d.weight(i, j, k);
          }
      const Vector3d exact = a + B * X;
      EXPECT_LT((u - exact).norm(), 1e-12 * exact.norm()) << "dx=" << dx;
    }
  }
}
