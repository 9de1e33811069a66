// The falling sphere (case.model = "sphere") end to end, from a TOML input: its first few
// hundred steps from rest, against the Basset-Boussinesq-Oseen equation of a sphere starting
// from rest in creeping flow (Maxey & Riley 1983, Phys. Fluids 26:883, eq. 32 with the Faxen
// terms zero in fluid at rest):
//   (rho_p + rho_f / 2) V_p dV/dt = (rho_p - rho_f) V_p g - 3 pi mu D V
//                                   - 3/2 D^2 sqrt(pi rho_f mu) int_0^t V'(s) / sqrt(t - s) ds.
// For t -> 0 it is a = (rho_p - rho_f) g / (rho_p + rho_f / 2), which checks the rigid-body
// approximation of the internal fluid (body/free_body.hpp) and the added mass the fluid
// supplies; the Basset history term then slows the sphere by a fifth within 200 steps here,
// which the test resolves. Creeping flow: Re = V D / nu stays below 0.1.
//
// Tolerance 8 %, from what the reference leaves out. Largest: the Stokes layer, sqrt(nu t) =
// 1.3 to 2.6 cells over the window, is no thicker than the delta's spreading (2 cells each
// side), so the Basset force, a good half of the sphere's lag behind a t here, is that of a
// diffuse surface rather than of the sharp sphere of the Stokes-calibrated size: 0.3 cells of
// effective diameter in it move V by about 4 %. Then the virtual mass's lag of m_v / M = 1.5
// steps (1.5 % of V at t = 100), and the lattice fluid's compressibility: the added mass builds
// up over a few acoustic times D / c_s (14 steps), and sound reflected by the box's walls (5 D)
// shakes the force. The confinement of the added mass (about 1 %) and of the viscous layer (it
// stays 14 cells clear of the walls) is smaller. The mistakes this test is for are far larger:
// without the internal-fluid correction a = (rho_p - rho_f) g / (rho_p + 3/2 rho_f), 29 % low
// here; without buoyancy a doubles.
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "support/mpi_world.hpp"
#include "winglbm/app/plan.hpp"
#include "winglbm/app/simulation.hpp"

using namespace winglbm;

namespace {

constexpr double kPi = 3.14159265358979323846;

// The BBO equation above for the settling speed (positive downward), by a first-order step
// of h with the acceleration constant over each step, which makes the Basset integral exact
// for that acceleration (weights 2 (sqrt(t - s_j) - sqrt(t - s_{j+1}))) and implicit in the
// newest one. Returns V at t = h, 2h, ...
std::vector<double> bbo_speed(double d, double ratio, double g, double nu, double t_end, double h) {
  const double vp = kPi * d * d * d / 6, weight = (ratio - 1) * vp * g;
  const double inertia = (ratio + 0.5) * vp, stokes = 3 * kPi * nu * d;
  const double basset = 1.5 * d * d * std::sqrt(kPi * nu);
  const int n = int(std::lround(t_end / h));
  std::vector<double> a, v(n + 1, 0.0);
  for (int k = 0; k < n; ++k) {
    const double t = (k + 1) * h;
    double history = 0;
    for (int j = 0; j < k; ++j)
      history += a[j] * 2 * (std::sqrt(t - j * h) - std::sqrt(t - (j + 1) * h));
    a.push_back((weight - stokes * v[k] - basset * history) /
                (inertia + stokes * h + basset * 2 * std::sqrt(h)));
    v[k + 1] = v[k] + a.back() * h;
  }
  return v;
}

}  // namespace

TEST(FallingSphereStart, SpeedFromRestFollowsAddedMassAndBassetHistory) {
  // D = 8 in a closed box of 5 D, tau = 0.6 (nu = 1/30): Ga = sqrt(g D) D / nu.
  const std::string input = R"(
[case]
name = "falling_sphere_start"
model = "sphere"
[sphere]
diameter_cells = 8
density_ratio = 2
retraction_cells = 0.72
gravity_lattice = 1e-5
galileo = 2.1466252583997983
box_D = [5, 5, 5]
start_D = [2.53125, 2.5125, 2.48125]
[grid]
fine_L = 0
[time]
period_steps = 200
periods = 1
[boundary]
x = "wall"
y = "wall"
z = "wall"
)";
  const RunPlan plan = plan_run(parse_config(input, "falling_sphere_start"), test::world_size());
  const double d = plan.config.sphere.diameter_cells, g = plan.config.sphere.gravity_lattice;
  const double ratio = plan.config.sphere.density_ratio, nu = plan.derived.nu;
  ASSERT_NEAR(plan.derived.tau_fine, 0.6, 1e-9);
  Simulation<double> sim(MPI_COMM_WORLD, plan);
  sim.set_equilibrium([](int, int, int) { return d3q15::Moments{1.0 / 3, 0, 0, 0}; });

  const double h = 0.1;
  const std::vector<double> reference = bbo_speed(d, ratio, g, nu, 200, h);
  const double a0 = (ratio - 1) * g / (ratio + 0.5);
  bool checked = false;
  while (sim.step() < 200) {
    sim.advance();
    const long long t = sim.step();
    if (t % 50 != 0) continue;
    const double v = -sim.free_body()->state().velocity.y();
    const double ref = reference[std::size_t(std::lround(t / h))];
    if (test::world_rank() == 0)
      std::printf(
          "t = %3lld: V = %.5e, BBO %.5e (%+.2f %%), added mass alone a t = %.5e, Re = %.3f\n", t,
          v, ref, 100 * (v / ref - 1), a0 * t, v * d / nu);
    EXPECT_LT(v * d / nu, 0.1) << "no longer creeping flow";
    if (t >= 100) {
      EXPECT_NEAR(v / ref, 1.0, 0.08) << "t = " << t;
      checked = true;
    }
  }
  EXPECT_TRUE(checked);
  // The lateral velocity stays zero (no spurious drift from the lattice or the points).
  const Eigen::Vector3d& v = sim.free_body()->state().velocity;
  EXPECT_LT(std::hypot(v.x(), v.z()), 0.01 * std::abs(v.y()));
}
