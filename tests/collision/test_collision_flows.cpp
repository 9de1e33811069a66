// Flows with TRT and MRT on one uniform periodic level, against analytic references:
//  * Taylor-Green vortex (tests/verification/test_taylor_green.cpp): at Re = U/(nu k) = 0.5
//    the kinetic energy decays as exp(-2 nu |k|^2 t) (Taylor & Green 1937); the measured rate
//    within 1 %, as BGK's.
//  * MRT with the bulk, ghost and energy-flux rates at 1/tau is BGK: the same vortex at Re ~ 12 for
//    200 steps, fields equal to 1e-13 (an independent check of the moment basis: every
//    row and norm of collision/moments.hpp enters).
//  * Sound: a standing plane wave p' = A cos kx decays as exp(-Gamma t) with the
//    linearised compressible Navier-Stokes rate Gamma = k^2 / 2 (4 nu / 3 + zeta), zeta the
//    bulk viscosity: zeta = 2 nu / 3 for BGK and TRT (Gamma = nu k^2; Dellar 2001, Phys. Rev.
//    E 64:031203) and (2/9)(tau_e - 1/2) for MRT (collision/spec.hpp). The acoustic energy
//    sum (3/2 p'^2 + u^2 / 2) decays as exp(-2 Gamma t); its fitted rate within 3 % of the
//    analytic one, and MRT's at bulk_viscosity_ratio 10 four times BGK's at the same nu.
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <cstdio>

#include "support/gather.hpp"
#include "support/mpi_world.hpp"
#include "winglbm/lbm/level.hpp"

using namespace winglbm;

