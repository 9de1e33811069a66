// The kinetic energy of a level's state, sum over its nodes of w(x) |u(x)|^2 / 2 with u from
// eq. (A.6), summed one row (fixed y, z) at a time: each row's sum is kept, and the total adds
// the rows in (z, y) order. Summed this way it can ride along the time step's sweep (Level::step
// with an energy request: the sweep's kernel computes each node's |u|^2 from the populations it
// loads to relax them, lbm/row_moments.hpp, and hands the row over: no loads of its own), and
// the separate pass (Level::kinetic_energy) gives the same number to the last bit whatever
// order the sweep takes its rows in (the halo overlap sweeps the boundary rows first).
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
    mass_.resize(std::size_t(n_[0]));
    u2_.resize(std::size_t(n_[0]));
  }
  // The row's sum of w |u|^2 / 2, with f_i of node k at data[slots.at[i] + k]: each node's
  // |u|^2 by row_moments (row_lanes.hpp), then finish_row.
  template <class T>
  void measure_row(const Field<T>& f, const PopulationSlots& slots, int y, int z) {
    row_moments(f, slots, y, z, mass_.data(), u2_.data());
    finish_row(y, z, u2_.data());
  }
  // The row's sum from its nodes' |u|^2 (node x at u2[x], as lane_moments gives them, here or
  // in the sweep: lbm/row_moments.hpp): eight nodes at a time as one vector, the lanes' sums
  // added in order at the end of the row, then the last nodes one by one. Never inlined: the
  // sweep's and the separate pass's sums are then one machine code, so the same bits.
  __attribute__((noinline)) void finish_row(int y, int z, const double* u2) {
    typedef RowLanes V;
    if (weights_) weights_(y, z, w_.data());
    const int n = n_[0];
    V sum{};
    int x = 0;
    for (; x + 8 <= n; x += 8) {
      V w, s;
      __builtin_memcpy(&w, w_.data() + x, sizeof w);
      __builtin_memcpy(&s, u2 + x, sizeof s);
      sum += w * (0.5 * s);
    }
    double e = 0;
    for (int k = 0; k < 8; ++k) e += sum[k];
    for (; x < n; ++x) e += w_[std::size_t(x)] * (0.5 * u2[x]);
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
  std::vector<double> mass_, u2_;  // measure_row's, of one row
};

}  // namespace winglbm
