// What the run's health check (app/health.hpp) needs of a level's state, one row (fixed y, z)
// at a time: the row's mass (the sum of its populations), its fastest node and its first
// non-finite node, leaving out the nodes under a finer level (their values there are
// restricted from that level, refinement/restriction.hpp, so a fault is named where it was
// computed and each point of the domain is counted once). Kept per row and combined in (z, y)
// order, it can ride along the time step's sweep as the kinetic energy does (row_energy.hpp:
// Level::step reads each row just before the kernel does, so no pass of its own over memory)
// and gives the same answer, to the last bit, as the separate pass, whatever order the sweep
// takes its rows in.
#pragma once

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

  // Row (y, z), with f_i of node k at data[slots.at[i] + k]. Never inlined: the sweep's and the
  // separate pass's results are then one machine code, so the same bits.
  template <class T>
  __attribute__((noinline)) void measure_row(const Field<T>& f, const PopulationSlots& slots, int y,
                                             int z) {
    const T* row[d3q15::Q];
    for (int i = 0; i < d3q15::Q; ++i) row[i] = f.component(0) + slots.at[i] + f.index(0, y, z);
    nodes(row);
    over_.clear();  // the covers that hold the row's (y, z)
    for (const AxisCover& c : covers_)
      if (c.axis[1][std::size_t(y)] && c.axis[2][std::size_t(z)]) over_.push_back(&c);
    Row r;
    double mass[4] = {0, 0, 0, 0};  // four chains of additions (x mod 4), added at the end
    for (int x = 0; x < n_[0]; ++x) {
      bool covered = false;
      for (const AxisCover* c : over_) covered = covered || c->axis[0][std::size_t(x)];
      if (covered) continue;
      const double m = mass_[std::size_t(x)], u2 = u2_[std::size_t(x)];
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

  // Per node of the row its mass, sum f_i in the order i = 0 .. 14 in double, and |u|^2 with u
  // of eq. (A.6), eight nodes at a time as vectors of doubles (float populations widened), then
  // the last ones one by one, into mass_ and u2_ (in L1 for the scan above).
  template <class T>
  void nodes(const T* const* row) {
    typedef RowLanes V;
    const int n = n_[0];
    int x = 0;
    for (; x + 8 <= n; x += 8) {
      V fi[d3q15::Q];
      load_row_lanes(row, x, fi);
      V m = fi[0];
      for (int i = 1; i < d3q15::Q; ++i) m += fi[i];
      const d3q15::Velocity<V> u = d3q15::velocity(fi);
      const V s = u.x * u.x + u.y * u.y + u.z * u.z;
      __builtin_memcpy(mass_.data() + x, &m, sizeof m);
      __builtin_memcpy(u2_.data() + x, &s, sizeof s);
    }
    for (; x < n; ++x) {
      double fi[d3q15::Q];
      for (int i = 0; i < d3q15::Q; ++i) fi[i] = double(row[i][x]);
      double m = fi[0];
      for (int i = 1; i < d3q15::Q; ++i) m += fi[i];
      const d3q15::Velocity<double> u = d3q15::velocity(fi);
      mass_[std::size_t(x)] = m;
      u2_[std::size_t(x)] = u.x * u.x + u.y * u.y + u.z * u.z;
    }
  }

  Index3 n_{0, 0, 0};
  std::vector<AxisCover> covers_;
  std::vector<const AxisCover*> over_;  // measure_row's covers of its row
  std::vector<Row> rows_;
  std::vector<double> mass_, u2_;
};

}  // namespace winglbm
