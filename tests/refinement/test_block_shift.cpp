// The fine block moved with a free-flying body (refinement/block_shift.hpp,
// TwoLevelGrid::shift_block), on an analytic smooth state set on both levels:
//  * nodes the old block covered keep their populations bit for bit at their new index;
//  * nodes new to the block take the coarse level's cubic interpolation: their error against
//    the analytic state falls as h^4 when the state's wavelengths double (reference: the
//    Lagrange interpolation's error order);
//  * the domain's total mass (each point counted once, BlockGeometry's weights) changes by
//    what moving the two levels' quadrature over the analytic pressure predicts, to 1e-8
//    relative: the shift itself neither makes nor loses mass beyond the fill's interpolation
//    error (the quadrature difference, ~1e-8 here, belongs to the mass diagnostic, not to the
//    populations);
//  * the result does not depend on the decomposition: 1, 2 and 4 ranks give the fields of
//    the same code on one rank (MPI_COMM_SELF), through several shifts and steps between them.
#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "support/gather.hpp"
#include "support/mpi_world.hpp"
#include "support/streaming.hpp"
#include "winglbm/refinement/two_level_grid.hpp"

using namespace winglbm;

namespace {

// A smooth state of wavelength scale `lambda` (fine cells).
d3q15::Moments smooth(double lambda, int x, int y, int z) {
  const double k = 2 * M_PI / lambda;
  return {1.0 / 3 + 1e-4 * std::cos(k * x + 0.3) * std::cos(0.8 * k * y),
          0.02 * std::sin(k * x) * std::cos(0.7 * k * z + 0.2),
          0.015 * std::cos(0.9 * k * y + 0.1) * std::sin(k * z),
          0.01 * std::sin(0.6 * k * x + 0.8 * k * y)};
}

double max_moment_difference(const d3q15::Moments& a, const d3q15::Moments& b) {
  return std::max(
      {std::abs(a.p - b.p), std::abs(a.ux - b.ux), std::abs(a.uy - b.uy), std::abs(a.uz - b.uz)});
}

struct ShiftResult {
  double max_filled_error = 0;  // over the nodes new to the block
  long long kept_mismatches = 0, kept = 0, filled = 0;
  double mass_change = 0;     // relative, measured
  double mass_predicted = 0;  // relative, the analytic state's quadrature on both geometries
};

// Sum of p with the two levels' weights (BlockGeometry) for the analytic state itself.
double analytic_mass(const BlockGeometry& b, double lambda) {
  double m = 0;
  const Index3 nc = b.coarse_nodes(), nf = b.fine_nodes();
  for_each_node(Box{{0, 0, 0}, nc}, [&](int x, int y, int z) {
    const double w = b.coarse_weight({x, y, z});
    if (w != 0) m += w * smooth(lambda, 2 * x, 2 * y, 2 * z).p;
  });
  for_each_node(Box{{0, 0, 0}, nf}, [&](int x, int y, int z) {
    const double w = b.fine_weight({x, y, z});
    if (w != 0)
      m +=
          w * smooth(lambda, b.fine_position(0, x), b.fine_position(1, y), b.fine_position(2, z)).p;
  });
  return m;
}

// One shift of a block on a walled box (no periodic axis: any wavelength is allowed).
ShiftResult shift_once(MPI_Comm comm, double lambda, const Index3& by, const Index3& lo,
                       const std::array<bool, 3>& periodic, const Index3& domain) {
  int size = 1;
  MPI_Comm_size(comm, &size);
  const BlockGeometry block = place_block(domain, periodic, lo, {16, 16, 16});
  TwoLevelGrid<double> grid(comm, make_two_level_spec(block, 0.56, {0, 0, 0}, size));
  grid.set_equilibrium([&](int x, int y, int z) { return smooth(lambda, x, y, z); });
  const double mass_before = grid.mass();
  const test::GlobalState before = test::gather_state(grid.fine());
  const BlockGeometry from = grid.block();
  grid.shift_block(by);
  const double mass_after = grid.mass();
  const test::GlobalState after = test::gather_state(grid.fine());
  const BlockGeometry& to = grid.block();
  ShiftResult r;
  r.mass_change = (mass_after - mass_before) / mass_before;
  r.mass_predicted = (analytic_mass(to, lambda) - analytic_mass(from, lambda)) / mass_before;
  if (after.p.empty()) return r;  // not rank 0
  const Index3 n = to.fine_nodes();
  for (int z = 0; z < n[2]; ++z)
    for (int y = 0; y < n[1]; ++y)
      for (int x = 0; x < n[0]; ++x) {
        const Index3 pos{to.fine_position(0, x), to.fine_position(1, y), to.fine_position(2, z)};
        const Index3 old{from.fine_index(0, pos[0]), from.fine_index(1, pos[1]),
                         from.fine_index(2, pos[2])};
        const std::size_t g = after.at(x, y, z);
        if (old[0] >= 0 && old[1] >= 0 && old[2] >= 0) {
          const std::size_t h = before.at(old[0], old[1], old[2]);
          ++r.kept;
          r.kept_mismatches += after.p[g] != before.p[h] || after.ux[g] != before.ux[h] ||
                               after.uy[g] != before.uy[h] || after.uz[g] != before.uz[h];
        } else {
          ++r.filled;
          const d3q15::Moments m{after.p[g], after.ux[g], after.uy[g], after.uz[g]};
          r.max_filled_error = std::max(
              r.max_filled_error, max_moment_difference(m, smooth(lambda, pos[0], pos[1], pos[2])));
        }
      }
  return r;
}

}  // namespace

