// The kinetic energy of a level's state, sum over its nodes of w(x) |u(x)|^2 / 2 with u from
// eq. (A.6), summed one row (fixed y, z) at a time: each row's sum is kept, and the total adds
// the rows in (z, y) order. Summed this way it can ride along the time step's sweep (Level::step
// with an energy request reads each row just before the kernel does, so the kernel finds the
// row in the cache: no pass of its own over memory), and the separate pass (Level::
// kinetic_energy) gives the same number to the last bit whatever order the sweep takes its rows
// in (the halo overlap sweeps the boundary rows first).
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "winglbm/grid/field.hpp"
#include "winglbm/lattice/d3q15.hpp"
#include "winglbm/lattice/population_slots.hpp"
#include "winglbm/lbm/row_lanes.hpp"

namespace winglbm {

// Fills w[0 .. n_x) with the weights of the nodes of local row (y, z) (the two-level grid's
// share of each node's cell, refinement/block_geometry.hpp); an empty function: all 1.
using RowWeights = std::function<void(int y, int z, double* w)>;

class RowEnergy {
 public:
  void start(const Index3& interior, RowWeights weights) {
    n_ = interior;
    weights_ = std::move(weights);
    rows_.assign(std::size_t(n_[1]) * n_[2], 0.0);
    w_.assign(std::size_t(n_[0]), 1.0);
  }
  // The row's sum of w |u|^2 / 2, with f_i of node k at data[slots.at[i] + k]: eight nodes at a
  // time as one vector of doubles (float populations widened), the lanes' sums added in order
  // at the end of the row, then the last nodes one by one. Never inlined: the sweep's and the
  // separate pass's sums are then one machine code, so the same bits.
  template <class T>
  __attribute__((noinline)) void measure_row(const Field<T>& f, const PopulationSlots& slots, int y,
                                             int z) {
    typedef RowLanes V;
    if (weights_) weights_(y, z, w_.data());
    const T* p[d3q15::Q];
    for (int i = 0; i < d3q15::Q; ++i) p[i] = f.component(0) + slots.at[i] + f.index(0, y, z);
    const int n = n_[0];
    V sum{};
    int x = 0;
    for (; x + 8 <= n; x += 8) {
      V fi[d3q15::Q];
      load_row_lanes(p, x, fi);
      const d3q15::Velocity<V> u = d3q15::velocity(fi);
      V w;
      __builtin_memcpy(&w, w_.data() + x, sizeof w);
      sum += w * (0.5 * (u.x * u.x + u.y * u.y + u.z * u.z));
    }
    double e = 0;
    for (int k = 0; k < 8; ++k) e += sum[k];
    for (; x < n; ++x) {
      double fi[d3q15::Q];
      for (int i = 0; i < d3q15::Q; ++i) fi[i] = double(p[i][x]);
      const d3q15::Velocity<double> u = d3q15::velocity(fi);
      e += w_[std::size_t(x)] * (0.5 * (u.x * u.x + u.y * u.y + u.z * u.z));
    }
    rows_[std::size_t(z) * n_[1] + y] = e;
  }
  template <class T>
  void measure_all(const Field<T>& f, const PopulationSlots& slots) {
    for (int z = 0; z < n_[2]; ++z)
      for (int y = 0; y < n_[1]; ++y) measure_row(f, slots, y, z);
  }
  double total() const {  // this rank's, rows in (z, y) order
    double e = 0;
    for (double r : rows_) e += r;
    return e;
  }

 private:
  Index3 n_{0, 0, 0};
  RowWeights weights_;
  std::vector<double> rows_, w_;
};

}  // namespace winglbm
