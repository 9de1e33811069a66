// Row taps (lbm/row_tap.hpp): the sweep hands out f^eq - f of chosen lines as BGK relaxes them.
// References: (1) the untapped sweeps, whose populations the tapped ones must give bitwise;
// (2) f^eq - f of the state before the sweep computed here from d3q15::equilibrium and the
// moments summed in double, an independent evaluation of eqs. (A.4)-(A.6), within rounding;
// (3) the in-place even sweep and the two-array push sweep read the same state, so their taps
// must agree bitwise (the two-level grid's in-place and two-array runs rely on it); (4) the
// populations a keeping row keeps are the state before the sweep, bitwise (the restriction
// takes its twins from there instead of from the field).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "support/populations.hpp"
#include "winglbm/collision/bgk.hpp"
#include "winglbm/lbm/stream_collide_aa.hpp"

using namespace winglbm;
using namespace winglbm::d3q15;

namespace {

template <class T>
bool same_bits(const Field<T>& a, const Field<T>& b) {
  return std::memcmp(a.component(0), b.component(0), sizeof(T) * a.stride() * Q) == 0;
}

template <class T>
void copy_values(const Field<T>& from, Field<T>& to) {
  std::memcpy(to.component(0), from.component(0), sizeof(T) * from.stride() * Q);
}

// Every row tapped on its first `head` lines and from line `tail` on, the rows with y + z even
// keeping their populations too; done() keeps each row's tapped values node by node.
template <class T>
struct Recorder {
  RowTap<T> tap;
  Index3 n;
  std::vector<double> value;  // [((z ny + y) nx + x) Q + i], NaN where not tapped
  std::vector<T> kept;        // likewise, the kept populations, NaN where not kept
  std::vector<int> rows_done, rows_kept;

