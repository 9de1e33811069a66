// The free body's integrator (body/free_body.hpp) against closed-form motions.
#include <gtest/gtest.h>

#include <cmath>

#include "winglbm/body/free_body.hpp"

namespace {

using winglbm::body::FreeBody;
using winglbm::body::FreeBodyParams;
using winglbm::body::Vec3;
using winglbm::kinematics::BodyState;

constexpr double kPi = 3.14159265358979323846;

// Reference: with no force the body falls on the parabola X(t) = X0 + V0 t - G t^2/2 e_y,
// which AB2 + trapezoid reproduce exactly (the velocity is linear in t).
TEST(FreeBody, FallsOnTheExactParabolaWithoutForce) {
  const double G = 1.7e-5;
  BodyState s0;
  s0.centre = Vec3(100, 200, 50);
  s0.velocity = Vec3(0.01, 0.02, -0.003);
  FreeBody body(FreeBodyParams{2.5, G}, s0);
  for (int n = 1; n <= 5000; ++n) {
    body.record_force(Vec3::Zero());
    body.advance();
    const Vec3 exact = s0.centre + s0.velocity * n - Vec3(0, 0.5 * G * n * n, 0);
    ASSERT_NEAR((body.state().centre - exact).norm(), 0.0, 1e-10 * exact.norm()) << n;
    ASSERT_NEAR(body.state().velocity.y(), s0.velocity.y() - G * n, 1e-14);
  }
}

// Reference: under F(t) the exact motion is the double integral of F / M. The steps per time
// scale S play the part of 1 / dt: the error relative to the displacement scale must fall as
// S^-2 (second order). Two forces: linear in time, and a sine.
double relative_error(int S, bool sine) {
  const double M = 3.0, A = 1e-3;  // F = M A f(t / S)
  auto force = [&](double t) {
    return sine ? M * A * std::sin(2 * kPi * t / S) : M * A * (1 + 2 * t / S);
  };
  auto exact_x = [&](double t) {  // X(0) = 0, V(0) = 0
    if (sine) {
      const double w = 2 * kPi / S;
      return A / w * (t - std::sin(w * t) / w);
    }
    return A * (t * t / 2 + t * t * t / (3.0 * S));
  };
  FreeBody body(FreeBodyParams{M, 0.0}, BodyState{});
  for (int n = 0; n < S; ++n) {
    body.record_force(Vec3(force(n), 0, 0));
    body.advance();
  }
  const double scale = A * double(S) * S;
  return std::abs(body.state().centre.x() - exact_x(S)) / scale;
}

TEST(FreeBody, SecondOrderUnderASmoothForce) {
  for (bool sine : {false, true}) {
    const double e1 = relative_error(100, sine), e2 = relative_error(200, sine),
                 e3 = relative_error(400, sine);
    const double order1 = std::log2(e1 / e2), order2 = std::log2(e2 / e3);
    EXPECT_GT(order1, 1.8) << (sine ? "sine" : "linear") << " e " << e1 << " " << e2;
    EXPECT_LT(order1, 2.3) << (sine ? "sine" : "linear");
    EXPECT_GT(order2, 1.8) << (sine ? "sine" : "linear") << " e " << e2 << " " << e3;
    EXPECT_LT(order2, 2.3) << (sine ? "sine" : "linear");
    EXPECT_LT(e3, 1e-4);
  }
}

// The force history is what a checkpoint needs: a body restored from (state, history)
// continues exactly as the one that was not interrupted.
TEST(FreeBody, RestoredBodyContinuesBitwise) {
  FreeBody a(FreeBodyParams{2.0, 1e-5}, BodyState{});
  for (int n = 0; n < 10; ++n) {
    a.record_force(Vec3(1e-4 * n, 2e-4 * std::sin(n), 0));
    a.advance();
  }
  FreeBody b(a.params(), BodyState{});
  b.restore(a.state(), a.history());
  for (int n = 10; n < 20; ++n) {
    const Vec3 F(1e-4 * n, 2e-4 * std::sin(n), 0);
    a.record_force(F);
    b.record_force(F);
    a.advance();
    b.advance();
  }
  EXPECT_EQ(a.state().centre, b.state().centre);
  EXPECT_EQ(a.state().velocity, b.state().velocity);
}

// The virtual mass of a body with volume (the falling sphere): at terminal velocity, the force
// balancing the weight, the body moves on exactly as without it; under a constant net force
// the acceleration reaches F / M - G geometrically, by the factor m_v / (M + m_v) per step.
TEST(FreeBody, VirtualMassLeavesTerminalVelocityAndSteadyAccelerationExact) {
  const double M = 2.0, G = 1e-4, mv = 6.0;
  BodyState s0;
  s0.velocity = Vec3(0, -0.04, 0);
  const Vec3 weight(0, M * G, 0);
  FreeBody steady(FreeBodyParams{M, G, mv}, s0, {weight, weight, 2, Vec3::Zero()});
  for (int n = 1; n <= 100; ++n) {
    steady.record_force(weight);
    steady.advance();
  }
  EXPECT_EQ(steady.state().velocity, s0.velocity);

  const Vec3 F(3e-4, 0, 0);
  FreeBody pushed(FreeBodyParams{M, G, mv}, BodyState{}, FreeBody::at_rest());
  const double r = mv / (M + mv);
  for (int n = 1; n <= 200; ++n) {
    pushed.record_force(F);
    pushed.advance();
    // From the second step on the AB2 force is F; the first is Euler on F^0 = 0 (at rest).
    if (n >= 2) {
      const Vec3 a = F / M - Vec3(0, G, 0);
      const Vec3 dv = pushed.history().dv;
      ASSERT_NEAR((dv - a).norm(), 0.0, 2 * std::pow(r, n - 1) * a.norm() + 1e-15) << n;
    }
  }
}

}  // namespace
