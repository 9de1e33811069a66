// Uniform states through the fine/coarse interface (the model is waLBerla's refinement
// `Uniformity` test): a uniform state f = f^eq(p0, u0) is a fixed point of collision (any
// operator), streaming and the interface (interpolating, filtering and rescaling a uniform
// field whose non-equilibrium part is zero give it back), so after many coarse steps every
// population of both levels, on every rank, must still equal the He & Luo equilibrium of
// eq. (A.4) at (p0, u0), computed here, to 1e-12. An interpolation or filter whose weights do
// not sum to one (a defect of 1e-10 in one weight fails), a value read before it was filled
// (a ghost not exchanged, a message not received) or a rescaling that touches the equilibrium
// part shows at once. What cannot show: which node of a uniform field was read, and what the
// rescaling does to the non-equilibrium part (zero here).
// - Uniform flow needs a domain without walls: periodic on all axes, with a block that has
//   six interface faces, edges and corners, once in the middle and once wrapped around the
//   periodic x seam; BGK, TRT and MRT.
// - Uniform rest with the paper's boundaries (x periodic, walls on y and z; walls hold no
//   uniform flow): a block clipped by the bottom wall, so that wall and interface faces meet.
// Runs on 1, 2 and 4 ranks.
#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "support/mpi_world.hpp"
#include "winglbm/refinement/two_level_grid.hpp"

using namespace winglbm;

namespace {

// The largest |f_i - f_i^eq(p0, u0)| over the owned nodes of all ranks.
double max_deviation(const Level<double>& level, const d3q15::Moments& m) {
  const Field<double>& f = level.populations();
  double worst = 0;
  for (int i = 0; i < d3q15::Q; ++i) {
    const double cu = d3q15::cx[i] * m.ux + d3q15::cy[i] * m.uy + d3q15::cz[i] * m.uz;
    const double uu = m.ux * m.ux + m.uy * m.uy + m.uz * m.uz;
    const double feq = d3q15::E[i] * (3 * m.p + 3 * cu + 4.5 * cu * cu - 1.5 * uu);
    for_each_node(Box{{0, 0, 0}, f.interior()}, [&](int x, int y, int z) {
      worst = std::max(worst, std::abs(f(i, x, y, z) - feq));
    });
  }
  double all = 0;
  MPI_Allreduce(&worst, &all, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  return all;
}

void check_uniform(const BlockGeometry& block, const d3q15::Moments& state,
                   const CollisionSpec& collision, int coarse_steps, const char* what) {
  const TwoLevelSpec spec =
      make_two_level_spec(block, 0.53, {0, 0, 0}, test::world_size(), {0, 0, 0}, collision);
  TwoLevelGrid<double> grid(MPI_COMM_WORLD, spec);
  grid.set_equilibrium([&](int, int, int) { return state; });
  for (int s = 0; s < coarse_steps; ++s) grid.step();
  const double fine = max_deviation(grid.fine(), state);
  const double coarse = max_deviation(grid.coarse(), state);
  if (test::world_rank() == 0)
    std::printf("%s, %d coarse steps on %d ranks: max |f - f_eq| coarse %.2e, fine %.2e\n", what,
                coarse_steps, test::world_size(), coarse, fine);
  EXPECT_LE(coarse, 1e-12) << what;
  EXPECT_LE(fine, 1e-12) << what;
}

CollisionSpec kind(CollisionKind k) {
  CollisionSpec c;
  c.kind = k;
  return c;
}

const d3q15::Moments flow{1.0 / 3, 0.05, -0.03, 0.02};

}  // namespace

TEST(TwoLevelUniformity, UniformFlowThroughABlockInsideAPeriodicBox) {
  const BlockGeometry block =
      place_block({24, 24, 24}, {true, true, true}, {6, 8, 6}, {12, 10, 12});
  check_uniform(block, flow, kind(CollisionKind::bgk), 60, "flow, BGK");
  check_uniform(block, flow, kind(CollisionKind::trt), 30, "flow, TRT");
  check_uniform(block, flow, kind(CollisionKind::mrt), 30, "flow, MRT");
}

TEST(TwoLevelUniformity, UniformFlowThroughABlockAcrossThePeriodicSeam) {
  const BlockGeometry block =
      place_block({24, 20, 24}, {true, true, true}, {18, 4, 8}, {12, 12, 10});
  check_uniform(block, flow, kind(CollisionKind::bgk), 40, "flow across the seam, BGK");
}

TEST(TwoLevelUniformity, RestWithWallsAndAGroundBlock) {
  const BlockGeometry block =
      place_block({24, 20, 20}, {true, false, false}, {6, -4, 6}, {12, 14, 10});
  check_uniform(block, {0.3, 0, 0, 0}, kind(CollisionKind::bgk), 60, "rest, walls, BGK");
  check_uniform(block, {0.3, 0, 0, 0}, kind(CollisionKind::mrt), 30, "rest, walls, MRT");
}
