// Test support: the whole of one level's velocity and pressure gathered on rank 0 of the
// level's communicator, in global x-fastest order, so that tests can compare runs on
// different rank counts node by node. Only for the small grids of the tests.
#pragma once

#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstring>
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

// `values` numbers per owned node, `fill(x, y, z, out)` writing them, gathered on rank 0 in
// global x-fastest order (empty elsewhere).
template <class T, class Fill>
std::vector<double> gather_nodes(const Level<T>& level, int values, Fill&& fill) {
  const Decomposition& dec = level.decomposition();
  const int per = values + 1;
  std::vector<double> mine;  // per owned node: global index, the values
  for_each_node(Box{{0, 0, 0}, level.populations().interior()}, [&](int x, int y, int z) {
    const double g =
        (double(dec.box.lo[2] + z) * dec.global[1] + dec.box.lo[1] + y) * dec.global[0] +
        dec.box.lo[0] + x;
    mine.push_back(g);
    mine.resize(mine.size() + values);
    fill(x, y, z, &mine[mine.size() - values]);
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
  if (dec.rank != 0) return {};
  std::vector<double> out(std::size_t(dec.global[0]) * dec.global[1] * dec.global[2] * values);
  for (std::size_t k = 0; k < all.size(); k += per)
    std::copy(&all[k + 1], &all[k + per], &out[std::size_t(all[k]) * values]);
  return out;
}

template <class T>
GlobalState gather_state(const Level<T>& level) {
  const std::vector<double> all = gather_nodes(level, 4, [&](int x, int y, int z, double* out) {
    const auto m = level.moments_at(x, y, z);
    out[0] = m.p;
    out[1] = m.ux;
    out[2] = m.uy;
    out[3] = m.uz;
  });
  GlobalState s;
  s.nodes = level.decomposition().global;
  for (std::size_t k = 0; k < all.size(); k += 4) {
    s.p.push_back(all[k]);
    s.ux.push_back(all[k + 1]);
    s.uy.push_back(all[k + 2]);
    s.uz.push_back(all[k + 3]);
  }
  return s;
}

// Every population f_i of every node (Q per node), whatever the level's storage.
template <class T>
std::vector<double> gather_populations(const Level<T>& level) {
  return gather_nodes(level, d3q15::Q, [&](int x, int y, int z, double* out) {
    for (int i = 0; i < d3q15::Q; ++i) out[i] = level.population(i, x, y, z);
  });
}

// How many of two gathered arrays' numbers differ in any bit (the sizes' larger if they differ).
inline std::size_t bitwise_differing(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return std::max(a.size(), b.size());
  std::size_t n = 0;
  for (std::size_t k = 0; k < a.size(); ++k) n += std::memcmp(&a[k], &b[k], sizeof(double)) != 0;
  return n;
}

// A smooth state of small waves in p and u on every node: the start of the tests that compare
// two orders of the same steps bit for bit.
template <class T>
void set_wavy_state(Level<T>& level) {
  level.set_equilibrium([](int x, int y, int z) {
    return d3q15::Moments{1.0 / 3 + 0.001 * std::cos(0.7 * z), 0.02 * std::sin(0.5 * x + 0.3 * y),
                          0.01 * std::cos(0.4 * x) * std::sin(0.25 * z),
                          0.015 * std::sin(0.4 * y + 0.2 * x)};
  });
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
