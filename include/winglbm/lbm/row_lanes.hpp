// How the row-by-row diagnostics (row_energy.hpp, row_health.hpp) read a row: eight
// consecutive nodes' f_i as vectors of doubles, float populations widened.
#pragma once

#include "winglbm/lattice/d3q15.hpp"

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

}  // namespace winglbm
