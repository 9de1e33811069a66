// Row taps: f^eq - f of chosen lines of chosen rows, handed out by the sweep's collision as it
// relaxes them (operators with Collision::taps_non_equilibrium: BGK), so that a consumer of the
// non-equilibrium part of the state at the start of a step (the restriction's filter,
// refinement/fine_to_coarse.hpp) needs neither a pass of its own over those nodes nor their
// moments and equilibria again. The relaxed populations are bitwise those of the untapped sweep.
// Rows may also keep their tapped lines' populations as the sweep loaded them (the state at the
// start of the step, bitwise what the node's slots held): the restriction takes its twins'
// populations from there instead of gathering them from the field before the sweep.
#pragma once

#include <algorithm>
#include <cstdint>
#include <functional>
#include <vector>

#include "winglbm/lattice/d3q15.hpp"
#include "winglbm/lbm/line.hpp"

namespace winglbm {

template <class T>
struct RowTap {
  using Line = typename detail::Line<T>::type;
  static constexpr int lanes = detail::kLineBytes / int(sizeof(T));  // nodes per line

  // Per local row r = y + ny z of the level's box, the tapped lines: [0, head[r]) and
  // [tail[r], lines of a row); line j holds the nodes x = j lanes - 1 .. (j + 1) lanes - 2
  // (grid/field.hpp: a row's lines start at its ghost node x = -1). Untapped: head 0, tail
  // INT32_MAX (or the row's line count).
  std::vector<std::int32_t> head, tail;
  int ny = 0;
  // One row's tapped values: f_i^eq - f_i of node x in lane (x + 1) % lanes of
  // row_buffer()[((x + 1) / lanes) Q + i]. The buffer may hold several rows, `row_size` lines
  // each: the sweep fills slot `slot`, which done() may move on, so that a consumer can keep
  // rows to work on later, several at a time (refinement/fine_to_coarse.cpp).
  std::vector<Line> buffer;
  std::size_t row_size = 0;
  int slot = 0;
  Line* row_buffer() { return buffer.data() + std::size_t(slot) * row_size; }
  // Rows r with keep[r] != 0 (none where keep is empty) also keep their tapped lines' loaded
  // f_i, laid out as buffer (slot by slot): node x's in lane (x + 1) % lanes of
  // kept_of(y, z)[((x + 1) / lanes) Q + i].
  std::vector<std::uint8_t> keep;
  std::vector<Line> populations;
  // Called after the sweep has relaxed row (y, z), if it has tapped lines, with row_buffer()
  // filled, and with `kept` = kept_of(y, z) filled where the row keeps them, else nullptr.
  std::function<void(int y, int z, const Line* buffer, const Line* kept)> done;

  // Where row (y, z)'s sweep stores its loaded populations: nullptr if it keeps none.
  Line* kept_of(int y, int z) {
    const std::size_t r = std::size_t(y) + std::size_t(ny) * std::size_t(z);
    return !keep.empty() && keep[r] ? populations.data() + std::size_t(slot) * row_size : nullptr;
  }

  // Buffer element of node x, population i.
  static std::size_t at(int x, int i) { return std::size_t((x + 1) / lanes) * d3q15::Q + i; }
  // Row (y, z)'s tapped lines of its `lines`, clipped: [0, first_head) and [first_tail, lines).
  // Whether it has any.
  bool lines_of(int y, int z, int lines, int& first_head, int& first_tail) const {
    const std::size_t r = std::size_t(y) + std::size_t(ny) * std::size_t(z);
    first_head = std::min(head[r], lines);
    first_tail = std::max(first_head, std::min(tail[r], lines));
    return first_head > 0 || first_tail < lines;
  }
};

}  // namespace winglbm