TEST(BlockShift, KeptNodesBitwiseFilledNodesFourthOrder) {
  const int rank = test::world_rank();
  const std::array<bool, 3> walls{false, false, false};
  for (const Index3 by : {Index3{2, 0, 0}, Index3{0, -2, 0}, Index3{0, 0, 4}, Index3{-2, 2, -2}}) {
    const ShiftResult coarse_waves =
        shift_once(MPI_COMM_WORLD, 24, by, {12, 12, 12}, walls, {40, 40, 40});
    const ShiftResult fine_waves =
        shift_once(MPI_COMM_WORLD, 48, by, {12, 12, 12}, walls, {40, 40, 40});
    if (rank != 0) continue;
    const double order = std::log2(coarse_waves.max_filled_error / fine_waves.max_filled_error);
    std::printf(
        "shift (%d, %d, %d): kept %lld, filled %lld; filled error %.3e (lambda 24), "
        "%.3e (lambda 48), order %.2f; mass change %.3e (predicted %.3e), %.3e (%.3e)\n",
        by[0], by[1], by[2], coarse_waves.kept, coarse_waves.filled, coarse_waves.max_filled_error,
        fine_waves.max_filled_error, order, coarse_waves.mass_change, coarse_waves.mass_predicted,
        fine_waves.mass_change, fine_waves.mass_predicted);
    EXPECT_EQ(coarse_waves.kept_mismatches, 0);
    EXPECT_EQ(fine_waves.kept_mismatches, 0);
    EXPECT_GT(coarse_waves.filled, 0);
    EXPECT_GT(order, 3.5);  // cubic interpolation: error O(h^4)
    EXPECT_LT(coarse_waves.max_filled_error, 1e-3);
    EXPECT_LT(std::abs(coarse_waves.mass_change - coarse_waves.mass_predicted), 1e-8);
    EXPECT_LT(std::abs(fine_waves.mass_change - fine_waves.mass_predicted), 1e-8);
  }
}

// Through the periodic x axis: the block wraps around the domain edge.
TEST(BlockShift, WrapsThroughThePeriodicAxis) {
  const int rank = test::world_rank();
  const ShiftResult r =
      shift_once(MPI_COMM_WORLD, 40, {4, 0, 0}, {30, 12, 12}, {true, false, false}, {40, 40, 40});
  if (rank != 0) return;
  std::printf("wrapped shift: kept %lld, filled %lld, filled error %.3e\n", r.kept, r.filled,
              r.max_filled_error);
  EXPECT_EQ(r.kept_mismatches, 0);
  EXPECT_EQ(r.filled, 4LL * 17 * 17);
  EXPECT_LT(r.max_filled_error, 1e-4);
}

TEST(BlockShift, RefusesAShiftIntoAWall) {
  const BlockGeometry block =
      place_block({40, 40, 40}, {true, false, false}, {12, 2, 12}, {16, 16, 16});
  TwoLevelGrid<double> grid(MPI_COMM_WORLD,
                            make_two_level_spec(block, 0.56, {0, 0, 0}, test::world_size()));
  EXPECT_THROW(grid.shift_block({0, -2, 0}), std::invalid_argument);
}

