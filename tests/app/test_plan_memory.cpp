// `winglbm check`'s memory per rank (plan.cpp, computed before anything is allocated) against
// what the two-level grid then holds on the most loaded rank (TwoLevelGrid::bytes: both
// population copies of both levels and every interface buffer), for the default case and a
// reduced paper case, on 1 and 2 ranks. The reference is the allocation itself. Not counted by
// either: the immersed boundary's Lagrangian points and stencils (small) and output buffers.
// The estimate may err high (it is what a job script asks for) by up to 10 %, low by no more
// than 5 %.
#include <gtest/gtest.h>
#include <mpi.h>

#include <cstdio>
#include <string>

#include "support/mpi_world.hpp"
#include "winglbm/app/plan.hpp"
#include "winglbm/lbm/level.hpp"
#include "winglbm/refinement/two_level_grid.hpp"

using namespace winglbm;

namespace {

std::size_t max_over_ranks(std::size_t v) {
  unsigned long long in = v, out = 0;
  MPI_Allreduce(&in, &out, 1, MPI_UNSIGNED_LONG_LONG, MPI_MAX, MPI_COMM_WORLD);
  return std::size_t(out);
}

}  // namespace

TEST(PlanMemory, EstimateMatchesTheTwoLevelAllocation) {
  for (const char* input :
       {"default_revolving_re100_a45.toml", "revolving_re500_a45_reduced.toml"}) {
    const Config config = load_config(std::string(WINGLBM_INPUTS) + "/" + input);
    const RunPlan plan = plan_run(config, test::world_size());
    ASSERT_TRUE(plan.two_level.has_value()) << input;
    const TwoLevelGrid<double> grid(MPI_COMM_WORLD, *plan.two_level);
    const double actual = double(max_over_ranks(grid.bytes()));
    const double estimate = double(plan.bytes_per_rank);
    if (test::world_rank() == 0)
      std::printf("%s on %d ranks: estimate %.1f MiB, allocated %.1f MiB (ratio %.3f)\n", input,
                  test::world_size(), estimate / (1 << 20), actual / (1 << 20), estimate / actual);
    EXPECT_GT(estimate, 0.95 * actual) << input;
    EXPECT_LT(estimate, 1.10 * actual) << input;
  }
}

// Two levels, with two population arrays and with one in place, double and float: the levels'
// part of the estimate (Level::bytes_for of this rank's boxes) is their allocation, half of it
// in place; the whole estimate (with the interface's, an estimate) within the bounds above.
template <class T>
void check_two_level_storage(const char* streaming, double (&level_bytes)[2]) {
  const bool in_place = std::string(streaming) == "aa";
  const Config config =
      load_config(std::string(WINGLBM_INPUTS) + "/default_revolving_re100_a45.toml",
                  {std::string("lattice.streaming=\"") + streaming + "\"",
                   std::string("lattice.precision=\"") +
                       (sizeof(T) == sizeof(double) ? "double" : "float") + "\""});
  const RunPlan plan = plan_run(config, test::world_size());
  ASSERT_TRUE(plan.two_level.has_value());
  const TwoLevelSpec& spec = *plan.two_level;
  ASSERT_EQ(spec.coarse.streaming, in_place ? Streaming::aa : Streaming::two_array);
  ASSERT_EQ(spec.fine.streaming, spec.coarse.streaming);
  TwoLevelGrid<T> grid(MPI_COMM_WORLD, spec);
  const std::size_t levels =
      grid.bytes() - grid.coarse_to_fine().bytes() - grid.fine_to_coarse().bytes();
  const std::size_t levels_estimate =
      Level<T>::bytes_for(spec.coarse, grid.coarse().decomposition().box) +
      Level<T>::bytes_for(spec.fine, grid.fine().decomposition().box);
  EXPECT_EQ(levels_estimate, levels) << streaming;
  level_bytes[in_place] = double(levels);
  const Box& cbox = grid.coarse().decomposition().box;
  const Box& fbox = grid.fine().decomposition().box;
  const double c2f = double(max_over_ranks(grid.coarse_to_fine().bytes()));
  const double f2c = double(max_over_ranks(grid.fine_to_coarse().bytes()));
  const double c2f_estimate = double(max_over_ranks(CoarseToFine<T>::bytes_for(spec.block, fbox)));
  const double f2c_estimate = double(max_over_ranks(FineToCoarse<T>::bytes_for(spec.block, cbox)));
  if (test::world_rank() == 0)
    std::printf(
        "  coarse-to-fine: estimate %.3f MiB, allocated %.3f MiB; fine-to-coarse: "
        "estimate %.3f MiB, allocated %.3f MiB\n",
        c2f_estimate / (1 << 20), c2f / (1 << 20), f2c_estimate / (1 << 20), f2c / (1 << 20));
  // Each interface part within the whole estimate's bounds, but up to half high: its counts
  // per node are bounds on averages (coarse_to_fine.cpp, fine_to_coarse.cpp).
  EXPECT_GT(c2f_estimate, 0.95 * c2f) << streaming;
  EXPECT_LT(c2f_estimate, 1.5 * c2f) << streaming;
  EXPECT_GT(f2c_estimate, 0.95 * f2c) << streaming;
  EXPECT_LT(f2c_estimate, 1.5 * f2c) << streaming;
  const double actual = double(max_over_ranks(grid.bytes()));
  const double estimate = double(plan.bytes_per_rank);
  if (test::world_rank() == 0)
    std::printf(
        "two levels, %s, %zu-byte reals on %d ranks: estimate %.2f MiB, allocated %.2f "
        "MiB (populations %.2f MiB)\n",
        streaming, sizeof(T), test::world_size(), estimate / (1 << 20), actual / (1 << 20),
        double(levels) / (1 << 20));
  EXPECT_GT(estimate, 0.95 * actual) << streaming;
  EXPECT_LT(estimate, 1.10 * actual) << streaming;
}

