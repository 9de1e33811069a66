// Plane Poiseuille flow through the fine block: walls on z = 0 and z = h, a uniform body force
// g along x, x and y periodic. The block spans the middle half of the channel in x and z
// (interface faces across the flow and across the shear) and all of y. The reference is the
// exact steady profile u_x(z) = g / (2 nu) z (h - z) (walls on the outermost nodes, paper
// Appendix A.4). Both levels of the two-level run must be no worse than 1.5x a uniform run at
// the coarse spacing, and show no kink at the interface: the largest pointwise error within
// two coarse cells of an interface face is at most twice the largest one farther away.
// Runs on 1 and 2 ranks (about 10 s each on one core).
#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "support/gather.hpp"
#include "support/mpi_world.hpp"
#include "winglbm/refinement/two_level_grid.hpp"

using namespace winglbm;

namespace {

using winglbm::test::world_size;

constexpr int h = 32;  // channel height in fine cells
constexpr double u_max = 0.05;

struct Flow {
  double tau_fine, nu, g;
  explicit Flow(double tau) : tau_fine(tau), nu((tau - 0.5) / 3), g(8 * nu * u_max / (h * h)) {}
  double exact(int z) const { return g / (2 * nu) * z * (h - z); }
  // Steady state: about 1.5 viscous times h^2 / nu takes the slowest mode below 1e-6.
  int coarse_steps() const { return int(1.5 * h * h / nu / 2); }
};

struct Errors {
  double l2 = 0, near = 0, far = 0;
};

// Relative L2 error of u_x over one level, and the largest pointwise errors (relative to
// u_max) near the block's interface faces and away from them. `pos(axis, index)` maps the
// level's node index to a domain fine position.
template <class Pos>
void accumulate(const Flow& flow, const test::GlobalState& s, const BlockGeometry& b, Pos pos,
                double& err2, double& norm2, Errors& e) {
  for (int z = 0; z < s.nodes[2]; ++z)
    for (int y = 0; y < s.nodes[1]; ++y)
      for (int x = 0; x < s.nodes[0]; ++x) {
        const double u = s.ux[s.at(x, y, z)], ue = flow.exact(pos(2, z));
        err2 += (u - ue) * (u - ue);
        norm2 += ue * ue;
        // Chebyshev distance to the interface faces (x and z; y is covered).
        const int px = pos(0, x), pz = pos(2, z);
        const int x0 = b.origin[0], x1 = x0 + b.extent[0], z0 = b.origin[2], z1 = z0 + b.extent[2];
        const bool inside = px >= x0 && px <= x1 && pz >= z0 && pz <= z1;
        const int d = inside ? std::min({px - x0, x1 - px, pz - z0, z1 - pz})
                             : std::max({x0 - px, px - x1, z0 - pz, pz - z1, 0});
        const double pointwise = std::abs(u - ue) / u_max;
        (d <= 4 ? e.near : e.far) = std::max(d <= 4 ? e.near : e.far, pointwise);
      }
}

double uniform_coarse_error(const Flow& flow) {
  LevelSpec spec;
  spec.nodes = {16, 4, h / 2 + 1};
  spec.periodic = {true, true, false};
  spec.tau = 0.5 + (flow.tau_fine - 0.5) / 2;
  spec.body_force = {2 * flow.g, 0, 0};
  spec.rank_grid = choose_rank_grid(world_size(), spec.nodes, {0, 0, 0});
  Level<double> level(MPI_COMM_WORLD, spec);
  level.set_equilibrium([](int, int, int) { return d3q15::Moments{1.0 / 3, 0, 0, 0}; });
  for (int s = 0; s < flow.coarse_steps(); ++s) level.step();
  const auto st = test::gather_state(level);
  double e = 0;
  if (level.decomposition().rank == 0) {
    double err2 = 0, norm2 = 0;
    for (int z = 0; z < st.nodes[2]; ++z)
      for (int y = 0; y < st.nodes[1]; ++y)
        for (int x = 0; x < st.nodes[0]; ++x) {
          const double du = st.ux[st.at(x, y, z)] - flow.exact(2 * z);
          err2 += du * du;
          norm2 += flow.exact(2 * z) * flow.exact(2 * z);
        }
    e = std::sqrt(err2 / norm2);
  }
  MPI_Bcast(&e, 1, MPI_DOUBLE, 0, MPI_COMM_WORLD);
  return e;
}

void check_poiseuille(const Flow& flow) {
  const BlockGeometry block = place_block({32, 8, h}, {true, true, false}, {8, 0, 8}, {16, 8, 16});
  TwoLevelGrid<double> grid(
      MPI_COMM_WORLD, make_two_level_spec(block, flow.tau_fine, {flow.g, 0, 0}, world_size()));
  grid.set_equilibrium([](int, int, int) { return d3q15::Moments{1.0 / 3, 0, 0, 0}; });
  for (int s = 0; s < flow.coarse_steps(); ++s) grid.step();
  const auto coarse = test::gather_state(grid.coarse());
  const auto fine = test::gather_state(grid.fine());
  const double uniform = uniform_coarse_error(flow);
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank != 0) return;

