// Mass in a closed box (no-slip walls on all six faces) with a vortex that crosses the fine
// block and is still alive after 1000 coarse steps: the total mass, sum of p over both levels
// with each point of the domain counted once (BlockGeometry's volume weights: fine nodes
// inside the block, coarse nodes for the rest), must drift by less than 1e-6 of itself.
//
// The interface scheme is not conservative by construction: the interpolated and rescaled
// populations of the fine interface layer and the restricted coarse nodes carry no flux
// balance between the levels (as in Dupuis & Chopard 2003, Inamuro 2012 and Lagrava et al.
// 2012; the volumetric schemes of Rohde et al. 2006 and Chen et al. 2006 are the conservative
// kind). The defect is a second-order interface error. Measured in this box: it grows as u0^2
// (W = 64: 4.6e-7 at u0 = 0.007, 9.1e-7 at 0.01, 2.9e-6 at 0.02), falls as dx^2 (16.8x less
// from W = 32 to 64 with u0 halved), is the same for any placement of the accounting surface
// between the two levels' nodes, and stops when the flow has decayed. With c = 1 and He-Luo's
// equilibrium a uniform shift of p changes no dynamics; the defect amounts to a mean spurious
// normal velocity of ~1e-5 u0 on the interface. The bound of 1e-6 therefore holds only for slow
// flow: here u0 = 0.007 (Mach 0.012). The uniform coarse run of the same box, printed beside
// it, shows what on-node bounce-back alone contributes. Runs on 2 ranks (about 5 s).
#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "support/mpi_world.hpp"
#include "winglbm/refinement/two_level_grid.hpp"

using namespace winglbm;

namespace {

using winglbm::test::world_size;

constexpr int w = 64, steps = 1000;
constexpr double tau_fine = 0.6, u0 = 0.007;

// A divergence-free vortex that vanishes on every wall: u = d psi/dy, v = -d psi/dx from
// psi = sin^2(pi x / w) sin^2(pi y / w), times sin(pi z / w); its centre line crosses the
// block along z and its swirl crosses the block's x and y faces.
d3q15::Moments vortex(double x, double y, double z) {
  const double a = M_PI / w, sz = std::sin(a * z);
  const double sx = std::sin(a * x), sy = std::sin(a * y);
  return {1.0 / 3, u0 * sx * sx * 2 * sy * std::cos(a * y) * sz,
          -u0 * 2 * sx * std::cos(a * x) * sy * sy * sz, 0.0};
}

double uniform_coarse_drift() {
  LevelSpec spec;
  spec.nodes = {w / 2 + 1, w / 2 + 1, w / 2 + 1};
  spec.periodic = {false, false, false};
  spec.tau = 0.5 + (tau_fine - 0.5) / 2;
  spec.rank_grid = choose_rank_grid(world_size(), spec.nodes, {0, 0, 0});
  Level<double> level(MPI_COMM_WORLD, spec);
  level.set_equilibrium([](int x, int y, int z) { return vortex(2 * x, 2 * y, 2 * z); });
  // The same volume weights as the coarse level outside a block: cells cut at the walls.
  auto mass = [&] {
    double m = 0;
    const Box& b = level.decomposition().box;
    for_each_node(Box{{0, 0, 0}, level.populations().interior()}, [&](int x, int y, int z) {
      double wgt = 1;
      for (int c : {b.lo[0] + x, b.lo[1] + y, b.lo[2] + z}) wgt *= c == 0 || c == w / 2 ? 1 : 2;
      m += wgt * level.moments_at(x, y, z).p;
    });
    double t = 0;
    MPI_Allreduce(&m, &t, 1, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
    return t;
  };
  const double m0 = mass();
  double drift = 0;
  for (int s = 1; s <= steps; ++s) {
    level.step();
    if (s % 10 == 0) drift = std::max(drift, std::abs(mass() - m0) / m0);
  }
  return drift;
}

}  // namespace

TEST(TwoLevelMass, DriftInAClosedBoxBelowOneInAMillion) {
  const BlockGeometry block =
      place_block({w, w, w}, {false, false, false}, {w / 4, w / 4, w / 4}, {w / 2, w / 2, w / 2});
  TwoLevelGrid<double> grid(MPI_COMM_WORLD,
                            make_two_level_spec(block, tau_fine, {0, 0, 0}, world_size()));
  grid.set_equilibrium([](int x, int y, int z) { return vortex(x, y, z); });
  const double m0 = grid.mass(), e0 = grid.kinetic_energy();
  EXPECT_NEAR(m0, w * w * w / 3.0, 1e-9 * m0);  // the weights partition the box
  double drift = 0;
  for (int s = 1; s <= steps; ++s) {
    grid.step();
    if (s % 10 == 0) drift = std::max(drift, std::abs(grid.mass() - m0) / m0);
  }
  const double e1 = grid.kinetic_energy();
  const double uniform = uniform_coarse_drift();
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank == 0)
    std::printf(
        "max relative mass drift over %d coarse steps: two-level %.3e, uniform coarse "
        "%.3e (kinetic energy %.3e -> %.3e)\n",
        steps, drift, uniform, e0, e1);
  EXPECT_LT(drift, 1e-6);
  EXPECT_LT(e1, e0);        // the vortex decays
  EXPECT_GT(e1, 0.1 * e0);  // but is still there to move mass about
}
