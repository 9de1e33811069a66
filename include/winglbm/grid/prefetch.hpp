// Software prefetch of one node's values in every component of a Field.
//
// Why: the grid interface visits nodes one by one in all 15 components. On the block's
// x-faces consecutive nodes lie in different rows, so each node needs its own cache line in
// each component (15 lines for at most 3 useful values each), and the hardware prefetchers do
// not follow the pattern: measured on this project's machine (AMD EPYC, fine level 61^3),
// reading f - f^eq of the x-face stencil nodes took 100 ns per node against 25 ns for the
// same number of nodes on a z-face. Asking for the lines of the node `ahead` places later
// keeps ~16 nodes' lines in flight: 35 ns per node (61^3) and 55 ns (121^3) in the same
// measurement. tests/bench has nothing to do with it: it changes no value.
#pragma once

#include <cstdint>

#include "winglbm/grid/field.hpp"

namespace winglbm {

// How many nodes ahead the interface loops ask for: 12-48 measured alike (61^3), 6 slower.
inline constexpr std::size_t prefetch_ahead = 16;

template <class T>
inline void prefetch_node_read(const Field<T>& f, std::int64_t offset) {
  const T* p = f.component(0) + offset;
  for (int c = 0; c < f.components(); ++c) __builtin_prefetch(p + c * f.stride(), 0, 3);
}

template <class T>
inline void prefetch_node_write(Field<T>& f, std::int64_t offset) {
  T* p = f.component(0) + offset;
  for (int c = 0; c < f.components(); ++c) __builtin_prefetch(p + c * f.stride(), 1, 3);
}

}  // namespace winglbm