namespace {

const char* name(CollisionKind kind) {
  switch (kind) {
    case CollisionKind::bgk:
      return "BGK";
    case CollisionKind::trt:
      return "TRT";
    case CollisionKind::mrt:
      return "MRT";
    case CollisionKind::bgk_bulk:
      return "BGK_BULK";
  }
  return "?";
}

CollisionSpec collision(CollisionKind kind) {
  CollisionSpec c;
  c.kind = kind;
  return c;
}

LevelSpec box_spec(const Index3& n, double tau, const CollisionSpec& c) {
  LevelSpec spec;
  spec.nodes = n;
  spec.periodic = {true, true, true};
  spec.tau = tau;
  spec.collision = c;
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  spec.rank_grid = choose_rank_grid(size, spec.nodes, {0, 0, 0});
  return spec;
}

void set_taylor_green(Level<double>& level, int n, double u0) {
  const double k = 2 * M_PI / n;
  level.set_equilibrium([=](int x, int y, int z) {
    return d3q15::Moments{1.0 / 3 + u0 * u0 / 16 * (std::cos(2 * k * x) + std::cos(2 * k * y)) *
                                        (std::cos(2 * k * z) + 2),
                          u0 * std::sin(k * x) * std::cos(k * y) * std::cos(k * z),
                          -u0 * std::cos(k * x) * std::sin(k * y) * std::cos(k * z), 0.0};
  });
}

double decay_rate_error(const CollisionSpec& c) {
  const int n = 32;
  const double tau = 0.8, nu = (tau - 0.5) / 3, k = 2 * M_PI / n, u0 = 0.5 * nu * k;
  const double rate = 2 * nu * 3 * k * k;
  Level<double> level(MPI_COMM_WORLD, box_spec({n, n, n}, tau, c));
  set_taylor_green(level, n, u0);
  const int skip = 10, steps = int(std::round(1.0 / rate));
  for (int s = 0; s < skip; ++s) level.step();
  const double e0 = level.kinetic_energy();
  for (int s = 0; s < steps; ++s) level.step();
  return std::log(e0 / level.kinetic_energy()) / steps / rate - 1;
}

// The fitted amplitude decay rate Gamma of a standing sound wave, and the analytic one.
struct Sound {
  double measured, analytic;
};

Sound sound_decay(const CollisionSpec& c, double tau) {
  const int n = 64;
  const double k = 2 * M_PI / n, amplitude = 1e-4, nu = (tau - 0.5) / 3;
  const RelaxationTimes t = relaxation_times(c, tau);
  const double zeta = 2.0 / 9 * (t.bulk - 0.5);
  Level<double> level(MPI_COMM_WORLD, box_spec({n, 4, 4}, tau, c));
  level.set_equilibrium([=](int x, int, int) {
    return d3q15::Moments{1.0 / 3 + amplitude * std::cos(k * x), 0, 0, 0};
  });
  auto energy = [&]() {
    double e = 0;
    for_each_node(Box{{0, 0, 0}, level.populations().interior()}, [&](int x, int y, int z) {
      const d3q15::Moments m = level.moments_at(x, y, z);
      const double dp = m.p - 1.0 / 3;
      e += 1.5 * dp * dp + 0.5 * (m.ux * m.ux + m.uy * m.uy + m.uz * m.uz);
    });
    double total = 0;
    MPI_Allreduce(&e, &total, 1, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
    return total;
  };
  // Least-squares slope of ln E over 20 wave periods (2 pi / (k / sqrt 3) = 111 steps), which
  // averages out the energy's exchange between p and u at twice the wave frequency.
  const int skip = 50, steps = 2220;
  for (int s = 0; s < skip; ++s) level.step();
  double st = 0, se = 0, stt = 0, ste = 0;
  for (int s = 0; s <= steps; ++s) {
    const double le = std::log(energy());
    st += s;
    se += le;
    stt += double(s) * s;
    ste += s * le;
    level.step();
  }
  const double m = steps + 1;
  const double slope = (m * ste - st * se) / (m * stt - st * st);
  return {-slope / 2, k * k / 2 * (4 * nu / 3 + zeta)};
}

}  // namespace

TEST(CollisionFlows, TaylorGreenDecaysAtTheViscousRate) {
  for (CollisionKind kind : {CollisionKind::trt, CollisionKind::mrt, CollisionKind::bgk_bulk}) {
    const double err = decay_rate_error(collision(kind));
    if (test::world_rank() == 0)
      std::printf("%s: relative error of the Taylor-Green energy decay rate %.3e\n", name(kind),
                  err);
    EXPECT_LT(std::abs(err), 0.01);
  }
}

TEST(CollisionFlows, MrtWithEveryRateAtOneOverTauIsBgk) {
  const int n = 16, steps = 200;
  const double tau = 0.56, u0 = 0.05;
  CollisionSpec mrt = collision(CollisionKind::mrt);
  mrt.bulk_viscosity_ratio = 1;
  mrt.ghost_rate = 1 / tau;
  mrt.energy_flux_rate = 1 / tau;
  Level<double> a(MPI_COMM_WORLD, box_spec({n, n, n}, tau, mrt));
  Level<double> b(MPI_COMM_WORLD, box_spec({n, n, n}, tau, collision(CollisionKind::bgk)));
  set_taylor_green(a, n, u0);
  set_taylor_green(b, n, u0);
  for (int s = 0; s < steps; ++s) {
    a.step();
    b.step();
  }
  const auto sa = test::gather_state(a), sb = test::gather_state(b);
  if (test::world_rank() != 0) return;
  double d = 0, max_u = 0;
  for (std::size_t g = 0; g < sa.ux.size(); ++g) {
    d = std::max({d, std::abs(sa.ux[g] - sb.ux[g]), std::abs(sa.uy[g] - sb.uy[g]),
                  std::abs(sa.uz[g] - sb.uz[g]), std::abs(sa.p[g] - sb.p[g])});
    max_u = std::max(max_u, std::abs(sb.ux[g]));
  }
  std::printf(
      "MRT (all rates 1/tau) against BGK after %d steps: max difference %.2e (max u %.3f)\n", steps,
      d, max_u);
  EXPECT_GT(max_u, 0.1 * u0);
  EXPECT_LT(d, 1e-13);
}

TEST(CollisionFlows, SoundDecaysAtTheAnalyticRateAndFasterWithMrtBulkViscosity) {
  const double tau = 0.55;
  Sound r[4];
  const CollisionKind kinds[4] = {CollisionKind::bgk, CollisionKind::trt, CollisionKind::mrt,
                                  CollisionKind::bgk_bulk};
  for (int k = 0; k < 4; ++k) {
    r[k] = sound_decay(collision(kinds[k]), tau);
    if (test::world_rank() == 0)
      std::printf(
          "%s tau %.2f: sound amplitude decay rate %.4e per step, analytic %.4e (%+.2f %%)\n",
          name(kinds[k]), tau, r[k].measured, r[k].analytic,
          100 * (r[k].measured / r[k].analytic - 1));
    EXPECT_NEAR(r[k].measured / r[k].analytic, 1.0, 0.03) << name(kinds[k]);
  }
  // bulk_viscosity_ratio 10: Gamma = nu k^2 (2 + 10) / 3 = 4 nu k^2, for MRT and for BGK with
  // only its bulk viscosity raised.
  EXPECT_NEAR(r[2].measured / r[0].measured, 4.0, 0.12);
  EXPECT_NEAR(r[3].measured / r[0].measured, 4.0, 0.12);
}
