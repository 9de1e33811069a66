// The paper's domain boundaries (x periodic, no-slip walls on the y and z faces, with their
// edges) under decomposition: a flow that touches every wall and edge, driven by a body
// force, must give the same fields on any rank grid as on one rank. The reference is the
// same code on MPI_COMM_SELF, so the test runs on 2 to 4 ranks; what is tested is that halo
// exchange and walls are independent of where the box boundaries fall.
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <string>

#include "support/gather.hpp"
#include "support/streaming.hpp"
#include "winglbm/lbm/level.hpp"

using namespace winglbm;

namespace {

LevelSpec walled_spec(MPI_Comm comm, const Index3& requested,
                      Streaming streaming = Streaming::two_array) {
  LevelSpec spec;
  spec.nodes = {12, 11, 13};
  spec.periodic = {true, false, false};
  spec.tau = 0.52;  // close to 1/2, where the slip-cancelling wall force matters
  spec.body_force = {2e-5, 1e-5, -1e-5};
  int size = 1;
  MPI_Comm_size(comm, &size);
  spec.rank_grid = choose_rank_grid(size, spec.nodes, requested);
  spec.streaming = streaming;
  return spec;
}

template <class T = double>
void start(Level<T>& level) {
  level.set_equilibrium([](int x, int y, int z) {
    const double k = 2 * M_PI / 12;
    return d3q15::Moments{1.0 / 3, 0.02 * std::sin(k * x) * std::sin(0.3 * y),
                          0.01 * std::cos(k * x) * std::sin(0.25 * z), 0.015 * std::sin(0.4 * y)};
  });
}

test::GlobalState run(MPI_Comm comm, const Index3& requested, int steps) {
  Level<double> level(comm, walled_spec(comm, requested));
  start(level);
  for (int s = 0; s < steps; ++s) level.step();
  return test::gather_state(level);
}

template <class T>
std::vector<double> run_populations(const Index3& requested, int steps, Streaming streaming) {
  Level<T> level(MPI_COMM_WORLD, walled_spec(MPI_COMM_WORLD, requested, streaming));
  start(level);
  for (int s = 0; s < steps; ++s) level.step();
  return test::gather_populations(level);
}

}  // namespace

TEST(RankInvariance, WalledBoxOnEveryRankGrid) {
  int size = 1, rank = 0;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  ASSERT_GE(size, 2) << "the 1-rank run is the reference: run this test on 2 or more ranks";
  const int steps = 200;
  test::GlobalState reference;
  if (rank == 0) reference = run(MPI_COMM_SELF, {1, 1, 1}, steps);
  // Every split of the ranks over the three axes that fits.
  for (int px = 1; px <= size; ++px)
    for (int py = 1; py <= size / px; ++py) {
      if (size % (px * py)) continue;
      const Index3 grid{px, py, size / (px * py)};
      const auto state = run(MPI_COMM_WORLD, grid, steps);
      if (rank != 0) continue;
      double max_diff = 0, max_u = 0;
      for (std::size_t g = 0; g < reference.ux.size(); ++g) {
        max_diff = std::max({max_diff, std::abs(state.ux[g] - reference.ux[g]),
                             std::abs(state.uy[g] - reference.uy[g]),
                             std::abs(state.uz[g] - reference.uz[g]),
                             std::abs(state.p[g] - reference.p[g])});
        max_u = std::max(max_u, std::abs(reference.ux[g]));
      }
      EXPECT_GT(max_u, 1e-3);
      EXPECT_LE(max_diff, 1e-12) << "rank grid " << px << "x" << py << "x" << grid[2];
    }
}

TEST(RankInvariance, WallNodesHaveNoVelocity) {
  // After the slip-cancelling force the wall nodes move with the wall (at rest).
  const auto state = run(MPI_COMM_WORLD, {0, 0, 0}, 50);
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank != 0) return;
  const Index3 n = state.nodes;
  for (int z = 0; z < n[2]; ++z)
    for (int y = 0; y < n[1]; ++y)
      for (int x = 0; x < n[0]; ++x) {
        if (y != 0 && y != n[1] - 1 && z != 0 && z != n[2] - 1) continue;
        const auto g = state.at(x, y, z);
        EXPECT_NEAR(std::abs(state.ux[g]) + std::abs(state.uy[g]) + std::abs(state.uz[g]), 0.0,
                    1e-15);
      }
}

// In-place streaming (lbm/stream_collide_aa.hpp) against the two-array scheme, the reference:
// the same arithmetic per node, so every population must be bitwise equal, after an even and
// after an odd number of steps (the swapped and the canonical storage), on every rank grid
// (the pull halo across each split), with walls, edges and the body force, double and float.
template <class T>
void compare_streaming(int steps) {
  test::expect_streamings_bitwise_equal(
      [&](const Index3& grid, Streaming s) { return run_populations<T>(grid, steps, s); },
      std::to_string(steps) + " steps, " + std::to_string(sizeof(T)) + "-byte reals");
}

TEST(RankInvariance, InPlaceStreamingIsBitwiseTheTwoArrayScheme) {
  for (int steps : {1, 2, 101}) {
    compare_streaming<double>(steps);
    compare_streaming<float>(steps);
  }
}
