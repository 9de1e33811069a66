// The two-level grid on any rank grid gives the fields it gives on one rank: the paper's
// domain boundaries (x periodic, walls on the y and z faces) with the fine block clipped by
// the bottom wall (a ground-effect block: wall face below, interface faces elsewhere, edges
// where they meet), a body force and a flow that crosses every interface face. The reference
// is the same code on MPI_COMM_SELF; what is tested is that the interface plans, halos and
// walls of both levels are independent of where the boxes of either level fall. Every sum of
// the interface runs in an order fixed by the geometry, so the results agree to the last bit.
// Runs on 2 and 4 ranks (the 1-rank run is the reference).
#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "support/gather.hpp"
#include "support/streaming.hpp"
#include "winglbm/refinement/two_level_grid.hpp"

using namespace winglbm;

namespace {

struct Fields {
  test::GlobalState coarse, fine;
};

template <class T>
void run_grid(MPI_Comm comm, const Index3& requested, int steps, Streaming streaming,
              const std::function<void(TwoLevelGrid<T>&)>& read) {
  int size = 1;
  MPI_Comm_size(comm, &size);
  const BlockGeometry block =
      place_block({24, 20, 20}, {true, false, false}, {6, -4, 6}, {12, 14, 10});
  TwoLevelSpec spec = make_two_level_spec(block, 0.56, {2e-6, 1e-6, -1e-6}, size, requested);
  spec.coarse.streaming = spec.fine.streaming = streaming;
  TwoLevelGrid<T> grid(comm, spec);
  grid.set_equilibrium([](int x, int y, int z) {
    const double k = 2 * M_PI / 24;
    return d3q15::Moments{1.0 / 3 + 1e-4 * std::cos(k * x),
                          0.03 * std::sin(k * x) * std::sin(0.15 * y),
                          0.02 * std::cos(k * x) * std::sin(0.16 * z), 0.02 * std::sin(0.2 * y)};
  });
  for (int s = 0; s < steps; ++s) grid.step();
  read(grid);
}

Fields run(MPI_Comm comm, const Index3& requested, int steps) {
  Fields f;
  run_grid<double>(comm, requested, steps, Streaming::two_array, [&](TwoLevelGrid<double>& g) {
    f = {test::gather_state(g.coarse()), test::gather_state(g.fine())};
  });
  return f;
}

// Every population of both levels, coarse then fine (rank 0; empty elsewhere).
template <class T>
std::vector<double> run_populations(const Index3& requested, int steps, Streaming streaming) {
  std::vector<double> all;
  run_grid<T>(MPI_COMM_WORLD, requested, steps, streaming, [&](TwoLevelGrid<T>& g) {
    all = test::gather_populations(g.coarse());
    const std::vector<double> fine = test::gather_populations(g.fine());
    all.insert(all.end(), fine.begin(), fine.end());
  });
  return all;
}

}  // namespace

TEST(TwoLevelRankInvariance, SameFieldsOnEveryRankGrid) {
  int size = 1, rank = 0;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  ASSERT_GE(size, 2) << "the 1-rank run is the reference: run this test on 2 or more ranks";
  const int steps = 60;
  Fields reference;
  if (rank == 0) reference = run(MPI_COMM_SELF, {1, 1, 1}, steps);
  // Every split of the ranks over the three axes (both levels split the same way).
  for (int px = 1; px <= size; ++px)
    for (int py = 1; py <= size / px; ++py) {
      if (size % (px * py)) continue;
      const Index3 grid{px, py, size / (px * py)};
      const Fields f = run(MPI_COMM_WORLD, grid, steps);
      if (rank != 0) continue;
      const double dc = test::max_difference(f.coarse, reference.coarse);
      const double df = test::max_difference(f.fine, reference.fine);
      double max_u = 0;
      for (double u : reference.fine.ux) max_u = std::max(max_u, std::abs(u));
      std::printf("rank grid %d x %d x %d: max difference to 1 rank: coarse %.3e, fine %.3e\n",
                  grid[0], grid[1], grid[2], dc, df);
      EXPECT_GT(max_u, 1e-3);
      EXPECT_LE(dc, 1e-12);
      EXPECT_LE(df, 1e-12);
    }
}

// In-place streaming (lattice.streaming = "aa") against the two-array scheme, the reference:
// the same arithmetic per node, so every population of both levels must be bitwise equal,
// after an odd and an even number of coarse steps (the coarse level swapped or canonical; the
// fine level steps twice per coarse step, swapped in between), on every rank grid, through the
// interface in both directions, the walls (the ground-effect block's wall-interface edges) and
// the body force, double and float.
template <class T>
void compare_streaming(int steps) {
  test::expect_streamings_bitwise_equal(
      [&](const Index3& grid, Streaming s) { return run_populations<T>(grid, steps, s); },
      std::to_string(steps) + " coarse steps, " + std::to_string(sizeof(T)) + "-byte reals");
}

TEST(TwoLevelRankInvariance, InPlaceStreamingIsBitwiseTheTwoArrayScheme) {
  for (int steps : {1, 2, 3, 30}) {
    compare_streaming<double>(steps);
    compare_streaming<float>(steps);
  }
}
