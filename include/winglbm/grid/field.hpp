// A field of `components` values per node on one rank's box, in structure-of-arrays order
// (component-major, x fastest) with one ghost layer on every side. It knows nothing of MPI:
// the halo exchanges (parallel/population_halo.hpp, parallel/face_exchange.hpp) read and
// write its ghost and boundary layers.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <utility>

#include "winglbm/grid/box.hpp"
#include "winglbm/grid/large_array.hpp"

namespace winglbm {

template <class T>
class Field {
 public:
  Field() = default;
  // `interior`: the number of owned nodes per axis. Local node coordinates run from -1
  // (ghost) through 0 .. n-1 (owned) to n (ghost).
  // Every value zero.
  Field(int components, Index3 interior) : Field(components, interior, Uninitialised{}) {
    fill(T(0));
  }
  // Values left as the allocation has them, for a field its user writes in full before it
  // reads (field files' moments): no pass over memory to zero it.
  struct Uninitialised {};
  Field(int components, Index3 interior, Uninitialised) : components_(components), n_(interior) {
    sy_ = padded_row(n_[0]);
    sz_ = sy_ * (n_[1] + 2);
    stride_ = padded_stride(sz_ * (n_[2] + 2), components_);
    // On 2 MiB pages when large (grid/large_array.hpp).
    data_ = allocate_large<T>(std::size_t(stride_) * components_);
  }

  int components() const { return components_; }
  const Index3& interior() const { return n_; }
  std::int64_t stride() const { return stride_; }  // distance between components
  std::int64_t sy() const { return sy_; }
  std::int64_t sz() const { return sz_; }
  std::size_t bytes() const { return std::size_t(stride_) * components_ * sizeof(T); }
  // bytes() of a field not yet allocated (memory estimates).
  static std::size_t bytes_for(int components, const Index3& interior) {
    const std::int64_t plain = padded_row(interior[0]) * (interior[1] + 2) * (interior[2] + 2);
    return std::size_t(padded_stride(plain, components)) * components * sizeof(T);
  }

  // Linear offset of local node (x, y, z) within one component.
  std::int64_t index(int x, int y, int z) const {
    return std::int64_t(z + 1) * sz_ + std::int64_t(y + 1) * sy_ + (x + 1);
  }
  T* component(int c) { return data_.get() + std::int64_t(c) * stride_; }
  const T* component(int c) const { return data_.get() + std::int64_t(c) * stride_; }
  T& operator()(int c, int x, int y, int z) { return component(c)[index(x, y, z)]; }
  const T& operator()(int c, int x, int y, int z) const { return component(c)[index(x, y, z)]; }

  void fill(T v) {
    T* d = data_.get();
    for (std::int64_t k = 0; k < stride_ * components_; ++k) d[k] = v;
  }
  void swap(Field& other) noexcept {
    std::swap(components_, other.components_);
    std::swap(n_, other.n_);
    std::swap(sy_, other.sy_);
    std::swap(sz_, other.sz_);
    std::swap(stride_, other.stride_);
    data_.swap(other.data_);
  }

 private:
  // Rows padded to 64 bytes so that every row of every component starts aligned.
  static std::int64_t padded_row(int nx) {
    const std::int64_t per_line = 64 / sizeof(T);
    return ((nx + 2 + per_line - 1) / per_line) * per_line;
  }
  // The distance between components: at least the box's sz * (nz + 2), padded by up to 63
  // lines so that the same node of two components never lies within 4 lines (256 bytes) of a
  // multiple of 4 KiB from another. The processor matches a load against earlier stores by the
  // address's low 12 bits first (4K aliasing): a stride of exactly 0 mod 4096 bytes made the
  // even in-place sweep 2.5 times slower (35.9 against 90 MLUPS, Zen 2, docs/design/kernel.md), and
  // box sizes that give it are common (nx = 126 or 254 in double with an even ny + 2). With 15
  // components 4 lines is the most any stride achieves (Dirichlet: some k <= 14 brings k m / 64
  // within 1/15 of an integer), so `target` is the best the component count allows, at most 4.
  static std::int64_t padded_stride(std::int64_t plain, int components) {
    constexpr int lines_per_page = 4096 / 64;
    const std::int64_t per_line = 64 / sizeof(T);
    const int base = int((plain / per_line) % lines_per_page);
    auto closest = [&](int m) {  // lines from the nearest multiple of 4 KiB, over the pairs
      int d = lines_per_page;
      for (int k = 1; k < components; ++k) {
        const int r = (k * m) % lines_per_page;
        d = std::min(d, std::min(r, lines_per_page - r));
      }
      return d;
    };
    int target = 0;
    for (int m = 0; m < lines_per_page; ++m) target = std::max(target, closest(m));
    target = std::min(target, 4);
    int pad = 0;
    while (closest((base + pad) % lines_per_page) < target) ++pad;
    return plain + pad * per_line;
  }
  int components_ = 0;
  Index3 n_{0, 0, 0};
  std::int64_t sy_ = 0, sz_ = 0, stride_ = 0;
  LargeArray<T> data_;
};

}  // namespace winglbm
