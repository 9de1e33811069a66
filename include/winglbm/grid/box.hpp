// Integer boxes of lattice nodes: [lo, hi) on each axis, in a level's global node indices.
#pragma once

#include <array>
#include <cstdint>

namespace winglbm {

using Index3 = std::array<int, 3>;

struct Box {
  Index3 lo{0, 0, 0};
  Index3 hi{0, 0, 0};  // one past the last node

  int size(int axis) const { return hi[axis] - lo[axis]; }
  Index3 extent() const { return {size(0), size(1), size(2)}; }
  std::int64_t cells() const {
    return std::int64_t(size(0)) * std::int64_t(size(1)) * std::int64_t(size(2));
  }
  bool empty() const { return size(0) <= 0 || size(1) <= 0 || size(2) <= 0; }
  bool contains(const Index3& p) const {
    for (int a = 0; a < 3; ++a)
      if (p[a] < lo[a] || p[a] >= hi[a]) return false;
    return true;
  }
};

inline Box intersect(const Box& a, const Box& b) {
  Box r;
  for (int k = 0; k < 3; ++k) {
    r.lo[k] = a.lo[k] > b.lo[k] ? a.lo[k] : b.lo[k];
    r.hi[k] = a.hi[k] < b.hi[k] ? a.hi[k] : b.hi[k];
    if (r.hi[k] < r.lo[k]) r.hi[k] = r.lo[k];
  }
  return r;
}

// Calls fn(x, y, z) for every node of the box, x fastest.
template <class Fn>
inline void for_each_node(const Box& b, Fn&& fn) {
  for (int z = b.lo[2]; z < b.hi[2]; ++z)
    for (int y = b.lo[1]; y < b.hi[1]; ++y)
      for (int x = b.lo[0]; x < b.hi[0]; ++x) fn(x, y, z);
}

// Calls fn(m, dx, dy, dz) for each of the 27 nodes m = p + (dx, dy, dz), dx, dy, dz in
// {-1, 0, 1} (z slowest, x fastest), on a grid of n nodes per axis: wrapped on a periodic
// axis, skipped where they fall outside a non-periodic one.
template <class Fn>
inline void for_each_neighbour(const Index3& p, const Index3& n,
                               const std::array<bool, 3>& periodic, Fn&& fn) {
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        Index3 m{p[0] + dx, p[1] + dy, p[2] + dz};
        bool inside = true;
        for (int a = 0; a < 3; ++a) {
          if (periodic[a])
            m[a] = (m[a] + n[a]) % n[a];
          else if (m[a] < 0 || m[a] >= n[a])
            inside = false;
        }
        if (inside) fn(m, dx, dy, dz);
      }
}

}  // namespace winglbm
