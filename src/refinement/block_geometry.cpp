#include "winglbm/refinement/block_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace winglbm {

namespace {

int wrap(int v, int period) { return ((v % period) + period) % period; }

double overlap(double a0, double a1, double b0, double b1) {
  return std::max(0.0, std::min(a1, b1) - std::max(a0, b0));
}

}  // namespace

Index3 BlockGeometry::coarse_nodes() const {
  Index3 n;
  for (int a = 0; a < 3; ++a) n[a] = domain_cells[a] / 2 + (periodic[a] ? 0 : 1);
  return n;
}

Index3 BlockGeometry::fine_nodes() const {
  Index3 n;
  for (int a = 0; a < 3; ++a)
    n[a] = faces[a][0] == FaceKind::periodic ? domain_cells[a] : extent[a] + 1;
  return n;
}

Index3 BlockGeometry::domain_fine_nodes() const {
  Index3 n;
  for (int a = 0; a < 3; ++a) n[a] = domain_cells[a] + (periodic[a] ? 0 : 1);
  return n;
}

int BlockGeometry::fine_position(int axis, int q) const {
  const int p = origin[axis] + q;
  return periodic[axis] ? wrap(p, domain_cells[axis]) : p;
}

int BlockGeometry::fine_index(int axis, int pos) const {
  int q = pos - origin[axis];
  if (periodic[axis]) q = wrap(q, domain_cells[axis]);
  return q >= 0 && q < fine_nodes()[axis] ? q : -1;
}

bool BlockGeometry::is_interface_node(const Index3& q) const {
  const Index3 n = fine_nodes();
  for (int a = 0; a < 3; ++a) {
    if (faces[a][0] == FaceKind::interface && q[a] == 0) return true;
    if (faces[a][1] == FaceKind::interface && q[a] == n[a] - 1) return true;
  }
  return false;
}

bool BlockGeometry::is_restricted(const Index3& coarse) const {
  Index3 q;
  for (int a = 0; a < 3; ++a) {
    q[a] = fine_index(a, 2 * coarse[a]);
    if (q[a] < 0) return false;
  }
  return !is_interface_node(q);
}

double BlockGeometry::fine_factor(int a, int q) const {
  if (faces[a][0] == FaceKind::periodic) return 1;
  // In block coordinates the block is [0, extent]; walls cut at the same planes.
  return overlap(q - 0.5, q + 0.5, 0, extent[a]);
}

double BlockGeometry::cell_factor(int a, int c) const {
  const int pos = 2 * c;
  return periodic[a] ? 2.0 : overlap(pos - 1, pos + 1, 0, domain_cells[a]);
}

double BlockGeometry::inside_factor(int a, int c) const {
  if (faces[a][0] == FaceKind::periodic) return cell_factor(a, c);
  // Block coordinates of the node; the block does not cover the whole periodic axis, so a
  // cell (side 2) around an even position overlaps at most one periodic image of it.
  int d = 2 * c - origin[a];
  if (periodic[a]) d = wrap(d, domain_cells[a]);
  return overlap(d - 1, d + 1, 0, extent[a]);  // the block lies inside the walls
}

double BlockGeometry::fine_weight(const Index3& q) const {
  return fine_factor(0, q[0]) * fine_factor(1, q[1]) * fine_factor(2, q[2]);
}

double BlockGeometry::coarse_weight(const Index3& c) const {
  const double cell = cell_factor(0, c[0]) * cell_factor(1, c[1]) * cell_factor(2, c[2]);
  return cell - inside_factor(0, c[0]) * inside_factor(1, c[1]) * inside_factor(2, c[2]);
}

std::int64_t BlockGeometry::fine_cells() const {
  const Index3 n = fine_nodes();
  return std::int64_t(n[0]) * n[1] * n[2];
}

std::int64_t BlockGeometry::coarse_cells() const {
  const Index3 n = coarse_nodes();
  return std::int64_t(n[0]) * n[1] * n[2];
}

namespace {

// Along one axis, how many of [lo, hi) satisfy `keep`.
template <class Keep>
std::int64_t count_axis(int lo, int hi, Keep keep) {
  std::int64_t n = 0;
  for (int i = lo; i < hi; ++i) n += keep(i);
  return n;
}

}  // namespace

std::int64_t BlockGeometry::interface_nodes_in(const Box& fine) const {
  const Index3 n = fine_nodes();
  std::int64_t inner = 1;
  for (int a = 0; a < 3; ++a)
    inner *= count_axis(fine.lo[a], fine.hi[a], [&](int q) {
      return !(faces[a][0] == FaceKind::interface && q == 0) &&
             !(faces[a][1] == FaceKind::interface && q == n[a] - 1);
    });
  return fine.cells() - inner;
}

