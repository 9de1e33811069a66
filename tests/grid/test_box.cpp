// Box, intersect and for_each_node (grid/box.hpp) against brute-force enumeration of the
// nodes of small integer boxes: the reference is the definition [lo, hi) per axis.
#include <gtest/gtest.h>

#include <set>
#include <tuple>
#include <vector>

#include "winglbm/grid/box.hpp"

using namespace winglbm;

namespace {

using Node = std::tuple<int, int, int>;

// The nodes of [lo, hi), enumerated from the definition over a frame that holds every box here.
std::set<Node> nodes_of(const Box& b) {
  std::set<Node> s;
  for (int z = -6; z < 7; ++z)
    for (int y = -6; y < 7; ++y)
      for (int x = -6; x < 7; ++x)
        if (x >= b.lo[0] && x < b.hi[0] && y >= b.lo[1] && y < b.hi[1] && z >= b.lo[2] &&
            z < b.hi[2])
          s.insert({x, y, z});
  return s;
}

std::vector<Box> sample_boxes() {
  return {Box{{0, 0, 0}, {3, 2, 4}},    Box{{-2, 1, 0}, {2, 5, 1}}, Box{{1, 1, 1}, {1, 3, 3}},
          Box{{-5, -5, -5}, {5, 5, 5}}, Box{{2, -3, 0}, {4, 0, 6}}, Box{{0, 0, 0}, {0, 0, 0}},
          Box{{3, 3, 3}, {2, 4, 4}}};
}

}  // namespace

TEST(Box, SizeCellsEmptyContains) {
  for (const Box& b : sample_boxes()) {
    const std::set<Node> s = nodes_of(b);
    EXPECT_EQ(b.empty(), s.empty());
    if (!b.empty()) {
      EXPECT_EQ(b.cells(), std::int64_t(s.size()));
      for (int a = 0; a < 3; ++a) EXPECT_GT(b.size(a), 0);
    }
    for (int z = -6; z < 7; ++z)
      for (int y = -6; y < 7; ++y)
        for (int x = -6; x < 7; ++x)
          EXPECT_EQ(b.contains({x, y, z}), s.count({x, y, z}) == 1) << x << " " << y << " " << z;
  }
}

TEST(Box, IntersectIsTheCommonNodes) {
  for (const Box& a : sample_boxes())
    for (const Box& b : sample_boxes()) {
      const Box r = intersect(a, b);
      std::set<Node> common;
      for (const Node& n : nodes_of(a))
        if (nodes_of(b).count(n)) common.insert(n);
      EXPECT_EQ(nodes_of(r), common);
      EXPECT_EQ(r.empty(), common.empty());
      for (int k = 0; k < 3; ++k) EXPECT_GE(r.hi[k], r.lo[k]);  // never a negative size
    }
}

TEST(Box, ForEachNodeVisitsEveryNodeOnceXFastest) {
  const Box b{{-1, 2, 0}, {2, 4, 3}};
  std::vector<Node> visited;
  for_each_node(b, [&](int x, int y, int z) { visited.push_back({x, y, z}); });
  std::vector<Node> expected;  // x fastest, then y, then z
  for (int z = 0; z < 3; ++z)
    for (int y = 2; y < 4; ++y)
      for (int x = -1; x < 2; ++x) expected.push_back({x, y, z});
  EXPECT_EQ(visited, expected);
  int calls = 0;
  for_each_node(Box{{0, 0, 0}, {0, 5, 5}}, [&](int, int, int) { ++calls; });
  EXPECT_EQ(calls, 0);
}
