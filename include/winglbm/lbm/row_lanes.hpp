// How the row-by-row diagnostics (row_energy.hpp, row_health.hpp) read a row: eight
// consecutive nodes' f_i as vectors of doubles, float populations widened, and each node's two
// numbers they need, its mass and |u|^2. The time step's sweep computes the same two numbers
// from the populations it has just loaded (lbm/row_moments.hpp), so that a diagnostic of the
// state at the start of a step costs the sweep no loads of its own.
#pragma once

#include "winglbm/common/inline.hpp"
#include "winglbm/grid/field.hpp"
#include "winglbm/lattice/d3q15.hpp"
#include "winglbm/lattice/population_slots.hpp"

namespace winglbm {

typedef double RowLanes __attribute__((vector_size(8 * sizeof(double))));

// f_i of nodes x .. x + 7 of a row whose f_i of node k is at row[i][k].
template <class T>
inline void load_row_lanes(const T* const* row, int x, RowLanes (&fi)[d3q15::Q]) {
  typedef T Lanes __attribute__((vector_size(8 * sizeof(T))));
  for (int i = 0; i < d3q15::Q; ++i) {
    Lanes v;
    __builtin_memcpy(&v, row[i] + x, sizeof v);
    fi[i] = __builtin_convertvector(v, RowLanes);
  }
}

// Per lane (node) of fi: mass[l] = sum f_i in the order i = 0 .. 14 and u2[l] = |u|^2, u of
// eq. (A.6). Inlined in the sweeps' kernel and in the separate passes alike: a node's two
// numbers have the same bits in all of them (tests/lbm/test_row_energy.cpp and
// tests/app/test_health.cpp compare the two bitwise). (A call that is never inlined would
// guarantee it by construction, but in the odd in-place sweep it made the kernel save and
// restore its registers around each line's call: docs/design/kernel.md.)
WINGLBM_INLINE void lane_moments(const RowLanes (&fi)[d3q15::Q], double* mass, double* u2) {
  RowLanes m = fi[0];
  for (int i = 1; i < d3q15::Q; ++i) m += fi[i];
  const d3q15::Velocity<RowLanes> u = d3q15::velocity(fi);
  const RowLanes s = u.x * u.x + u.y * u.y + u.z * u.z;
  __builtin_memcpy(mass, &m, sizeof m);
  __builtin_memcpy(u2, &s, sizeof s);
}

// mass and u2 of the n nodes of a row whose f_i of node k is at row[i][k], node x at [x]:
// eight at a time, the last ones in a vector padded with zeros.
template <class T>
inline void row_moments(const T* const* row, int n, double* mass, double* u2) {
  int x = 0;
  for (; x + 8 <= n; x += 8) {
    RowLanes fi[d3q15::Q];
    load_row_lanes(row, x, fi);
    lane_moments(fi, mass + x, u2 + x);
  }
  if (x == n) return;
  RowLanes fi[d3q15::Q] = {};
  for (int i = 0; i < d3q15::Q; ++i)
    for (int k = x; k < n; ++k) fi[i][k - x] = double(row[i][k]);
  double m[8], s[8];
  lane_moments(fi, m, s);
  for (int k = x; k < n; ++k) {
    mass[k] = m[k - x];
    u2[k] = s[k - x];
  }
}

// The same for local row (y, z) of a level's state, f_i of node k at data[slots.at[i] + k].
template <class T>
inline void row_moments(const Field<T>& f, const PopulationSlots& slots, int y, int z, double* mass,
                        double* u2) {
  const T* row[d3q15::Q];
  for (int i = 0; i < d3q15::Q; ++i) row[i] = f.component(0) + slots.at[i] + f.index(0, y, z);
  row_moments(row, f.interior()[0], mass, u2);
}

}  // namespace winglbm