  static bool keeps(int y, int z) { return (y + z) % 2 == 0; }
  Recorder(const Field<T>& f, int head, int tail) : n(f.interior()) {
    tap.ny = n[1];
    tap.head.assign(std::size_t(n[1] * n[2]), head);
    tap.tail.assign(std::size_t(n[1] * n[2]), tail);
    tap.buffer.resize(std::size_t(f.sy() / RowTap<T>::lanes) * Q);
    tap.populations.resize(tap.buffer.size());
    tap.keep.assign(std::size_t(n[1] * n[2]), 0);
    for (int z = 0; z < n[2]; ++z)
      for (int y = 0; y < n[1]; ++y) tap.keep[std::size_t(z * n[1] + y)] = keeps(y, z);
    value.assign(std::size_t(n[0] * n[1] * n[2]) * Q, NAN);
    kept.assign(value.size(), T(NAN));
    rows_done.assign(std::size_t(n[1] * n[2]), 0);
    rows_kept.assign(rows_done.size(), 0);
    tap.done = [this, head, tail](int y, int z, const typename RowTap<T>::Line* b,
                                  const typename RowTap<T>::Line* p) {
      ++rows_done[std::size_t(z * n[1] + y)];
      rows_kept[std::size_t(z * n[1] + y)] += p != nullptr;
      for (int x = 0; x < n[0]; ++x) {
        const int line = (x + 1) / RowTap<T>::lanes;
        if (line >= head && line < tail) continue;
        const std::size_t at = ((std::size_t(z) * n[1] + y) * n[0] + x) * Q;
        for (int i = 0; i < Q; ++i) {
          value[at + i] = double(b[RowTap<T>::at(x, i)][(x + 1) % RowTap<T>::lanes]);
          if (p) kept[at + i] = p[RowTap<T>::at(x, i)][(x + 1) % RowTap<T>::lanes];
        }
      }
    };
  }
};

template <class T>
void check_taps(SweepKernel kernel, double tolerance) {
  const Index3 n{37, 5, 4};  // rows of 5 lines in double, 3 in float (row padding)
  const BGK<T> bgk(0.57);
  Field<T> state(Q, n);
  test::fill_random(state, 7);
  const int lines = int(state.sy() / RowTap<T>::lanes);
  for (const auto& [head, tail] : {std::pair{1, lines - 1}, std::pair{2, 3}, std::pair{0, 0}}) {
    SCOPED_TRACE("head " + std::to_string(head) + ", tail " + std::to_string(tail));
    // In place, even sweep, tapped and not.
    Field<T> aa(Q, n), aa_plain(Q, n);
    copy_values(state, aa);
    copy_values(state, aa_plain);
    Recorder<T> in_place(state, head, tail);
    collide_swap(aa, bgk, kernel, NoPlaneHook{}, NoRowHook{}, &in_place.tap);
    collide_swap(aa_plain, bgk, kernel);
    EXPECT_TRUE(same_bits(aa, aa_plain)) << "in-place populations changed by the tap";
    // Two arrays, push sweep.
    Field<T> src(Q, n), dst(Q, n), dst_plain(Q, n);
    copy_values(state, src);
    test::fill_random(dst, 8);
    test::fill_random(dst_plain, 8);
    Recorder<T> push(state, head, tail);
    stream_collide(src, dst, bgk, kernel, NoPlaneHook{}, NoRowHook{}, &push.tap);
    stream_collide(src, dst_plain, bgk, kernel);
    EXPECT_TRUE(same_bits(dst, dst_plain)) << "push populations changed by the tap";

    int tapped = 0;
    double worst = 0;
    int kept = 0;
    for_each_node(Box{{0, 0, 0}, n}, [&](int x, int y, int z) {
      const std::size_t r = std::size_t(z * n[1] + y);
      const int done = head > 0 || tail < lines ? 1 : 0;
      EXPECT_EQ(in_place.rows_done[r], done);
      EXPECT_EQ(in_place.rows_kept[r], Recorder<T>::keeps(y, z) ? done : 0);
      EXPECT_EQ(push.rows_kept[r], in_place.rows_kept[r]);
      const std::size_t at = ((std::size_t(z) * n[1] + y) * n[0] + x) * Q;
      if (std::isnan(in_place.value[at])) {
        EXPECT_TRUE(std::isnan(push.value[at]));
        return;
      }
      ++tapped;
      if (Recorder<T>::keeps(y, z)) {
        ++kept;
        for (int i = 0; i < Q; ++i) {
          // Bitwise: the same bits as the state's (NaN, never kept, fails both).
          EXPECT_EQ(in_place.kept[at + i], state(i, x, y, z)) << x << " " << y << " " << z;
          EXPECT_EQ(push.kept[at + i], state(i, x, y, z)) << x << " " << y << " " << z;
        }
      }
      double f[Q], p = 0, u[3] = {0, 0, 0};
      for (int i = 0; i < Q; ++i) {
        f[i] = double(state(i, x, y, z));
        p += f[i] / 3;
        u[0] += cx[i] * f[i];
        u[1] += cy[i] * f[i];
        u[2] += cz[i] * f[i];
      }
      for (int i = 0; i < Q; ++i) {
        const double expected = equilibrium<double>(i, p, u[0], u[1], u[2]) - f[i];
        worst = std::max(worst, std::abs(in_place.value[at + i] - expected));
        EXPECT_EQ(in_place.value[at + i], push.value[at + i]) << x << " " << y << " " << z;
      }
    });
    EXPECT_LE(worst, tolerance);
    if (head > 0 || tail < lines) {
      EXPECT_GT(tapped, 0);
      EXPECT_GT(kept, 0);
    }
  }
}

}  // namespace

TEST(RowTap, LinesDouble) { check_taps<double>(SweepKernel::lines, 1e-15); }
TEST(RowTap, LinesFloat) { check_taps<float>(SweepKernel::lines, 2e-7); }
TEST(RowTap, NodesDouble) { check_taps<double>(SweepKernel::nodes, 1e-15); }
