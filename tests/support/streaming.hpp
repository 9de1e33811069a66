// Test support: in-place streaming (lattice.streaming = "aa") against the two-array scheme,
// the reference. Both do the same arithmetic per node, so the populations must agree to the
// last bit, on every rank grid.
#pragma once

#include <gtest/gtest.h>
#include <mpi.h>

#include <string>
#include <vector>

#include "winglbm/lbm/streaming.hpp"
#include "winglbm/parallel/decomposition.hpp"

namespace winglbm::test {

// On every split of MPI_COMM_WORLD's ranks over the three axes: `run(grid, streaming)` gives
// rank 0 the gathered populations (empty elsewhere); the aa run's must equal the two_array
// run's bitwise. `what` names the case in a failure.
template <class Run>
void expect_streamings_bitwise_equal(Run&& run, const std::string& what) {
  int size = 1, rank = 0;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  for (int px = 1; px <= size; ++px)
    for (int py = 1; py <= size / px; ++py) {
      if (size % (px * py)) continue;
      const Index3 grid{px, py, size / (px * py)};
      const std::vector<double> two = run(grid, Streaming::two_array);
      const std::vector<double> aa = run(grid, Streaming::aa);
      if (rank != 0) continue;
      ASSERT_EQ(two.size(), aa.size()) << what;
      ASSERT_GT(two.size(), 0u) << what;
      std::size_t differ = 0;
      for (std::size_t k = 0; k < two.size(); ++k) differ += two[k] != aa[k];
      EXPECT_EQ(differ, 0u) << what << ", rank grid " << px << "x" << py << "x" << grid[2];
    }
}

}  // namespace winglbm::test
