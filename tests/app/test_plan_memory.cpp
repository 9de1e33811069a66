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
