// Multi-direct forcing's local part (ib/multi_direct_forcing.hpp) with a reducer that does no
// communication: one Lagrangian point in fluid at rest, plain direct forcing (no iteration).
// References written here from the paper's formulas: the 4-point delta of eq. (A.12), so that
// the force spread to a node is g(x) = W(x - X) dV U (eqs. A.13, A.14); the forcing step
// (A.9) changes the node's velocity by g(x); the force on the fluid is -sum_x g(x) = -U dV
// (eq. A.20: the delta weights sum to 1); the power (A.21) is g(X) . u(X) dV with
// u(X) = sum_x W(x - X) g(x).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "winglbm/ib/multi_direct_forcing.hpp"
#include "winglbm/lattice/d3q15.hpp"

using namespace winglbm;

namespace {

double phi(double r) {  // eq. (A.12)
  const double a = std::abs(r);
  if (a <= 1) return (3 - 2 * a + std::sqrt(1 + 4 * a - 4 * a * a)) / 8;
  if (a <= 2) return (5 - 2 * a - std::sqrt(-7 + 12 * a - 4 * a * a)) / 8;
  return 0;
}

TEST(ForcingLocal, DirectForcingOfOnePointInFluidAtRest) {
  const Index3 n{16, 16, 16};
  Field<double> f(d3q15::Q, n);
  for_each_node(Box{{0, 0, 0}, n}, [&](int x, int y, int z) {
    for (int i = 0; i < d3q15::Q; ++i) f(i, x, y, z) = d3q15::E[i];  // p = 1/3, u = 0
  });
  ib::LagrangianPoints pts;
  pts.X.resize(3, 1);
  pts.U.resize(3, 1);
  pts.dV.resize(1);
  pts.local = Eigen::Matrix3Xd::Zero(3, 1);  // size() counts the body-frame points
  pts.X.col(0) = Eigen::Vector3d(7.3, 8.6, 7.9);
  pts.U.col(0) = Eigen::Vector3d(0.01, -0.02, 0.005);
  pts.dV(0) = 0.8;
  int calls = 0;
  const ib::Reducer copy = [&](const double* partial, double* total, int count) {
    ++calls;
    std::copy(partial, partial + count, total);
  };
  ib::MultiDirectForcing<double> forcing(Box{{0, 0, 0}, n}, 0, copy);
  const ib::ForcingResult r = forcing.apply(f, pts);

  const Eigen::Vector3d X = pts.X.col(0), U = pts.U.col(0);
  const double dV = pts.dV(0);
  Eigen::Vector3d u_at_X(0, 0, 0);
  double max_error = 0;
  for_each_node(Box{{0, 0, 0}, n}, [&](int x, int y, int z) {
    const double W = phi(x - X.x()) * phi(y - X.y()) * phi(z - X.z());
    const Eigen::Vector3d g = W * dV * U;  // eq. (A.14) with g(X) = U - 0
    double fi[d3q15::Q];
    for (int i = 0; i < d3q15::Q; ++i) fi[i] = f(i, x, y, z);
    const d3q15::Moments m = d3q15::moments(fi);
    max_error = std::max({max_error, std::abs(m.ux - g.x()), std::abs(m.uy - g.y()),
                          std::abs(m.uz - g.z()), std::abs(m.p - 1.0 / 3)});
    u_at_X += W * g;
  });
  EXPECT_LT(max_error, 1e-15);
  EXPECT_NEAR(r.force.x(), -U.x() * dV, 1e-16);
  EXPECT_NEAR(r.force.y(), -U.y() * dV, 1e-16);
  EXPECT_NEAR(r.force.z(), -U.z() * dV, 1e-16);
  EXPECT_NEAR(r.power, U.dot(u_at_X) * dV, 1e-18);
  EXPECT_NEAR(r.rms_slip, (U - u_at_X).norm(), 1e-16);  // one point: its slip
  // The interpolation of u*, and the interpolation after forcing with the force's sum in it.
  EXPECT_EQ(calls, 2);
}

}  // namespace
