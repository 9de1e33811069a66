// `winglbm check`'s memory per rank (plan.cpp, computed before anything is allocated) against
// what the two-level grid then holds on the most loaded rank (TwoLevelGrid::bytes: both
// population copies of both levels and every interface buffer), for the default case and a
// reduced paper case, on 1 and 2 ranks. The reference is the allocation itself. Not counted by
// either: the immersed boundary's Lagrangian points and stencils (small) and output buffers.
// The estimate may err high (it is what a job script asks for) by up to a quarter, low by no
// more than 5 %.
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
    EXPECT_LT(estimate, 1.25 * actual) << input;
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
