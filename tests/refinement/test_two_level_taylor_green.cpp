// A Taylor-Green vortex array flowing through the fine block. The 2-D vortex
//   u = U sin kx cos ky e^{-2 nu k^2 t},  v = -U cos kx sin ky e^{-2 nu k^2 t},  w = 0,
//   p = p0 + U^2/4 (cos 2kx + cos 2ky) e^{-4 nu k^2 t}
// is an exact Navier-Stokes solution at any Reynolds number (the advective term is a
// gradient), so it is the analytic reference here at Re = U / (nu k) ~ 13, where advection
// carries the vortices' fluid through every interface face. The domain is periodic, W fine
// cells in x and y and W/2 in z; the block is the middle half in each direction, so it has
// six interface faces, with its edges and corners. After one decay time 1 / (2 nu k^2) the
// velocity of both levels must be within 1 % of the analytic one (relative L2), and halving
// the spacing of both levels together (diffusive scaling: same tau, U / 2, so the same Re and
// Mach / 2) must cut the error by at least 2^1.8 (second order). The two-level error is also
// held within 1.5x that of a uniform run at the coarse spacing.
// Runs on 1 and 2 ranks (about 3 s each on one core).
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <cstdio>

#include "support/gather.hpp"
#include "support/mpi_world.hpp"
#include "support/taylor_green.hpp"
#include "winglbm/refinement/two_level_grid.hpp"

using namespace winglbm;

namespace {

using winglbm::test::world_size;

struct Result {
  double coarse = 0, fine = 0;  // relative L2 error of the velocity
  double amplitude = 0;         // fitted amplitude / analytic amplitude, both levels
};

Result taylor_green(int w, double tau_fine, double u0, TimeInterpolation time) {
  const test::TaylorGreen2D flow(w, tau_fine, u0);
  const BlockGeometry block =
      place_block({w, w, w / 2}, {true, true, true}, {w / 4, w / 4, w / 8}, {w / 2, w / 2, w / 4});
  TwoLevelSpec spec = make_two_level_spec(block, tau_fine, {0, 0, 0}, world_size());
  spec.time_interpolation = time;
  TwoLevelGrid<double> grid(MPI_COMM_WORLD, spec);
  grid.set_equilibrium([&](int x, int y, int) { return flow.at(x, y, 0.0); });
  const int coarse_steps = flow.coarse_steps();
  for (int s = 0; s < coarse_steps; ++s) grid.step();
  const double t = 2.0 * coarse_steps;
  const auto coarse = test::gather_state(grid.coarse());
  const auto fine = test::gather_state(grid.fine());
  Result r;
  if (grid.coarse().decomposition().rank == 0) {
    // The amplitude over both levels together: sum(u . a) / sum(a . a) of the two.
    const auto c = flow.error(
        coarse, [](int, int i) { return 2.0 * i; }, t);
    const auto f = flow.error(
        fine, [&](int a, int i) { return double(block.fine_position(a, i)); }, t);
    r.coarse = c.velocity;
    r.fine = f.velocity;
    r.amplitude = (c.dot + f.dot) / (c.norm + f.norm);
  }
  MPI_Bcast(&r, 3, MPI_DOUBLE, 0, MPI_COMM_WORLD);
  if (grid.coarse().decomposition().rank == 0)
    std::printf(
        "W = %d fine cells, U = %.4f, %d coarse steps: velocity error coarse %.3e, fine "
        "%.3e; amplitude / analytic %.5f\n",
        w, u0, coarse_steps, r.coarse, r.fine, r.amplitude);
  return r;
}

// The same flow on one uniform level of spacing `dx` (1 or 2) over the whole domain.
double uniform_error(int w, double tau_fine, double u0, int dx) {
  const test::TaylorGreen2D flow(w, tau_fine, u0);
  LevelSpec spec;
  spec.nodes = {w / dx, w / dx, w / 2 / dx};
  spec.tau = 0.5 + (tau_fine - 0.5) / dx;
  spec.rank_grid = choose_rank_grid(world_size(), spec.nodes, {0, 0, 0});
  Level<double> level(MPI_COMM_WORLD, spec);
  level.set_equilibrium([&](int x, int y, int) { return flow.at(dx * x, dx * y, 0.0); });
  const int coarse_steps = flow.coarse_steps();
  for (int s = 0; s < coarse_steps * 2 / dx; ++s) level.step();
  const auto st = test::gather_state(level);
  double e = 0;
  if (level.decomposition().rank == 0)
    e = flow.error(
                st, [&](int, int i) { return double(dx * i); }, 2.0 * coarse_steps)
            .velocity;
  MPI_Bcast(&e, 1, MPI_DOUBLE, 0, MPI_COMM_WORLD);
  if (level.decomposition().rank == 0)
    std::printf("W = %d uniform spacing %d: velocity error %.3e\n", w, dx, e);
  return e;
}

}  // namespace

TEST(TwoLevelTaylorGreen, WithinOnePercentAndSecondOrder) {
  // tau_f = 0.56 (tau_c = 0.53): Re = U / (nu k) = 12.7, Mach = U sqrt(3) = 0.087 at W = 32.
  const double tau_fine = 0.56, u0 = 0.05;
  const Result r32 = taylor_green(32, tau_fine, u0, TimeInterpolation::quadratic);
  const Result r64 = taylor_green(64, tau_fine, u0 / 2, TimeInterpolation::quadratic);
  const double uniform = uniform_error(64, tau_fine, u0 / 2, 2);
  const double order_coarse = std::log2(r32.coarse / r64.coarse),
               order_fine = std::log2(r32.fine / r64.fine);
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank == 0)
    std::printf("observed order: coarse level %.2f, fine level %.2f\n", order_coarse, order_fine);
  EXPECT_LT(r64.coarse, 0.01);
  EXPECT_LT(r64.fine, 0.01);
  EXPECT_NEAR(r64.amplitude, 1.0, 0.01);
  EXPECT_GE(order_coarse, 1.8);
  EXPECT_GE(order_fine, 1.8);
  // Measured 1.13: the interface's own O(dx^2) error, which a larger block outweighs (a block
  // of 3/4 of the domain gives 0.70) and which is smaller at tau_f = 0.8 (0.95).
  EXPECT_LE(r64.coarse, 1.5 * uniform);
}
