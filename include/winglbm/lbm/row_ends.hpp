// Row ends: the populations of some rows' end nodes (x = 0 and x = nx - 1 of the rank's box),
// handed to the next in-place sweep instead of stored, so that the sweep relaxes them in place
// of what its loads bring (lbm/stream_collide_aa.hpp). The fine block's interface layer on its
// x faces is such a set (refinement/coarse_to_fine.hpp): there each node is the only one of
// its row in each of its 15 cache lines that the fill writes, and storing it costs the fill a
// read and a write of 15 lines per node that the sweep then loads again. A slot of the in-place
// state is read by one node only (its own relaxation), so relaxing the handed values gives the
// state of storing them first, bit for bit, as long as nothing else reads those slots in
// between.
#pragma once

#include <cstdint>
#include <vector>

#include "winglbm/grid/field.hpp"
#include "winglbm/lattice/d3q15.hpp"

namespace winglbm {

template <class T>
struct RowEnds {
  static constexpr int stride = 16;  // values per node: the 15 populations and a pad
  int ny = 0;                        // of the rank's box
  // Per local row r = y + ny z: the index of the values of its node x = 0 (side 0) or
  // x = nx - 1 (side 1), -1 where that node is not handed.
  std::vector<std::int32_t> node[2];
  std::vector<T> values;  // handed node k's f_i at values[k stride + i]

  const T* at(int side, int y, int z) const {
    const std::int32_t k = node[side][std::size_t(y) + std::size_t(ny) * std::size_t(z)];
    return k < 0 ? nullptr : values.data() + std::size_t(k) * stride;
  }
  // Stores the handed values of the rows y in [y_lo, y_hi), z in [z_lo, z_hi) where a sweep
  // would load them: f_i of node x at f.component(0)[f.index(x, y, z) + load[i]].
  void store_rows(Field<T>& f, const std::int64_t (&load)[d3q15::Q], int y_lo, int y_hi, int z_lo,
                  int z_hi) const {
    const int nx = f.interior()[0];
    for (int z = z_lo; z < z_hi; ++z)
      for (int y = y_lo; y < y_hi; ++y)
        for (int side = 0; side < 2; ++side)
          if (const T* v = at(side, y, z)) {
            T* p = f.component(0) + f.index(side == 0 ? 0 : nx - 1, y, z);
            for (int i = 0; i < d3q15::Q; ++i) p[load[i]] = v[i];
          }
  }
  // The same for every row of the field.
  void store_all(Field<T>& f, const std::int64_t (&load)[d3q15::Q]) const {
    store_rows(f, load, 0, f.interior()[1], 0, f.interior()[2]);
  }
};

}  // namespace winglbm
