// Multi-direct forcing (paper Appendix A.3) on a square plate of side L moved face-on through
// fluid at rest. References: the no-slip condition itself (the fluid velocity interpolated at
// the points must equal the prescribed U_k), momentum bookkeeping (the force on the fluid
// equals the momentum it gains, eq. (A.20)), and the same computation on one rank.
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <cstdio>

#include "support/mpi_world.hpp"
#include "winglbm/ib/multi_direct_forcing.hpp"
#include "winglbm/lbm/level.hpp"

using namespace winglbm;

namespace {

using winglbm::test::world_rank;

constexpr int kSide = 12;        // plate side L in cells
constexpr double kSpeed = 0.02;  // plate speed U_ref along x

LevelSpec box(MPI_Comm comm) {
  LevelSpec spec;
  spec.nodes = {40, 28, 28};
  spec.periodic = {true, true, true};
  spec.tau = 0.6;
  int size = 1;
  MPI_Comm_size(comm, &size);
  spec.rank_grid = choose_rank_grid(size, spec.nodes, {0, 0, 0});
  return spec;
}

// n x n points at the centres of an n x n partition of the plate, normal x (DESIGN sec. 2).
ib::LagrangianPoints plate(double x_centre) {
  ib::LagrangianPoints pts;
  const int n = kSide;
  const double h = double(kSide) / n;
  pts.X.resize(3, n * n);
  pts.U.resize(3, n * n);
  pts.dV.resize(n * n);
  pts.local.resize(3, n * n);
  pts.part.assign(std::size_t(n) * n, kinematics::Part::wing0);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int k = j * n + i;
      pts.X.col(k) = Eigen::Vector3d(x_centre, 14 - kSide / 2.0 + (i + 0.5) * h,
                                     14 - kSide / 2.0 + (j + 0.5) * h);
      pts.U.col(k) = Eigen::Vector3d(kSpeed, 0, 0);
      pts.dV(k) = h * h * 1.0;  // S/N dx
    }
  return pts;
}

struct History {
  std::vector<double> fx, power, slip;
  std::size_t shared = 0;  // points reduced over the ranks in the last step's iterations
};

History run(MPI_Comm comm, int iterations, int steps, double x_start = 12.3) {
  Level<double> level(comm, box(comm));
  level.set_equilibrium([](int, int, int) { return d3q15::Moments{1.0 / 3, 0, 0, 0}; });
  ib::MultiDirectForcing<double> ib(level.decomposition(), iterations);
  History h;
  for (int s = 1; s <= steps; ++s) {
    level.step();
    const auto r = ib.apply(level.populations(), plate(x_start + kSpeed * s));
    h.fx.push_back(r.force.x());
    h.power.push_back(r.power);
    h.slip.push_back(r.rms_slip);
  }
  h.shared = ib.shared_points();
  return h;
}

}  // namespace

TEST(MultiDirectForcing, SlipFallsWithIterationsOnAFaceOnPlate) {
  // A plate pushed face-on is the hardest case for the iteration (its slowest mode, the
  // uniform one, contracts by 1 - 3/8 per iteration: sum_j w(r_j)^2 = 3/8 across the plate).
  double slip[6] = {};
  for (int it : {1, 3, 5}) {
    const History h = run(MPI_COMM_WORLD, it, 60);
    double mean = 0;
    for (int s = 30; s < 60; ++s) mean += h.slip[s] / 30;
    slip[it] = mean / kSpeed;
    // A plate pushed forward takes a drag force against its motion, and does work on the fluid.
    EXPECT_LT(h.fx.back(), 0.0);
    EXPECT_GT(h.power.back(), 0.0);
  }
  if (world_rank() == 0)
    std::printf(
        "face-on plate, RMS slip / U_ref: 1 iteration %.2e, 3 iterations %.2e, "
        "5 iterations %.2e\n",
        slip[1], slip[3], slip[5]);
  EXPECT_LT(slip[5], 0.05);
  EXPECT_LT(slip[5], slip[3]);
  EXPECT_LT(slip[3], slip[1]);
}

TEST(MultiDirectForcing, ForceEqualsTheMomentumTheFluidGains) {
  // In a periodic box the only force on the fluid is the immersed boundary's, so its total
  // momentum after each step grows by exactly -F_aero (eq. (A.20), rho = dx = 1).
  Level<double> level(MPI_COMM_WORLD, box(MPI_COMM_WORLD));
  level.set_equilibrium([](int, int, int) { return d3q15::Moments{1.0 / 3, 0, 0, 0}; });
  ib::MultiDirectForcing<double> ib(level.decomposition(), 5);
  auto momentum = [&] {
    double m[3] = {0, 0, 0}, all[3];
    for_each_node(Box{{0, 0, 0}, level.populations().interior()}, [&](int x, int y, int z) {
      const auto mo = level.moments_at(x, y, z);
      m[0] += mo.ux;
      m[1] += mo.uy;
      m[2] += mo.uz;
    });
    MPI_Allreduce(m, all, 3, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
    return Eigen::Vector3d(all[0], all[1], all[2]);
  };
  Eigen::Vector3d impulse(0, 0, 0);
  for (int s = 1; s <= 20; ++s) {
    level.step();
    impulse -= ib.apply(level.populations(), plate(12.3 + kSpeed * s)).force;
  }
  const Eigen::Vector3d gained = momentum();
  EXPECT_NEAR(gained.x(), impulse.x(), 1e-10 * std::abs(impulse.x()));
  EXPECT_GT(impulse.x(), 0.0);
}

// Against one rank: only the points whose supports cross a cut of the rank grid are summed over
// the ranks in the iterations, so each kind is placed. On 2 ranks (the box split in x at 20) the
// plate near x = 12.8 has no shared point and near x = 20.2 only shared ones; on 4 ranks (2 x 2
// x 1: y split at 14 too) the plate's middle rows are shared and the rest not.
TEST(MultiDirectForcing, ForceAndPowerDoNotDependOnTheRanks) {
  const int size = test::world_size();
  for (double x_start : {12.3, 19.7}) {
    const History world = run(MPI_COMM_WORLD, 5, 25, x_start);
    const std::size_t all = std::size_t(kSide) * kSide;
    if (size == 1 || (size == 2 && x_start < 19)) {
      EXPECT_EQ(world.shared, 0u);
    }
    if (size >= 2 && x_start > 19) {
      EXPECT_EQ(world.shared, all);
    }
    if (size == 4 && x_start < 19) {
      EXPECT_GT(world.shared, 0u);
      EXPECT_LT(world.shared, all);
    }
    if (world_rank() != 0) continue;
    const History one = run(MPI_COMM_SELF, 5, 25, x_start);
    for (std::size_t s = 0; s < one.fx.size(); ++s) {
      EXPECT_NEAR(world.fx[s], one.fx[s], 1e-10 * std::abs(one.fx[s])) << x_start << " " << s;
      EXPECT_NEAR(world.power[s], one.power[s], 1e-10 * std::abs(one.power[s]))
          << x_start << " " << s;
      EXPECT_NEAR(world.slip[s], one.slip[s], 1e-10 * std::abs(one.slip[s])) << x_start << " " << s;
    }
  }
}