TEST(BlockShift, FollowShiftKeepsTheBodyWithinOneCoarseCell) {
  const BlockGeometry block =
      place_block({40, 40, 40}, {true, false, false}, {12, 12, 12}, {16, 16, 16});
  // Block centre (20, 20, 20).
  EXPECT_EQ(follow_shift(block, {21.9, 18.1, 20}), (Index3{0, 0, 0}));
  EXPECT_EQ(follow_shift(block, {22.1, 17.9, 20}), (Index3{2, -2, 0}));
  EXPECT_EQ(follow_shift(block, {25.2, 20, 13.0}), (Index3{6, 0, -8}));
  // Nearest image through the periodic x axis: a block centred at x = 38 and a body at
  // x = 1 (= 41): 3 cells ahead, not 37 behind.
  const BlockGeometry wrapped =
      place_block({40, 40, 40}, {true, false, false}, {30, 12, 12}, {16, 16, 16});
  EXPECT_EQ(follow_shift(wrapped, {1.0, 20, 20}), (Index3{4, 0, 0}));
}

// Several shifts with steps in between on every rank grid: the same fields as on one rank.
namespace {

struct Fields {
  test::GlobalState coarse, fine;
};

// Four shifts, each after an odd number of coarse steps (in place, the coarse level is then
// swapped); `read` sees the grid at the end.
template <class T, class Read>
void shifted_grid(MPI_Comm comm, const Index3& requested, Streaming streaming, Read&& read) {
  int size = 1;
  MPI_Comm_size(comm, &size);
  const BlockGeometry block =
      place_block({32, 36, 32}, {true, false, false}, {24, 10, 8}, {12, 14, 12});
  TwoLevelSpec spec = make_two_level_spec(block, 0.56, {0, 0, 0}, size, requested);
  spec.coarse.streaming = spec.fine.streaming = streaming;
  TwoLevelGrid<T> grid(comm, spec);
  grid.set_equilibrium([](int x, int y, int z) { return smooth(32, x, y, z); });
  for (const Index3 by : {Index3{2, 0, 0}, Index3{2, 2, 0}, Index3{0, 0, -2}, Index3{4, -2, 2}}) {
    for (int s = 0; s < 5; ++s) grid.step();
    grid.shift_block(by);
  }
  for (int s = 0; s < 5; ++s) grid.step();
  read(grid);
}

Fields shifted_run(MPI_Comm comm, const Index3& requested) {
  Fields f;
  shifted_grid<double>(comm, requested, Streaming::two_array, [&](TwoLevelGrid<double>& g) {
    f = {test::gather_state(g.coarse()), test::gather_state(g.fine())};
  });
  return f;
}

// Every population of both levels, coarse then fine (rank 0; empty elsewhere).
template <class T>
std::vector<double> shifted_populations(const Index3& requested, Streaming streaming) {
  std::vector<double> all;
  shifted_grid<T>(MPI_COMM_WORLD, requested, streaming, [&](TwoLevelGrid<T>& g) {
    all = test::gather_populations(g.coarse());
    const std::vector<double> fine = test::gather_populations(g.fine());
    all.insert(all.end(), fine.begin(), fine.end());
  });
  return all;
}

}  // namespace

TEST(BlockShift, SameFieldsOnEveryRankGridThroughShifts) {
  const int size = test::world_size(), rank = test::world_rank();
  Fields reference;
  if (rank == 0) reference = shifted_run(MPI_COMM_SELF, {1, 1, 1});
  for (int px = 1; px <= size; ++px)
    for (int py = 1; py <= size / px; ++py) {
      if (size % (px * py)) continue;
      const Index3 g{px, py, size / (px * py)};
      const Fields f = shifted_run(MPI_COMM_WORLD, g);
      if (rank != 0) continue;
      const double dc = test::max_difference(f.coarse, reference.coarse);
      const double df = test::max_difference(f.fine, reference.fine);
      std::printf("rank grid %d x %d x %d through 4 shifts: coarse %.3e, fine %.3e\n", g[0], g[1],
                  g[2], dc, df);
      EXPECT_LE(dc, 1e-12);
      EXPECT_LE(df, 1e-12);
    }
}

// In-place streaming through the same shifts: the shift moves the fine level through a
// temporary array (Level::replace_populations) and fills the new nodes from a swapped coarse
// level; every population of both levels bitwise those of the two-array scheme, on every rank
// grid, double and float.
template <class T>
void compare_streaming_through_shifts() {
  test::expect_streamings_bitwise_equal(
      [](const Index3& grid, Streaming s) { return shifted_populations<T>(grid, s); },
      "4 shifts, " + std::to_string(sizeof(T)) + "-byte reals");
}

TEST(BlockShift, InPlaceStreamingIsBitwiseTheTwoArrayScheme) {
  compare_streaming_through_shifts<double>();
  compare_streaming_through_shifts<float>();
}
