// The sign of the thrust coefficient from first principles: a flat plate (normal x) moved at
// constant speed in -x through still fluid feels the fluid's drag in +x, so the force on the
// model (A.20) has F_x > 0 and C_T = F.e_x / (0.5 rho U^2 2 L^2) > 0: thrust is the forward
// force (x forward, eq. 14, figure 13). The plate moves with the translating body's kinematics.
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <cstdio>

#include "support/mpi_world.hpp"
#include "winglbm/analysis/coefficients.hpp"
#include "winglbm/ib/multi_direct_forcing.hpp"
#include "winglbm/kinematics/translating.hpp"
#include "winglbm/lbm/level.hpp"

using namespace winglbm;

TEST(ThrustSign, PlateMovedBackwardFeelsForwardForce) {
  const int L = 8;
  LevelSpec spec;
  spec.nodes = {40, 24, 24};
  spec.tau = 0.8;
  spec.rank_grid = choose_rank_grid(test::world_size(), spec.nodes, {0, 0, 0});
  Level<double> level(MPI_COMM_WORLD, spec);
  level.set_equilibrium([](int, int, int) { return d3q15::Moments{1.0 / 3, 0, 0, 0}; });

  const double U = 0.05;
  const kinematics::TranslatingKinematics body({24.3, 12.1, 11.9}, {-U, 0, 0});
  ib::LagrangianPoints plate;  // L x L points in the y-z plane, spacing 1, Delta V = 1
  plate.X.resize(3, L * L);
  plate.U.resize(3, L * L);
  plate.local.resize(3, L * L);
  plate.dV = Eigen::VectorXd::Ones(L * L);
  plate.part.assign(std::size_t(L * L), ib::Part::wing0);
  for (int j = 0; j < L; ++j)
    for (int i = 0; i < L; ++i)
      plate.local.col(i + L * j) = Eigen::Vector3d(0, i + 0.5 - L / 2.0, j + 0.5 - L / 2.0);

  ib::MultiDirectForcing<double> ib(level.decomposition(), 5);
  const CoefficientScales scales{U, double(L)};
  for (int step = 1; step <= 60; ++step) {
    level.step();
    const kinematics::BodyState s = body.body(step);
    for (int k = 0; k < L * L; ++k) {
      plate.X.col(k) = s.centre + plate.local.col(k);
      plate.U.col(k) = s.velocity;
    }
    const ib::ForcingResult r = ib.apply(level.populations(), plate);
    const Coefficients c = coefficients({r.force.x(), r.force.y(), r.force.z()}, r.power, scales);
    ASSERT_GT(r.force.x(), 0.0) << "step " << step;
    ASSERT_GT(c.CT, 0.0) << "step " << step;
    // Re = U L / nu = 4 and 11 % blockage: C_D = F / (0.5 rho U^2 L^2) = 2 C_T of order ten;
    // a wrong scale shows here.
    if (step == 60) {
      if (test::world_rank() == 0)
        std::printf("plate moved in -x: F_x %.4g, C_T %.4g\n", r.force.x(), c.CT);
      EXPECT_GT(2 * c.CT, 0.5);  // C_D = F / (0.5 rho U^2 L^2) = 2 C_T
      EXPECT_LT(2 * c.CT, 100.0);
    }
    EXPECT_LT(std::abs(c.CL), 0.01 * c.CT);  // nothing lifts a plate moved along its normal
  }
}
