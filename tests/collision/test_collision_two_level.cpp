// TRT and MRT on the two-level grid, with the interface's moment-by-moment rescaling
// (refinement/rescale.hpp): the 2-D Taylor-Green vortex array of
// tests/refinement/test_two_level_taylor_green.cpp flowing through a block with six interface
// faces, edges and corners. Reference: the exact decaying solution (valid at any Re);
// after one decay time the velocity error of both levels must stay within that of BGK on the
// same grids (x 1.1) and below 5 % at W = 32 (tau_f = 0.56, Re = U / (nu k) = 12.7). A
// rescaling that mistreated a moment group would show as a jump of that group's
// non-equilibrium part at every interface face, and so as an error growing with the steps.
// Runs on 1 and 2 ranks.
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

struct Errors {
  double coarse = 0, fine = 0;
};

Errors taylor_green(int w, double tau_fine, double u0, CollisionKind kind) {
  const test::TaylorGreen2D flow(w, tau_fine, u0);
  const BlockGeometry block =
      place_block({w, w, w / 2}, {true, true, true}, {w / 4, w / 4, w / 8}, {w / 2, w / 2, w / 4});
  CollisionSpec c;
  c.kind = kind;
  TwoLevelSpec spec =
      make_two_level_spec(block, tau_fine, {0, 0, 0}, test::world_size(), {0, 0, 0}, c);
  TwoLevelGrid<double> grid(MPI_COMM_WORLD, spec);
  grid.set_equilibrium([&](int x, int y, int) { return flow.at(x, y, 0.0); });
  const int coarse_steps = flow.coarse_steps();
  for (int s = 0; s < coarse_steps; ++s) grid.step();
  const double t = 2.0 * coarse_steps;
  const auto coarse = test::gather_state(grid.coarse());
  const auto fine = test::gather_state(grid.fine());
  Errors r;
  if (test::world_rank() == 0) {
    r.coarse = flow.error(
                       coarse, [](int, int i) { return 2.0 * i; }, t)
                   .velocity;
    r.fine = flow.error(
                     fine, [&](int a, int i) { return double(block.fine_position(a, i)); }, t)
                 .velocity;
    std::printf("%s W = %d: velocity error coarse %.4e, fine %.4e\n",
                kind == CollisionKind::bgk   ? "BGK"
                : kind == CollisionKind::trt ? "TRT"
                                             : "MRT",
                w, r.coarse, r.fine);
  }
  MPI_Bcast(&r, 2, MPI_DOUBLE, 0, MPI_COMM_WORLD);
  return r;
}

}  // namespace

TEST(CollisionTwoLevel, TaylorGreenAsAccurateAsBgk) {
  const double tau_fine = 0.56, u0 = 0.05;
  const int w = 32;
  const Errors bgk = taylor_green(w, tau_fine, u0, CollisionKind::bgk);
  for (CollisionKind kind : {CollisionKind::trt, CollisionKind::mrt}) {
    const Errors e = taylor_green(w, tau_fine, u0, kind);
    EXPECT_LT(e.coarse, 0.05);
    EXPECT_LT(e.fine, 0.05);
    EXPECT_LT(e.coarse, 1.1 * bgk.coarse);
    EXPECT_LT(e.fine, 1.1 * bgk.fine);
  }
}
