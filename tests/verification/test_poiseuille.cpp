// Plane Poiseuille flow between the two z walls, driven by a uniform body force g along x:
// the analytic steady profile is u_x(z) = g / (2 nu) z (h - z) with the walls on the nodes
// z = 0 and z = h (bounce-back plus slip-cancelling force, paper Appendix A.4).
// Reference: the exact Navier-Stokes solution; the test asks for < 1 % relative L2 error at
// h = 16 and second-order convergence (error ratio >= 3.5 from h = 16 to h = 32).
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>

#include "support/gather.hpp"
#include "winglbm/lbm/level.hpp"

using namespace winglbm;

namespace {

double poiseuille_error(int h, double tau) {
  const double nu = (tau - 0.5) / 3.0, u_max = 0.05;
  LevelSpec spec;
  spec.nodes = {4, 4, h + 1};
  spec.periodic = {true, true, false};
  spec.tau = tau;
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  spec.rank_grid = choose_rank_grid(size, spec.nodes, {1, 1, 0});
  spec.body_force = {8.0 * nu * u_max / (h * h), 0.0, 0.0};
  Level<double> level(MPI_COMM_WORLD, spec);
  level.set_equilibrium([](int, int, int) { return d3q15::Moments{1.0 / 3, 0, 0, 0}; });
  // Run to steady state: about 1.5 viscous times h^2 / nu brings the slowest mode, which
  // decays as exp(-nu pi^2 t / h^2), below 1e-6 of its start.
  const int steps = int(1.5 * h * h / nu);
  for (int s = 0; s < steps; ++s) level.step();
  const auto state = test::gather_state(level);
  double err = 0, norm = 0;
  if (level.decomposition().rank == 0) {
    for (int z = 0; z <= h; ++z) {
      const double exact = spec.body_force[0] / (2 * nu) * z * (h - z);
      for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 4; ++x) {
          const double u = state.ux[state.at(x, y, z)];
          err += (u - exact) * (u - exact);
          norm += exact * exact;
          EXPECT_NEAR(state.uz[state.at(x, y, z)], 0.0, 1e-12);
        }
    }
  }
  double e = norm > 0 ? std::sqrt(err / norm) : 0;
  MPI_Bcast(&e, 1, MPI_DOUBLE, 0, MPI_COMM_WORLD);
  return e;
}

}  // namespace

TEST(Poiseuille, SecondOrderAgainstTheAnalyticProfile) {
  for (double tau : {0.8, 0.6}) {
    const double e16 = poiseuille_error(16, tau);
    const double e32 = poiseuille_error(32, tau);
    std::printf("tau %.2f: L2 error h=16 %.3e, h=32 %.3e, ratio %.2f\n", tau, e16, e32, e16 / e32);
    EXPECT_LT(e16, 0.01) << "tau " << tau;
    EXPECT_GE(e16 / e32, 3.5) << "tau " << tau;
  }
}