TEST(PlanMemory, EstimateMatchesTheTwoLevelAllocationInBothStorages) {
  double dbl[2] = {}, flt[2] = {};
  for (const char* streaming : {"two_array", "aa"}) {
    check_two_level_storage<double>(streaming, dbl);
    check_two_level_storage<float>(streaming, flt);
  }
  EXPECT_EQ(dbl[0], 2 * dbl[1]);
  EXPECT_EQ(flt[0], 2 * flt[1]);
}

// In place, a block that follows the body is shifted through a temporary fine array: the
// estimate counts it (one rank: the fine level's one array, Level::bytes_for).
TEST(PlanMemory, InPlaceBlockShiftCountsItsTemporaryArray) {
  if (test::world_size() != 1) GTEST_SKIP() << "one rank: the most loaded rank is rank 0";
  const std::string input =
      std::string(WINGLBM_INPUTS) + "/flapping_re1190_nm336_free_reduced.toml";
  for (const char* streaming : {"two_array", "aa"}) {
    const std::string s = std::string("lattice.streaming=\"") + streaming + "\"";
    const RunPlan follows = plan_run(load_config(input, {s}), 1);
    const RunPlan fixed = plan_run(load_config(input, {s, "grid.follow_body=false"}), 1);
    ASSERT_TRUE(follows.two_level.has_value());
    const std::size_t temporary =
        std::string(streaming) == "aa"
            ? Level<double>::bytes_for(follows.two_level->fine,
                                       Box{{0, 0, 0}, follows.two_level->fine.nodes})
            : 0;
    EXPECT_EQ(follows.bytes_per_rank, fixed.bytes_per_rank + temporary) << streaming;
  }
}

// One uniform level, with two population arrays and with one in place: the estimate is the
// allocation (Level::bytes_for is Level::bytes), half of it in place.
TEST(PlanMemory, EstimateMatchesTheUniformAllocation) {
  for (const char* streaming : {"two_array", "aa"})
    for (const char* precision : {"double", "float"}) {
      const Config config =
          load_config(std::string(WINGLBM_INPUTS) + "/default_revolving_re100_a45.toml",
                      {"grid.fine_L=0", "grid.L_cells=8",
                       std::string("lattice.streaming=\"") + streaming + "\"",
                       std::string("lattice.precision=\"") + precision + "\""});
      const RunPlan plan = plan_run(config, test::world_size());
      ASSERT_FALSE(plan.two_level.has_value());
      const bool dbl = std::string(precision) == "double";
      const std::size_t bytes = dbl ? Level<double>(MPI_COMM_WORLD, plan.level).bytes()
                                    : Level<float>(MPI_COMM_WORLD, plan.level).bytes();
      const double actual = double(max_over_ranks(bytes));
      if (test::world_rank() == 0)
        std::printf("uniform, %s, %s on %d ranks: estimate %.2f MiB, allocated %.2f MiB\n",
                    streaming, precision, test::world_size(), plan.bytes_per_rank / 1048576.0,
                    actual / (1 << 20));
      EXPECT_EQ(double(plan.bytes_per_rank), actual);
    }
}

// Bytes per node of a rank's box of 160^3 nodes (bench's default): in place at most 140 in
// double, 75 in float (issue 15's target; the 15 populations are 120 and 60 B, the rest is the
// ghost layer and the row padding), two arrays twice that.
TEST(PlanMemory, InPlaceStreamingHalvesTheBytesPerNode) {
  LevelSpec spec;
  const Box box{{0, 0, 0}, {160, 160, 160}};
  const double nodes = 160.0 * 160 * 160;
  spec.streaming = Streaming::aa;
  const double aa_double = Level<double>::bytes_for(spec, box) / nodes;
  const double aa_float = Level<float>::bytes_for(spec, box) / nodes;
  spec.streaming = Streaming::two_array;
  const double two_double = Level<double>::bytes_for(spec, box) / nodes;
  if (test::world_rank() == 0)
    std::printf("B per node, 160^3 box: double %.1f (two arrays %.1f), float %.1f\n", aa_double,
                two_double, aa_float);
  EXPECT_LE(aa_double, 140);
  EXPECT_LE(aa_float, 75);
  EXPECT_EQ(two_double, 2 * aa_double);
}
