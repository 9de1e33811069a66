// Test support: the whole of one level's velocity and pressure gathered on rank 0 of the
// level's communicator, in global x-fastest order, so that tests can compare runs on
// different rank counts node by node. Only for the small grids of the tests.
#pragma once

#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "winglbm/lbm/level.hpp"

namespace winglbm::test {

struct GlobalState {
  Index3 nodes{0, 0, 0};
  std::vector<double> p, ux, uy, uz;  // empty on ranks other than 0
  std::size_t at(int x, int y, int z) const {
    return (std::size_t(z) * nodes[1] + y) * nodes[0] + x;
  }
};

template <class T>
GlobalState gather_state(const Level<T>& level) {
  const Decomposition& dec = level.decomposition();
  std::vector<double> mine;  // per owned node: global index, p, ux, uy, uz
  for_each_node(Box{{0, 0, 0}, level.populations().interior()}, [&](int x, int y, int z) {
    const auto m = level.moments_at(x, y, z);
    const double g =
        (double(dec.box.lo[2] + z) * dec.global[1] + dec.box.lo[1] + y) * dec.global[0] +
        dec.box.lo[0] + x;
    mine.insert(mine.end(), {g, m.p, m.ux, m.uy, m.uz});
  });
  int count = int(mine.size());
  std::vector<int> counts(dec.size), displs(dec.size);
  MPI_Gather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, dec.comm);
  int total = 0;
  for (int r = 0; r < dec.size; ++r) {
    displs[r] = total;
    total += counts[r];
  }
  std::vector<double> all(dec.rank == 0 ? total : 0);
  MPI_Gatherv(mine.data(), count, MPI_DOUBLE, all.data(), counts.data(), displs.data(), MPI_DOUBLE,
              0, dec.comm);
  GlobalState s;
  s.nodes = dec.global;
  if (dec.rank != 0) return s;
  const std::size_t n = std::size_t(s.nodes[0]) * s.nodes[1] * s.nodes[2];
  s.p.resize(n);
  s.ux.resize(n);
  s.uy.resize(n);
  s.uz.resize(n);
  for (std::size_t k = 0; k < all.size(); k += 5) {
    const auto g = std::size_t(all[k]);
    s.p[g] = all[k + 1];
    s.ux[g] = all[k + 2];
    s.uy[g] = all[k + 3];
    s.uz[g] = all[k + 4];
  }
  return s;
}

// The largest difference of p, u_x, u_y, u_z between two gathered states (rank 0's copies).
inline double max_difference(const GlobalState& a, const GlobalState& b) {
  double d = 0;
  for (std::size_t g = 0; g < a.ux.size(); ++g)
    d = std::max({d, std::abs(a.p[g] - b.p[g]), std::abs(a.ux[g] - b.ux[g]),
                  std::abs(a.uy[g] - b.uy[g]), std::abs(a.uz[g] - b.uz[g])});
  return d;
}

}  // namespace winglbm::test
