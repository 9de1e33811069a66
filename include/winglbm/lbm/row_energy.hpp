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
  // The row's sum of w |u|^2 / 2, with f_i of node k at data[slots.at[i] + k]. Never inlined:
  // the sweep's and the separate pass's sums are then one machine code, so the same bits.
  template <class T>
  __attribute__((noinline)) void measure_row(const Field<T>& f, const PopulationSlots& slots, int y,
                                             int z) {
    if (weights_) weights_(y, z, w_.data());
    const T* data = f.component(0);
    const std::int64_t row = f.index(0, y, z);
    double e = 0;
    for (int x = 0; x < n_[0]; ++x) {
      T fi[d3q15::Q];
      for (int i = 0; i < d3q15::Q; ++i) fi[i] = data[slots.at[i] + row + x];
      const d3q15::Moments m = d3q15::moments(fi);
      e += w_[std::size_t(x)] * (0.5 * (m.ux * m.ux + m.uy * m.uy + m.uz * m.uz));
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
