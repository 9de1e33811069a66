// This process's rank and the number of ranks in MPI_COMM_WORLD, and the rank grids they make,
// for tests.
#pragma once

#include <mpi.h>

#include <vector>

#include "winglbm/grid/box.hpp"

namespace winglbm::test {

inline int world_rank() {
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  return rank;
}

inline int world_size() {
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  return size;
}

// Every split of `size` ranks over the three axes (px * py * pz = size), px slowest.
inline std::vector<Index3> rank_grids(int size) {
  std::vector<Index3> grids;
  for (int px = 1; px <= size; ++px)
    for (int py = 1; py <= size / px; ++py)
      if (size % (px * py) == 0) grids.push_back({px, py, size / (px * py)});
  return grids;
}

}  // namespace winglbm::test
