// TRT and MRT under decomposition, on one level and on the two-level grid: the same fields on
// every rank grid as on one rank (the models are tests/parallel/test_rank_invariance.cpp and
// tests/refinement/test_two_level_rank_invariance.cpp, whose flows these are). The reference
// is the same code on MPI_COMM_SELF; the collision is node-local and the interface sums run in
// an order fixed by the geometry, so the fields agree to round-off (1e-12). The uniform box
// has the paper's boundaries (x periodic, walls on y and z, with edges) at tau = 0.52; the
// two-level grid has a fine block clipped by the bottom wall, tau_f = 0.51 (tau_c = 0.505),
// where the moment-by-moment rescaling of the interface differs most from BGK's.
// Runs on 2 and 4 ranks (the 1-rank run is the reference).
#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "support/gather.hpp"
#include "winglbm/refinement/two_level_grid.hpp"

using namespace winglbm;

namespace {

CollisionSpec collision(CollisionKind kind) {
  CollisionSpec c;
  c.kind = kind;
  return c;
}

double max_speed(const test::GlobalState& s) {
  double m = 0;
  for (double u : s.ux) m = std::max(m, std::abs(u));
  return m;
}

test::GlobalState run_uniform(MPI_Comm comm, const Index3& requested, const CollisionSpec& c) {
  LevelSpec spec;
  spec.nodes = {12, 11, 13};
  spec.periodic = {true, false, false};
  spec.tau = 0.52;
  spec.collision = c;
  spec.body_force = {2e-5, 1e-5, -1e-5};
  int size = 1;
  MPI_Comm_size(comm, &size);
  spec.rank_grid = choose_rank_grid(size, spec.nodes, requested);
  Level<double> level(comm, spec);
  level.set_equilibrium([](int x, int y, int z) {
    const double k = 2 * M_PI / 12;
    return d3q15::Moments{1.0 / 3, 0.02 * std::sin(k * x) * std::sin(0.3 * y),
                          0.01 * std::cos(k * x) * std::sin(0.25 * z), 0.015 * std::sin(0.4 * y)};
  });
  for (int s = 0; s < 200; ++s) level.step();
  return test::gather_state(level);
}

struct Fields {
  test::GlobalState coarse, fine;
};

Fields run_two_level(MPI_Comm comm, const Index3& requested, const CollisionSpec& c) {
  int size = 1;
  MPI_Comm_size(comm, &size);
  const BlockGeometry block =
      place_block({24, 20, 20}, {true, false, false}, {6, -4, 6}, {12, 14, 10});
  TwoLevelSpec spec = make_two_level_spec(block, 0.51, {2e-6, 1e-6, -1e-6}, size, requested, c);
  TwoLevelGrid<double> grid(comm, spec);
  grid.set_equilibrium([](int x, int y, int z) {
    const double k = 2 * M_PI / 24;
    return d3q15::Moments{1.0 / 3 + 1e-4 * std::cos(k * x),
                          0.03 * std::sin(k * x) * std::sin(0.15 * y),
                          0.02 * std::cos(k * x) * std::sin(0.16 * z), 0.02 * std::sin(0.2 * y)};
  });
  for (int s = 0; s < 60; ++s) grid.step();
  return {test::gather_state(grid.coarse()), test::gather_state(grid.fine())};
}

// Every split of the ranks over the three axes.
template <class Fn>
void for_each_rank_grid(Fn&& fn) {
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  ASSERT_GE(size, 2) << "the 1-rank run is the reference: run this test on 2 or more ranks";
  for (int px = 1; px <= size; ++px)
    for (int py = 1; py <= size / px; ++py)
      if (size % (px * py) == 0) fn(Index3{px, py, size / (px * py)});
}

}  // namespace

TEST(CollisionRankInvariance, UniformWalledBox) {
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  for (CollisionKind kind : {CollisionKind::trt, CollisionKind::mrt}) {
    test::GlobalState reference;
    if (rank == 0) reference = run_uniform(MPI_COMM_SELF, {1, 1, 1}, collision(kind));
    for_each_rank_grid([&](const Index3& g) {
      const auto state = run_uniform(MPI_COMM_WORLD, g, collision(kind));
      if (rank != 0) return;
      const double d = test::max_difference(state, reference);
      std::printf("%s uniform, rank grid %d x %d x %d: max difference to 1 rank %.3e\n",
                  kind == CollisionKind::trt ? "TRT" : "MRT", g[0], g[1], g[2], d);
      EXPECT_GT(max_speed(reference), 1e-3);
      EXPECT_LE(d, 1e-12);
    });
  }
}

TEST(CollisionRankInvariance, TwoLevelGrid) {
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  for (CollisionKind kind : {CollisionKind::trt, CollisionKind::mrt}) {
    Fields reference;
    if (rank == 0) reference = run_two_level(MPI_COMM_SELF, {1, 1, 1}, collision(kind));
    for_each_rank_grid([&](const Index3& g) {
      const Fields f = run_two_level(MPI_COMM_WORLD, g, collision(kind));
      if (rank != 0) return;
      const double dc = test::max_difference(f.coarse, reference.coarse);
      const double df = test::max_difference(f.fine, reference.fine);
      std::printf(
          "%s two-level, rank grid %d x %d x %d: max difference to 1 rank: coarse %.3e, "
          "fine %.3e\n",
          kind == CollisionKind::trt ? "TRT" : "MRT", g[0], g[1], g[2], dc, df);
      EXPECT_GT(max_speed(reference.fine), 1e-3);
      EXPECT_LE(dc, 1e-12);
      EXPECT_LE(df, 1e-12);
    });
  }
}
