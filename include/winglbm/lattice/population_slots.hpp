// Where the post-streaming population f_i of a node is stored between steps in a field of
// structure-of-arrays layout (grid/field.hpp; any type with stride(), sy() and sz()). With two
// arrays, or with one array in place (stream_collide_aa.hpp) after an odd step, f_i(x) lies in
// component i at x ("canonical"); after an even in-place step it lies in component i' at
// x - c_i ("swapped"). Every reader and writer of the state between steps (walls, forces, the
// immersed boundary, moments, output, checkpoints, the grid interface) goes through this map:
// f_i of the node at linear index k is data[at[i] + k], data = field.component(0).
#pragma once

#include <cstdint>

#include "winglbm/lattice/d3q15.hpp"

namespace winglbm {

enum class Parity { canonical, swapped };

struct PopulationSlots {
  std::int64_t at[d3q15::Q];

  template <class F>
  static PopulationSlots of(const F& f, Parity parity) {
    using namespace d3q15;
    PopulationSlots s;
    for (int i = 0; i < Q; ++i)
      s.at[i] =
          parity == Parity::canonical ? i * f.stride() : opposite[i] * f.stride() - offset_of(f, i);
    return s;
  }
  // Component i at x + c_i: where the odd sweep writes g_i of node x (and reads f_{i'}).
  template <class F>
  static PopulationSlots pushed(const F& f) {
    PopulationSlots s;
    for (int i = 0; i < d3q15::Q; ++i) s.at[i] = i * f.stride() + offset_of(f, i);
    return s;
  }
  // The linear offset of c_i within one component.
  template <class F>
  static std::int64_t offset_of(const F& f, int i) {
    return d3q15::cx[i] + d3q15::cy[i] * f.sy() + d3q15::cz[i] * f.sz();
  }
};

}  // namespace winglbm
