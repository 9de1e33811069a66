// Stability of the coupling near tau = 1/2, the guard for the restriction filter
// (fine_to_coarse.hpp). A Taylor-Green vortex array at tau_f = 0.502 (tau_c = 0.501) and
// Re = U / (nu k) ~ 1800 (W = 96, U = 0.08) flows through all six faces of the fine block. Uniform
// BGK levels are stable there (measured: a 96 x 96 x 48 level at tau 0.502 and a 48 x 48 x 24 one
// at tau 0.501, 4000 and 2000 steps, the energy falls every 100 steps), and the flow is unforced,
// so any growth is the interface's doing. With the full-weighting filter the energy must fall
// monotonically (sampled every 50 coarse steps) for 2000 coarse steps; without it
// (RestrictionFilter::none) the same run must blow up — the negative control that shows this
// case can tell a stable coupling from an unstable one. (Measured: filtered, worst E(t+50)/E(t)
// = 0.99886; unfiltered it is not finite within 2000 steps. The first form of this test, W = 64,
// U = 0.05, tau_f = 0.507, separates too, but filtered is stable there down to 0.503: this case
// is closer to the edge. X_W, X_U, X_TAU vary it for exploring.)
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "support/mpi_world.hpp"
#include "winglbm/refinement/two_level_grid.hpp"

using namespace winglbm;

namespace {

double env_double(const char* name, double fallback) {
  const char* v = std::getenv(name);
  return v ? std::atof(v) : fallback;
}

// The largest ratio E(t + 50) / E(t) over the run (> 1: the energy grew), or infinity once
// the energy is not finite.
double worst_energy_ratio(RestrictionFilter filter, int coarse_steps) {
  const int w = int(env_double("X_W", 96));
  const double tau_fine = env_double("X_TAU", 0.502), u0 = env_double("X_U", 0.08);
  const double k = 2 * M_PI / w;
  const BlockGeometry block =
      place_block({w, w, w / 2}, {true, true, true}, {w / 4, w / 4, w / 8}, {w / 2, w / 2, w / 4});
  TwoLevelSpec spec = make_two_level_spec(block, tau_fine, {0, 0, 0}, test::world_size());
  spec.restriction_filter = filter;
  TwoLevelGrid<double> grid(MPI_COMM_WORLD, spec);
  grid.set_equilibrium([&](int x, int y, int) {
    return d3q15::Moments{1.0 / 3 + u0 * u0 / 4 * (std::cos(2 * k * x) + std::cos(2 * k * y)),
                          u0 * std::sin(k * x) * std::cos(k * y),
                          -u0 * std::cos(k * x) * std::sin(k * y), 0.0};
  });
  double e = grid.kinetic_energy(), worst = 0;
  for (int s = 1; s <= coarse_steps; ++s) {
    grid.step();
    if (s % 50) continue;
    const double next = grid.kinetic_energy();
    if (!std::isfinite(next)) return INFINITY;
    worst = std::max(worst, next / e);
    e = next;
    if (test::world_rank() == 0 && s % 500 == 0) std::printf("  step %d: E %.6e\n", s, e);
  }
  return worst;
}

}  // namespace

TEST(TwoLevelStability, FilteredCouplingStableAtTauFine0502) {
  const double r = worst_energy_ratio(RestrictionFilter::full_weighting, 2000);
  std::printf("full weighting: worst E(t+50)/E(t) = %.6f\n", r);
  EXPECT_LT(r, 1.0);
}

TEST(TwoLevelStability, UnfilteredCouplingBlowsUpThere) {
  const double r = worst_energy_ratio(RestrictionFilter::none, 2000);
  std::printf("no filter: worst E(t+50)/E(t) = %.6f\n", r);
  EXPECT_GT(r, 1.0);
}
