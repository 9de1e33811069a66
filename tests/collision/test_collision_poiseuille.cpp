// Plane Poiseuille flow with TRT and MRT, driven by a uniform body force g along x.
// Reference: the exact Navier-Stokes profile u_x(z) = g / (2 nu) (z - z_0)(z_1 - z).
//  * Half-way bounce-back (a solid layer of nodes; populations that reach it return to their
//    node as the opposite population, with the forcing of eq. (A.9) of the reflected one):
//    with TRT and Lambda = 3/16 the walls sit exactly half-way between nodes for any tau, and
//    the parabola (a polynomial of degree two, which the TRT steady state reproduces exactly)
//    is the discrete solution to round-off, read as the velocity half-way through the forcing
//    step, sum c_i f_i - g/2 (the split forcing of eqs. (A.8), (A.9) leaves the state's own
//    sum c_i f_i g/2 ahead of it, whatever the collision) (Ginzburg & d'Humieres 2003, Phys. Rev. E
//    68:066614; Ginzburg, Verhaeghe & d'Humieres 2008, Commun. Comput. Phys. 3:427). With Lambda =
//    1/4 the wall moves with tau: an error well above round-off, which shows what is tested.
//  * The solver's own walls (wall on the nodes, bounce-back plus the slip-cancelling force of
//    Appendix A.4) with TRT and MRT: < 1 % relative L2 error at h = 16 and second order, as the
//    BGK test (tests/verification/test_poiseuille.cpp) asks.
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <cstdio>

#include "support/gather.hpp"
#include "winglbm/lbm/level.hpp"

using namespace winglbm;
using namespace winglbm::d3q15;

namespace {

CollisionSpec collision(CollisionKind kind, double magic = 3.0 / 16) {
  CollisionSpec c;
  c.kind = kind;
  c.trt_magic = magic;
  return c;
}

// Fluid nodes z = 0 .. h-1 and the solid layer z = h, periodic everywhere; walls at z = -1/2
// and z = h - 1/2. Started from the exact profile, run for `viscous_times` h^2 / nu.
double halfway_error(int h, double tau, const CollisionSpec& c, double viscous_times) {
  const double nu = (tau - 0.5) / 3, u_max = 0.05;
  const double g = 8.0 * nu * u_max / (h * h);
  auto exact = [&](int z) { return g / (2 * nu) * (z + 0.5) * (h - 0.5 - z); };
  LevelSpec spec;
  spec.nodes = {4, 4, h + 1};
  spec.periodic = {true, true, true};
  spec.tau = tau;
  spec.collision = c;
  spec.body_force = {g, 0, 0};
  Level<double> level(MPI_COMM_SELF, spec);
  level.set_equilibrium([&](int, int, int z) {
    return Moments{1.0 / 3, z < h ? exact(z) : 0.0, 0, 0};
  });
  Field<double>& f = level.populations();
  const int steps = int(viscous_times * h * h / nu);
  for (int s = 0; s < steps; ++s) {
    level.step();
    for (int y = 0; y < 4; ++y)
      for (int x = 0; x < 4; ++x)
        for (int i = 0; i < Q; ++i) {
          if (cz[i] == 0) continue;
          // Population i left the fluid node next to the wall it crossed and sits in the
          // solid layer at x + c_i; it comes back as opp(i), forced as opp(i) would be.
          const int from_z = cz[i] > 0 ? h - 1 : 0;
          const int sx = (x + cx[i] + 4) % 4, sy = (y + cy[i] + 4) % 4;
          f(opposite[i], x, y, from_z) = f(i, sx, sy, h) - 6 * E[i] * cx[i] * g;
        }
  }
  double err = 0, norm = 0;
  for (int z = 0; z < h; ++z)
    for (int y = 0; y < 4; ++y)
      for (int x = 0; x < 4; ++x) {
        const Moments m = level.moments_at(x, y, z);
        err += std::pow(m.ux - 0.5 * g - exact(z), 2) + m.uz * m.uz;
        norm += exact(z) * exact(z);
      }
  return std::sqrt(err / norm);
}

double on_node_wall_error(int h, double tau, const CollisionSpec& c) {
  const double nu = (tau - 0.5) / 3, u_max = 0.05;
  LevelSpec spec;
  spec.nodes = {4, 4, h + 1};
  spec.periodic = {true, true, false};
  spec.tau = tau;
  spec.collision = c;
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  spec.rank_grid = choose_rank_grid(size, spec.nodes, {1, 1, 0});
  spec.body_force = {8.0 * nu * u_max / (h * h), 0.0, 0.0};
  Level<double> level(MPI_COMM_WORLD, spec);
  level.set_equilibrium([](int, int, int) { return Moments{1.0 / 3, 0, 0, 0}; });
  const int steps = int(1.5 * h * h / nu);
  for (int s = 0; s < steps; ++s) level.step();
  const auto state = test::gather_state(level);
  double err = 0, norm = 0;
  if (level.decomposition().rank == 0) {
    for (int z = 0; z <= h; ++z) {
      const double exact = spec.body_force[0] / (2 * nu) * z * (h - z);
      for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 4; ++x) {
          err += std::pow(state.ux[state.at(x, y, z)] - exact, 2);
          norm += exact * exact;
        }
    }
  }
  double e = norm > 0 ? std::sqrt(err / norm) : 0;
  MPI_Bcast(&e, 1, MPI_DOUBLE, 0, MPI_COMM_WORLD);
  return e;
}

}  // namespace