  Errors ec, ef;
  double c2 = 0, cn = 0, f2 = 0, fn = 0;
  accumulate(
      flow, coarse, block, [](int, int i) { return 2 * i; }, c2, cn, ec);
  accumulate(
      flow, fine, block, [&](int a, int i) { return block.fine_position(a, i); }, f2, fn, ef);
  ec.l2 = std::sqrt(c2 / cn);
  ef.l2 = std::sqrt(f2 / fn);
  const double near = std::max(ec.near, ef.near), far = std::max(ec.far, ef.far);
  std::printf("tau_fine %.2f (tau_coarse %.2f)\n", flow.tau_fine, grid.spec().tau_coarse);
  std::printf("relative L2 error: uniform coarse %.3e, two-level coarse %.3e, fine %.3e\n", uniform,
              ec.l2, ef.l2);
  std::printf(
      "max pointwise error / u_max: within 2 coarse cells of the interface %.3e "
      "(coarse %.3e, fine %.3e), elsewhere %.3e (coarse %.3e, fine %.3e)\n",
      near, ec.near, ef.near, far, ec.far, ef.far);
  EXPECT_LE(ec.l2, 1.5 * uniform);
  EXPECT_LE(ef.l2, 1.5 * uniform);
  EXPECT_LE(near, 2 * far);
  // The exact flow is along x and the same at every x: the interface must not disturb that.
  // Over both levels, the largest |u_z| and the largest spread of u_x along a line of
  // constant z (the coarse lines at the same z included), relative to u_max.
  double max_uz = 0, spread = 0;
  for (double w : fine.uz) max_uz = std::max(max_uz, std::abs(w));
  for (double w : coarse.uz) max_uz = std::max(max_uz, std::abs(w));
  for (int z = 0; z <= h; ++z) {
    double lo = 1e300, hi = -1e300;
    auto take = [&](double u) { lo = std::min(lo, u), hi = std::max(hi, u); };
    if (z % 2 == 0)
      for (int y = 0; y < coarse.nodes[1]; ++y)
        for (int x = 0; x < coarse.nodes[0]; ++x) take(coarse.ux[coarse.at(x, y, z / 2)]);
    const int q = block.fine_index(2, z);
    if (q >= 0)
      for (int y = 0; y < fine.nodes[1]; ++y)
        for (int x = 0; x < fine.nodes[0]; ++x) take(fine.ux[fine.at(x, y, q)]);
    if (hi >= lo) spread = std::max(spread, (hi - lo) / u_max);
  }
  std::printf("disturbance by the interface / u_max: max |u_z| %.3e, spread of u_x along x %.3e\n",
              max_uz / u_max, spread);
  // Measured: ~3e-6 and ~7e-6; without the non-equilibrium rescaling both exceed 1e-3.
  EXPECT_LT(max_uz / u_max, 1e-4);
  EXPECT_LT(spread, 1e-4);
}

}  // namespace

TEST(TwoLevelPoiseuille, NoWorseThanUniformCoarseAndNoKinkAtTheInterface) {
  for (double tau_fine : {1.1, 0.7}) check_poiseuille(Flow(tau_fine));
}
