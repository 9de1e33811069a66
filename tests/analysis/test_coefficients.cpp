// Coefficients of the paper's section 5 and their per-period means. References: the
// definitions (eqs. 10-12) evaluated by hand, the paper's Table 1 tip speed, and means of
// signals whose period average is known in closed form.
#include <gtest/gtest.h>

#include <cmath>

#include "winglbm/analysis/coefficients.hpp"

using namespace winglbm;

TEST(Coefficients, Definitions) {
  const CoefficientScales s{0.05, 20};
  const Coefficients c = coefficients({-0.3, 0.8, 0.1}, 0.02, s);
  const double q = 0.5 * 0.05 * 0.05 * 2 * 20 * 20;  // 0.5 rho U^2 2 L^2
  EXPECT_NEAR(c.CL, 0.8 / q, 1e-14);
  EXPECT_NEAR(c.CT, -0.3 / q, 1e-14);  // F.e_x: the model is pushed backward
  EXPECT_NEAR(c.CP, 0.02 / (q * 0.05), 1e-14);
}

TEST(Coefficients, DimensionalValuesForAir) {
  const Dimensional air;
  // Re = 100: U = 100 * 1.512e-5 / 0.0181 = 0.08354 m/s
  EXPECT_NEAR(air.U(100), 0.0835359, 1e-6);
  // F = C_L 0.5 rho U^2 2 L^2 with C_L = 1
  EXPECT_NEAR(air.lift_N(1.0, 100), 1.205 * 0.0835359 * 0.0835359 * 0.0181 * 0.0181, 1e-12);
  EXPECT_NEAR(air.power_W(2.0, 100) / air.lift_N(1.0, 100), 2 * air.U(100), 1e-12);
}

TEST(PeriodAverager, MeansOverWholePeriods) {
  // C_L = a + b sin(2 pi t / T) sampled at t = 1 .. T has mean a exactly (the sum of the sine
  // over a whole period of equally spaced samples vanishes).
  const int T = 40;
  PeriodAverager avg(T);
  for (long long t = 1; t <= 3 * T + 7; ++t) {
    const double ph = 2 * M_PI * double(t) / T;
    avg.add(t, {1.5 + 0.7 * std::sin(ph), -0.2 + 0.1 * std::cos(ph), 3.0 + double(t / T)});
  }
  ASSERT_EQ(avg.periods().size(), 3u);
  for (int k = 0; k < 3; ++k) {
    const PeriodMean& m = avg.periods()[k];
    EXPECT_EQ(m.period, k + 1);
    EXPECT_EQ(m.samples, T);
    EXPECT_NEAR(m.CL, 1.5, 1e-13);
    EXPECT_NEAR(m.CT, -0.2, 1e-13);
    // t / T integer division: k for t < kT... and k + 1 at t = (k+1)T: mean 3 + k + 1/T
    EXPECT_NEAR(m.CP, 3.0 + k + 1.0 / T, 1e-13);
    EXPECT_NEAR(m.CPL(), m.CL / m.CP, 1e-15);
  }
}
