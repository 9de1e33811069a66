// Q-criterion (paper eq. (13), Q = -du_i/dx_j du_j/dx_i) against closed forms:
// solid-body rotation of rate W gives Q = 2 W^2 (vorticity 2W, no strain); a pure strain
// u = (a x, -a y, 0) gives Q = -2 a^2; both are linear, so the differences are exact there,
// walls and rank boundaries included. A smooth non-linear field checks second-order
// convergence against its analytic Q.
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <functional>

#include "winglbm/analysis/qcriterion.hpp"
#include "winglbm/parallel/face_exchange.hpp"

using namespace winglbm;

namespace {

using VelocityFn = std::function<std::array<double, 3>(double, double, double)>;

// Max |Q - exact| over all nodes of all ranks, on n^3 nodes of spacing h, non-periodic.
double max_q_error(int n, double h, const VelocityFn& u_of,
                   const std::function<double(double, double, double)>& q_of) {
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  const Index3 nodes{n, n, n};
  Decomposition dec(MPI_COMM_WORLD, nodes, {false, false, false},
                    choose_rank_grid(size, nodes, {0, 0, 0}, 3));
  const Index3 local{dec.box.size(0), dec.box.size(1), dec.box.size(2)};
  Field<double> u(3, local);
  auto pos = [&](int a, int i) { return (dec.box.lo[a] + i) * h; };
  for_each_node(Box{{0, 0, 0}, local}, [&](int x, int y, int z) {
    const auto v = u_of(pos(0, x), pos(1, y), pos(2, z));
    for (int c = 0; c < 3; ++c) u(c, x, y, z) = v[c];
  });
  const FaceExchange faces(dec);
  faces.exchange(u);
  const Field<double> q = q_criterion(u, faces.neighbours(), h);
  double err = 0;
  for_each_node(Box{{0, 0, 0}, local}, [&](int x, int y, int z) {
    err = std::max(err, std::abs(q(0, x, y, z) - q_of(pos(0, x), pos(1, y), pos(2, z))));
  });
  double all = 0;
  MPI_Allreduce(&err, &all, 1, MPI_DOUBLE, MPI_MAX, dec.comm);
  return all;
}

}  // namespace

TEST(QCriterion, SolidBodyRotationGivesTwiceRateSquared) {
  const double w = 0.03;
  const double err = max_q_error(
      12, 1.0,
      [&](double x, double y, double) {
        return std::array<double, 3>{-w * y, w * x, 0};
      },
      [&](double, double, double) { return 2 * w * w; });
  EXPECT_LT(err, 1e-15);
}

TEST(QCriterion, PureStrainIsNegative) {
  const double a = 0.02;
  const double err = max_q_error(
      10, 2.0,
      [&](double x, double y, double) {
        return std::array<double, 3>{a * x, -a * y, 0};
      },
      [&](double, double, double) { return -2 * a * a; });
  EXPECT_LT(err, 1e-15);
}

TEST(QCriterion, SecondOrderOnANonLinearField) {
  // u = (sin x cos y, -cos x sin y, 0) * sin z / ... : take the 2-D Taylor-Green cell with a
  // z modulation; Q by hand: g = [[cx cy sz, -sx sy sz, sx cy cz], [sx sy sz, -cx cy sz,
  // -cx sy cz], [0, 0, 0]] (s = sin, c = cos), Q = -(g00^2 + g11^2 + 2 g01 g10)
  // (g20 = g21 = g22 = 0, so the terms with g02, g12 vanish in the trace).
  auto u_of = [](double x, double y, double z) {
    return std::array<double, 3>{std::sin(x) * std::cos(y) * std::sin(z),
                                 -std::cos(x) * std::sin(y) * std::sin(z), 0.0};
  };
  auto q_of = [](double x, double y, double z) {
    const double g00 = std::cos(x) * std::cos(y) * std::sin(z);
    const double g01 = -std::sin(x) * std::sin(y) * std::sin(z);
    const double g10 = std::sin(x) * std::sin(y) * std::sin(z);
    const double g11 = -std::cos(x) * std::cos(y) * std::sin(z);
    return -(g00 * g00 + g11 * g11 + 2 * g01 * g10);
  };
  // The box [0, 3] sampled with 16 and 31 nodes: h halves.
  const double e1 = max_q_error(16, 3.0 / 15, u_of, q_of);
  const double e2 = max_q_error(31, 3.0 / 30, u_of, q_of);
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank == 0)
    std::printf("Q max error: h=%.3f %.3e, h=%.3f %.3e, order %.2f\n", 0.2, e1, 0.1, e2,
                std::log2(e1 / e2));
  EXPECT_GT(e1 / e2, 3.5);
}