TEST(CollisionPoiseuille, TrtMagicPutsHalfwayBounceBackWallsExactlyMidway) {
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank != 0) return;  // one rank: the test's own walls need the whole solid layer
  // Started from the exact profile, the initial non-equilibrium decays in a few h^2 / nu
  // (slowest near tau = 1/2, where tau- is large); 4 of them bring it to round-off.
  for (double tau : {0.6, 0.8, 1.5}) {
    const double e = halfway_error(16, tau, collision(CollisionKind::trt), 4.0);
    // MRT with its energy-flux rate 1/tau- and m_xyz's at 1/tau- is TRT's odd half.
    CollisionSpec mrt = collision(CollisionKind::mrt);
    mrt.energy_flux_rate = mrt.ghost_rate = 1 / (0.5 + 3.0 / 16 / (tau - 0.5));
    const double e_mrt = halfway_error(16, tau, mrt, 4.0);
    const double e_quarter = halfway_error(16, tau, collision(CollisionKind::trt, 0.25), 1.0);
    std::printf(
        "tau %.2f: half-way bounce-back, relative L2 error: TRT Lambda 3/16 %.2e, "
        "MRT with TRT's odd rates %.2e, TRT Lambda 1/4 %.2e\n",
        tau, e, e_mrt, e_quarter);
    EXPECT_LT(e, 1e-12) << "tau " << tau;
    EXPECT_LT(e_mrt, 1e-12) << "tau " << tau;
    EXPECT_GT(e_quarter, 1e-5) << "tau " << tau;
  }
}

TEST(CollisionPoiseuille, SolversWallsSecondOrderWithTrtAndMrt) {
  for (CollisionKind kind : {CollisionKind::trt, CollisionKind::mrt}) {
    for (double tau : {0.8, 0.65}) {
      const double e16 = on_node_wall_error(16, tau, collision(kind));
      const double e32 = on_node_wall_error(32, tau, collision(kind));
      int rank = 0;
      MPI_Comm_rank(MPI_COMM_WORLD, &rank);
      if (rank == 0)
        std::printf("%s tau %.2f, walls on the nodes: L2 error h=16 %.3e, h=32 %.3e, ratio %.2f\n",
                    kind == CollisionKind::trt ? "TRT" : "MRT", tau, e16, e32, e16 / e32);
      EXPECT_LT(e16, 0.01);
      EXPECT_GE(e16 / e32, 3.5);
    }
  }
}