bool BlockGeometry::restricted_along(int a, int c, bool beyond_wall) const {
  const Index3 n = fine_nodes(), nc = coarse_nodes();
  if (periodic[a]) c = ((c % nc[a]) + nc[a]) % nc[a];
  if (c < 0 || c >= nc[a]) return beyond_wall;
  const int q = fine_index(a, 2 * c);
  return q >= 0 && !(faces[a][0] == FaceKind::interface && q == 0) &&
         !(faces[a][1] == FaceKind::interface && q == n[a] - 1);
}

// Both sets are tensor products of per-axis sets.
std::int64_t BlockGeometry::restricted_nodes_in(const Box& coarse, bool deep) const {
  std::int64_t r = 1;
  for (int a = 0; a < 3; ++a) {
    // beyond a wall (deep): no neighbour to stream to
    auto restricted = [&](int c) { return restricted_along(a, c, deep); };
    r *= count_axis(coarse.lo[a], coarse.hi[a], [&](int c) {
      return restricted(c) && (!deep || (restricted(c - 1) && restricted(c + 1)));
    });
  }
  return r;
}

Box BlockGeometry::unread_coarse_box(const Box& coarse) const {
  Box r;
  for (int a = 0; a < 3; ++a) {
    if (faces[a][0] == FaceKind::periodic) return Box{};  // the block spans the axis
    auto unread = [&](int c) {
      return restricted_along(a, c, false) && restricted_along(a, c - 1, false) &&
             restricted_along(a, c + 1, false);
    };
    int lo = coarse.lo[a];
    while (lo < coarse.hi[a] && !unread(lo)) ++lo;
    int hi = lo;
    while (hi < coarse.hi[a] && unread(hi)) ++hi;
    for (int c = hi; c < coarse.hi[a]; ++c)
      if (unread(c)) return Box{};  // two runs: the block wraps around a periodic axis
    if (hi <= lo) return Box{};
    r.lo[a] = lo;
    r.hi[a] = hi;
  }
  return r;
}

BlockGeometry place_block(const Index3& domain_cells, const std::array<bool, 3>& periodic,
                          const Index3& lo, const Index3& extent) {
  BlockGeometry g;
  g.domain_cells = domain_cells;
  g.periodic = periodic;
  const char* axis_name[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    const std::string ax = axis_name[a];
    const int w = domain_cells[a];
    if (w % 2 || w < 8)
      throw std::invalid_argument(
          "fine block: the domain must be an even number >= 8 of fine "
          "cells along " +
          ax + ", got " + std::to_string(w));
    if (lo[a] % 2 || extent[a] % 2 || extent[a] < 4)
      throw std::invalid_argument("fine block: origin and extent along " + ax +
                                  " must be even, extent >= 4 fine cells; got origin " +
                                  std::to_string(lo[a]) + ", extent " + std::to_string(extent[a]));
    if (periodic[a]) {
      if (extent[a] >= w) {
        g.origin[a] = 0;
        g.extent[a] = w;
        g.faces[a] = {FaceKind::periodic, FaceKind::periodic};
      } else {
        g.origin[a] = wrap(lo[a], w);
        g.extent[a] = extent[a];
        g.faces[a] = {FaceKind::interface, FaceKind::interface};
      }
      continue;
    }
    const int b0 = std::max(lo[a], 0), b1 = std::min(lo[a] + extent[a], w);
    if (b1 - b0 < 4)
      throw std::invalid_argument("fine block: fewer than 4 fine cells along " + ax +
                                  " are left inside the walls");
    g.origin[a] = b0;
    g.extent[a] = b1 - b0;
    g.faces[a] = {b0 == 0 ? FaceKind::wall : FaceKind::interface,
                  b1 == w ? FaceKind::wall : FaceKind::interface};
  }
  return g;
}

Index3 centred_origin(const std::array<double, 3>& centre, const Index3& extent) {
  Index3 o;
  for (int a = 0; a < 3; ++a) o[a] = 2 * int(std::lround((centre[a] - extent[a] / 2.0) / 2.0));
  return o;
}

LevelSpec fine_level_shape(const BlockGeometry& g) {
  LevelSpec s;
  s.nodes = g.fine_nodes();
  for (int a = 0; a < 3; ++a) {
    s.periodic[a] = g.faces[a][0] == FaceKind::periodic;
    for (int side = 0; side < 2; ++side)
      s.interface_face[a][side] = g.faces[a][side] == FaceKind::interface;
  }
  return s;
}

LevelSpec coarse_level_shape(const BlockGeometry& g) {
  LevelSpec s;
  s.nodes = g.coarse_nodes();
  s.periodic = g.periodic;
  return s;
}

}  // namespace winglbm
