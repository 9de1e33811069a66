// Software prefetch of one node's values in every component of a Field.
//
// Why: the grid interface visits nodes one by one in all 15 components. On the block's
// x-faces consecutive nodes lie in different rows, so each node needs its own cache line in
// each component, and the hardware prefetchers do not follow the pattern; asking for the
// lines of the node `ahead` places later keeps them in flight (docs/design/kernel.md has the
// measurements). It changes no value.
#pragma once

#include <cstdint>

#include "winglbm/grid/field.hpp"
#include "winglbm/lattice/population_slots.hpp"

namespace winglbm {

// How many nodes ahead the interface loops ask for (docs/design/kernel.md).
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

// The same for the 15 populations of the node at `offset` of a population field whose values
// lie where `slots` says (lattice/population_slots.hpp; data = component(0)).
template <class T>
inline void prefetch_populations_read(const T* data, const PopulationSlots& slots,
                                      std::int64_t offset) {
  for (int i = 0; i < d3q15::Q; ++i) __builtin_prefetch(data + slots.at[i] + offset, 0, 3);
}

template <class T>
inline void prefetch_populations_write(T* data, const PopulationSlots& slots, std::int64_t offset) {
  for (int i = 0; i < d3q15::Q; ++i) __builtin_prefetch(data + slots.at[i] + offset, 1, 3);
}

// The cache lines of `bytes` contiguous bytes from `p`, for reading: every line they touch,
// `p` on a line boundary or not.
inline void prefetch_lines_read(const void* p, std::size_t bytes) {
  const char* c = static_cast<const char*>(p);
  const std::size_t lead = reinterpret_cast<std::uintptr_t>(p) % 64;
  for (std::size_t b = 0; b < bytes + lead; b += 64) __builtin_prefetch(c - lead + b, 0, 3);
}

}  // namespace winglbm
