// Field<T> (grid/field.hpp) against what its header promises, checked by brute force over
// every node of small fields: local coordinates -1 .. n run over owned nodes and one ghost
// layer, each (component, node) has its own element, components are `stride` apart, x runs
// fastest, and every row starts on a 64-byte boundary. References: the definitions in the
// header's comments (structure of arrays, x fastest, rows padded to 64 bytes).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <set>

#include "winglbm/grid/field.hpp"

using namespace winglbm;

namespace {

template <class T>
void check_layout(int components, const Index3& n) {
  Field<T> f(components, n);
  ASSERT_EQ(f.components(), components);
  ASSERT_EQ(f.interior(), n);
  const std::int64_t per_line = 64 / sizeof(T);
  // The row holds the n_x owned nodes and two ghosts, padded up to a whole number of lines.
  EXPECT_GE(f.sy(), n[0] + 2);
  EXPECT_LT(f.sy(), n[0] + 2 + per_line);
  EXPECT_EQ(f.sy() % per_line, 0);
  EXPECT_EQ(f.sz(), f.sy() * (n[1] + 2));
  // Components lie at least one box apart, padded by less than a 4 KiB page of lines.
  EXPECT_GE(f.stride(), f.sz() * (n[2] + 2));
  EXPECT_LT(f.stride(), f.sz() * (n[2] + 2) + 64 * per_line);
  EXPECT_EQ(f.stride() % per_line, 0);
  EXPECT_EQ(f.bytes(), std::size_t(f.stride()) * components * sizeof(T));
  EXPECT_EQ(Field<T>::bytes_for(components, n), f.bytes());

  // Every element starts at zero, and every (component, node) of the padded box is distinct
  // and inside the allocation.
  std::set<const T*> seen;
  const T* first = f.component(0);
  const T* end = first + f.stride() * components;
  for (int c = 0; c < components; ++c)
    for (int z = -1; z <= n[2]; ++z)
      for (int y = -1; y <= n[1]; ++y) {
        // Each row (x = -1 .. n_x) starts on a 64-byte line.
        EXPECT_EQ(reinterpret_cast<std::uintptr_t>(&f(c, -1, y, z)) % 64, 0u);
        for (int x = -1; x <= n[0]; ++x) {
          const T* p = &f(c, x, y, z);
          EXPECT_EQ(*p, T(0));
          EXPECT_GE(p, first);
          EXPECT_LT(p, end);
          EXPECT_TRUE(seen.insert(p).second) << c << " " << x << " " << y << " " << z;
          // x fastest, then y, then z; components stride() apart.
          EXPECT_EQ(p - first, c * f.stride() + (z + 1) * f.sz() + (y + 1) * f.sy() + (x + 1));
          EXPECT_EQ(f.index(x, y, z), p - f.component(c));
        }
      }
  EXPECT_EQ(seen.size(), std::size_t(components) * (n[0] + 2) * (n[1] + 2) * (n[2] + 2));
}

// A value that differs for every (component, node) of the small fields below.
double code(int c, int x, int y, int z) {
  return 1000.0 * c + 100.0 * (z + 1) + 10.0 * (y + 1) + x + 1;
}

}  // namespace

TEST(Field, LayoutDouble) {
  check_layout<double>(15, {5, 4, 3});
  check_layout<double>(1, {8, 1, 2});  // a row that fills its line exactly (8 + 2 > 8: two)
  check_layout<double>(3, {6, 3, 2});  // n_x + 2 = 8 doubles: exactly one line
}

TEST(Field, LayoutFloat) {
  check_layout<float>(15, {5, 4, 3});
  check_layout<float>(2, {14, 2, 2});  // n_x + 2 = 16 floats: exactly one line
}

// The 4K-aliasing guard (the header's padded_stride): boxes whose plain component distance,
// sz * (nz + 2), is an exact multiple of 4096 bytes (n_x = 254: rows of 256 values, and 8 x 8 or
// 8 x 16 rows per component) get a stride that keeps every pair of components' same node at least
// 256 bytes from a multiple of 4 KiB. The reference is that distance computed here by brute force
// over the pairs; 256 bytes is attainable for 15 components (a stride of 20 lines mod 64 gives it).
template <class T>
void check_no_4k_aliasing(const Index3& n) {
  Field<T> f(15, n);
  const std::int64_t plain_bytes = f.sz() * (n[2] + 2) * std::int64_t(sizeof(T));
  ASSERT_EQ(plain_bytes % 4096, 0) << "the case must start from an aliasing distance";
  const auto a = reinterpret_cast<std::uintptr_t>(f.component(0));
  for (int c1 = 0; c1 < 15; ++c1)
    for (int c2 = c1 + 1; c2 < 15; ++c2) {
      const auto b = reinterpret_cast<std::uintptr_t>(f.component(c2)) -
                     reinterpret_cast<std::uintptr_t>(f.component(c1));
      const auto r = b % 4096;
      EXPECT_GE(std::min(r, 4096 - r), 256u) << "components " << c1 << " and " << c2;
    }
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(f.component(14)) % 64, a % 64);
  EXPECT_LT(f.stride() * std::int64_t(sizeof(T)), plain_bytes + 4096);
}

TEST(Field, ComponentsDoNotAlias4KiB) {
  check_no_4k_aliasing<double>({254, 6, 6});
  check_no_4k_aliasing<double>({254, 6, 14});
  check_no_4k_aliasing<float>({254, 6, 6});
  // A box whose plain distance is already safe keeps it: rows of 168 doubles (21 lines), 4 x 17
  // rows, 1428 lines = 20 mod 64, the residue of the 160^3 benchmark box (1280 bytes mod 4096).
  Field<double> f(15, {160, 2, 15});
  EXPECT_EQ(f.stride(), f.sz() * 17);
}

TEST(Field, WritesReachOnlyTheirElement) {
  const Index3 n{4, 3, 5};
  Field<double> f(4, n);
  for (int c = 0; c < 4; ++c)
    for (int z = -1; z <= n[2]; ++z)
      for (int y = -1; y <= n[1]; ++y)
        for (int x = -1; x <= n[0]; ++x) f(c, x, y, z) = code(c, x, y, z);
  for (int c = 0; c < 4; ++c)
    for (int z = -1; z <= n[2]; ++z)
      for (int y = -1; y <= n[1]; ++y)
        for (int x = -1; x <= n[0]; ++x) ASSERT_EQ(f(c, x, y, z), code(c, x, y, z));
  f.fill(2.5);
  for (int c = 0; c < 4; ++c) EXPECT_EQ(f(c, n[0], n[1], n[2]), 2.5);
}

TEST(Field, SwapExchangesShapeAndData) {
  Field<double> a(2, {3, 3, 3}), b(15, {5, 2, 4});
  a(1, 2, 2, 2) = 7;
  b(14, -1, -1, -1) = 9;
  a.swap(b);
  EXPECT_EQ(a.components(), 15);
  EXPECT_EQ(a.interior(), (Index3{5, 2, 4}));
  EXPECT_EQ(a(14, -1, -1, -1), 9);
  EXPECT_EQ(b.components(), 2);
  EXPECT_EQ(b.interior(), (Index3{3, 3, 3}));
  EXPECT_EQ(b(1, 2, 2, 2), 7);
  EXPECT_EQ(b.stride(), Field<double>(2, {3, 3, 3}).stride());
}
