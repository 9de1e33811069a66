// The 3-D Taylor-Green vortex in a periodic box of N nodes, k = 2 pi / N:
//   u =  U sin kx cos ky cos kz,  v = -U cos kx sin ky cos kz,  w = 0,
//   p = p0 + U^2/16 (cos 2kx + cos 2ky)(cos 2kz + 2).
// The advective terms only move energy between modes, so at low Re the kinetic energy decays
// as exp(-2 nu |k|^2 t) with |k|^2 = 3 k^2 (Taylor & Green 1937; Brachet et al. 1983): the
// analytic reference of this test. The same flow on 1, 2 and 4 ranks must give velocity
// fields equal to 1e-12: the world run is compared node by node with a run on one rank.
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>

#include "support/gather.hpp"
#include "winglbm/lbm/level.hpp"

using namespace winglbm;

namespace {

LevelSpec box_spec(MPI_Comm comm, int n, double tau) {
  LevelSpec spec;
  spec.nodes = {n, n, n};
  spec.periodic = {true, true, true};
  spec.tau = tau;
  int size = 1;
  MPI_Comm_size(comm, &size);
  spec.rank_grid = choose_rank_grid(size, spec.nodes, {0, 0, 0});
  return spec;
}

template <class T>
void set_taylor_green(Level<T>& level, int n, double u0) {
  const double k = 2 * M_PI / n;
  level.set_equilibrium([=](int x, int y, int z) {
    return d3q15::Moments{1.0 / 3 + u0 * u0 / 16 * (std::cos(2 * k * x) + std::cos(2 * k * y)) *
                                        (std::cos(2 * k * z) + 2),
                          u0 * std::sin(k * x) * std::cos(k * y) * std::cos(k * z),
                          -u0 * std::cos(k * x) * std::sin(k * y) * std::cos(k * z), 0.0};
  });
}

double measured_decay_rate_error(int n, double tau, double u0) {
  const double nu = (tau - 0.5) / 3, k = 2 * M_PI / n;
  const double rate = 2 * nu * 3 * k * k;  // analytic energy decay rate
  Level<double> level(MPI_COMM_WORLD, box_spec(MPI_COMM_WORLD, n, tau));
  set_taylor_green(level, n, u0);
  // Fit over one decay time 1/rate, skipping the first few steps in which the initial
  // non-equilibrium (f set to f^eq) relaxes.
  const int skip = 10, steps = int(std::round(1.0 / rate));
  for (int s = 0; s < skip; ++s) level.step();
  const double e0 = level.kinetic_energy();
  for (int s = 0; s < steps; ++s) level.step();
  const double e1 = level.kinetic_energy();
  const double measured = std::log(e0 / e1) / steps;
  return measured / rate - 1;
}

}  // namespace

TEST(TaylorGreen, EnergyDecayRateMatchesTheViscousRate) {
  // Re = U / (nu k) = 0.5: the viscous limit the analytic rate describes.
  const int n = 32;
  const double tau = 0.8, nu = (tau - 0.5) / 3, k = 2 * M_PI / n, u0 = 0.5 * nu * k;
  const double err = measured_decay_rate_error(n, tau, u0);
  std::printf("N=%d: relative error of the energy decay rate %.3e\n", n, err);
  EXPECT_LT(std::abs(err), 0.01);
}

TEST(TaylorGreen, SameVelocityOnAnyNumberOfRanks) {
  const int n = 16, steps = 200;
  const double tau = 0.56, u0 = 0.05;  // Re = U/(nu k) ~ 12: the advective terms matter
  Level<double> world(MPI_COMM_WORLD, box_spec(MPI_COMM_WORLD, n, tau));
  set_taylor_green(world, n, u0);
  for (int s = 0; s < steps; ++s) world.step();
  const auto distributed = test::gather_state(world);

  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank != 0) return;
  Level<double> single(MPI_COMM_SELF, box_spec(MPI_COMM_SELF, n, tau));
  set_taylor_green(single, n, u0);
  for (int s = 0; s < steps; ++s) single.step();
  const auto reference = test::gather_state(single);
  double max_diff = 0, max_u = 0;
  for (std::size_t g = 0; g < reference.ux.size(); ++g) {
    max_diff = std::max({max_diff, std::abs(distributed.ux[g] - reference.ux[g]),
                         std::abs(distributed.uy[g] - reference.uy[g]),
                         std::abs(distributed.uz[g] - reference.uz[g])});
    max_u = std::max(max_u, std::abs(reference.ux[g]));
  }
  std::printf("ranks vs 1 rank: max |du| = %.3e (max |u| = %.3e)\n", max_diff, max_u);
  EXPECT_GT(max_u, 0.1 * u0);  // the flow is still there to compare
  EXPECT_LE(max_diff, 1e-12);
}
