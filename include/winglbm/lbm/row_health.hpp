// What the run's health check (app/health.hpp) needs of a level's state, one row (fixed y, z)
// at a time: the row's mass (the sum of its populations), its fastest node and its first
// non-finite node, leaving out the nodes under a finer level (their values there are
// restricted from that level, refinement/restriction.hpp, so a fault is named where it was
// computed and each point of the domain is counted once). Kept per row and combined in (z, y)
// order, it can ride along the time step's sweep as the kinetic energy does (row_energy.hpp:
// the in-place kernel hands over each row's node masses and |u|^2, lbm/row_moments.hpp, so no
// loads of its own) and gives the same answer, to the last bit, as the separate pass, whatever
// order the sweep takes its rows in.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "winglbm/grid/field.hpp"
#include "winglbm/lattice/d3q15.hpp"
#include "winglbm/lattice/population_slots.hpp"
#include "winglbm/lbm/row_lanes.hpp"

namespace winglbm {

// The nodes of this rank's box that lie within a finer level, kept per axis: local node
// (x, y, z) is covered when axis[0][x], axis[1][y] and axis[2][z] all are.
struct AxisCover {
  std::array<std::vector<char>, 3> axis;
};

class RowHealth {
 public:
  // This rank's result, nodes in local coordinates.
  struct Summary {
    double mass = 0;     // rows added in (z, y) order
    double speed2 = -1;  // the largest |u|^2 of a finite node (-1: none)
    Index3 fastest{0, 0, 0};
    bool non_finite = false;
    Index3 first_non_finite{0, 0, 0};  // in (z, y, x) order
  };

  void start(const Index3& interior, std::vector<AxisCover> covers) {
    n_ = interior;
    covers_ = std::move(covers);
    over_.clear();
    over_.reserve(covers_.size());  // measure_row then never allocates
    rows_.assign(std::size_t(n_[1]) * n_[2], Row{});
    mass_.resize(std::size_t(n_[0]));
    u2_.resize(std::size_t(n_[0]));
  }

  // Row (y, z), with f_i of node k at data[slots.at[i] + k]: each node's mass and |u|^2 by
  // row_moments (row_lanes.hpp), then finish_row.
  template <class T>
  void measure_row(const Field<T>& f, const PopulationSlots& slots, int y, int z) {
    row_moments(f, slots, y, z, mass_.data(), u2_.data());
    finish_row(y, z, mass_.data(), u2_.data());
  }
  // The row's result from its nodes' mass and |u|^2 (node x at [x], as lane_moments gives
  // them, here or in the sweep: lbm/row_moments.hpp). Never inlined: the sweep's and the
  // separate pass's results are then one machine code, so the same bits.
  __attribute__((noinline)) void finish_row(int y, int z, const double* node_mass,
                                            const double* node_u2) {
    over_.clear();  // the covers that hold the row's (y, z)
    for (const AxisCover& c : covers_)
      if (c.axis[1][std::size_t(y)] && c.axis[2][std::size_t(z)]) over_.push_back(&c);
    Row r;
    if (over_.empty() && scan_uncovered(r, node_mass, node_u2)) {
      rows_[std::size_t(z) * n_[1] + y] = r;
      return;
    }
    double mass[4] = {0, 0, 0, 0};  // four chains of additions (x mod 4), added at the end
    for (int x = 0; x < n_[0]; ++x) {
      bool covered = false;
      for (const AxisCover* c : over_) covered = covered || c->axis[0][std::size_t(x)];
      if (covered) continue;
      const double m = node_mass[x], u2 = node_u2[x];
      mass[x & 3] += m;
      if (!std::isfinite(m) || !std::isfinite(u2)) {
        if (r.first_non_finite < 0) r.first_non_finite = x;
      } else if (u2 > r.speed2) {
        r.speed2 = u2;
        r.fastest = x;
      }
    }
    r.mass = (mass[0] + mass[1]) + (mass[2] + mass[3]);
    rows_[std::size_t(z) * n_[1] + y] = r;
  }
  template <class T>
  void measure_all(const Field<T>& f, const PopulationSlots& slots) {
    for (int z = 0; z < n_[2]; ++z)
      for (int y = 0; y < n_[1]; ++y) measure_row(f, slots, y, z);
  }

  Summary summary() const {
    Summary s;
    for (int z = 0; z < n_[2]; ++z)
      for (int y = 0; y < n_[1]; ++y) {
        const Row& r = rows_[std::size_t(z) * n_[1] + y];
        s.mass += r.mass;
        if (!s.non_finite && r.first_non_finite >= 0) {
          s.non_finite = true;
          s.first_non_finite = {r.first_non_finite, y, z};
        }
        if (r.speed2 > s.speed2) {
          s.speed2 = r.speed2;
          s.fastest = {r.fastest, y, z};
        }
      }
    return s;
  }

 private:
  struct Row {
    double mass = 0, speed2 = -1;
    int fastest = 0, first_non_finite = -1;
  };

  // The scan of measure_row for a row with no covered node, four nodes at a time: the four
  // chains of the mass are the vector's lanes, so the same additions in the same order; the
  // largest |u|^2 is the vectors' maximum, and the fastest node the first x that has it (as
  // the scan's strict comparison picks). False, and nothing set, if a node is not finite: the
  // scan then finds it. (About twice as fast as the scalar scan: docs/performance.md.)
  bool scan_uncovered(Row& r, const double* node_mass, const double* node_u2) const {
    typedef double V4 __attribute__((vector_size(4 * sizeof(double))));
    const int n = n_[0];
    V4 mass = {0, 0, 0, 0}, faults = {0, 0, 0, 0}, top = {-1, -1, -1, -1};
    int x = 0;
    for (; x + 4 <= n; x += 4) {
      V4 m, u2;
      __builtin_memcpy(&m, node_mass + x, sizeof m);
      __builtin_memcpy(&u2, node_u2 + x, sizeof u2);
      mass += m;
      faults += m * 0.0 + u2 * 0.0;  // 0 where finite, NaN where not
      top = u2 > top ? u2 : top;
    }
    double chain[4] = {mass[0], mass[1], mass[2], mass[3]};
    double speed2 = std::max(std::max(top[0], top[1]), std::max(top[2], top[3]));
    bool finite = (faults[0] + faults[1]) + (faults[2] + faults[3]) == 0;
    for (; x < n; ++x) {
      const double m = node_mass[x], u2 = node_u2[x];
      chain[x & 3] += m;
      finite = finite && std::isfinite(m) && std::isfinite(u2);
      speed2 = std::max(speed2, u2);
    }
    if (!finite) return false;
    r.mass = (chain[0] + chain[1]) + (chain[2] + chain[3]);
    if (n > 0) {
      r.speed2 = speed2;
      r.fastest = int(std::find(node_u2, node_u2 + n, speed2) - node_u2);
    }
    return true;
  }

  Index3 n_{0, 0, 0};
  std::vector<AxisCover> covers_;
  std::vector<const AxisCover*> over_;  // measure_row's covers of its row
  std::vector<Row> rows_;
  std::vector<double> mass_, u2_;  // measure_row's, of one row
};

}  // namespace winglbm
