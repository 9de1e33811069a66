// The fused sweep. References: (1) a textbook BGK written here from eqs. (A.3)-(A.6) node by
// node with d3q15::equilibrium, independent of the kernels' per-velocity forms; (2) the plain
// node-by-node sweep for the line kernel with non-temporal stores, compared on every slot the
// sweep's contract defines (grid sizes that are not multiples of a line, random data); (3) the
// whole sweep for the sweep over blocks of rows (each slot is written by one node at most, so
// blocks that tile the box give its bits in any order).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "support/populations.hpp"
#include "winglbm/collision/any.hpp"
#include "winglbm/lbm/stream_collide.hpp"

using namespace winglbm;
using namespace winglbm::d3q15;

namespace {

template <class T>
void textbook_bgk(T (&f)[Q], double tau) {
  const Moments m = moments(f);  // eqs. (A.5), (A.6)
  for (int i = 0; i < Q; ++i) {
    const double feq = equilibrium<double>(i, m.p, m.ux, m.uy, m.uz);  // eq. (A.4)
    f[i] = T(f[i] - (f[i] - feq) / tau);                               // eq. (A.3)
  }
}

}  // namespace

TEST(BGK, MatchesTheTextbookFormula) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> noise(-0.05, 0.05);
  for (double tau : {0.5113, 0.6, 1.0, 1.7}) {
    for (int trial = 0; trial < 50; ++trial) {
      double a[Q], b[Q];
      for (int i = 0; i < Q; ++i) a[i] = b[i] = E[i] * (1 + noise(rng));
      BGK<double>(tau).apply(a);
      textbook_bgk(b, tau);
      for (int i = 0; i < Q; ++i) EXPECT_NEAR(a[i], b[i], 1e-15) << "tau " << tau << " i " << i;
    }
  }
}

TEST(BGK, ConservesMassAndMomentum) {
  double f[Q];
  for (int i = 0; i < Q; ++i) f[i] = E[i] * (1 + 0.03 * std::sin(3.0 * i));
  const Moments before = moments(f);
  BGK<double>(0.53).apply(f);
  const Moments after = moments(f);
  // Round-off: a few ulps of the populations (~0.1).
  EXPECT_NEAR(after.p, before.p, 1e-16);
  EXPECT_NEAR(after.ux, before.ux, 1e-16);
  EXPECT_NEAR(after.uy, before.uy, 1e-16);
  EXPECT_NEAR(after.uz, before.uz, 1e-16);
}

template <class T, class Collision = BGK<T>>
void compare_kernels(const Index3& n, double tol, const Collision& collision = BGK<T>(0.56)) {
  Field<T> src(Q, n), by_lines(Q, n), by_nodes(Q, n);
  test::fill_random(src, 11);
  test::fill_random(by_lines, 12);  // different garbage in the slots the contract leaves undefined
  test::fill_random(by_nodes, 13);
  stream_collide(src, by_lines, collision, SweepKernel::lines);
  stream_collide(src, by_nodes, collision, SweepKernel::nodes);
  int checked = 0;
  for (int i = 0; i < Q; ++i)
    for (int z = -1; z <= n[2]; ++z)
      for (int y = -1; y <= n[1]; ++y)
        for (int x = -1; x <= n[0]; ++x) {
          const Index3 s{x - cx[i], y - cy[i], z - cz[i]};
          if (s[0] < 0 || s[1] < 0 || s[2] < 0 || s[0] >= n[0] || s[1] >= n[1] || s[2] >= n[2])
            continue;  // the source is not owned: the slot is not the sweep's to define
          ASSERT_NEAR(by_lines(i, x, y, z), by_nodes(i, x, y, z), tol)
              << "i " << i << " at " << x << "," << y << "," << z;
          ++checked;
        }
  EXPECT_EQ(checked, Q * n[0] * n[1] * n[2]);
}

TEST(StreamCollide, LineKernelEqualsNodeKernelDouble) {
  compare_kernels<double>({13, 7, 5}, 1e-15);
  compare_kernels<double>({6, 3, 4}, 1e-15);  // exactly one line per row
  compare_kernels<double>({16, 2, 2}, 1e-15);
}

TEST(StreamCollide, LineKernelEqualsNodeKernelFloat) {
  compare_kernels<float>({13, 7, 5}, 1e-7);
  compare_kernels<float>({14, 3, 3}, 1e-7);  // exactly one line per row
  compare_kernels<float>({33, 2, 3}, 1e-7);
}

// TRT and MRT have their own instances of the sweep (collision/any.hpp).
TEST(StreamCollide, LineKernelEqualsNodeKernelTrtAndMrt) {
  CollisionSpec mrt;
  mrt.kind = CollisionKind::mrt;
  const RelaxationTimes t = relaxation_times(mrt, 0.507);
  compare_kernels<double>({13, 7, 5}, 1e-15, TRT<double>(t.shear, t.flux));
  compare_kernels<double>({13, 7, 5}, 1e-15, MRT<double>(t));
  compare_kernels<float>({13, 7, 5}, 1e-7, TRT<float>(t.shear, t.flux));
  compare_kernels<float>({14, 3, 3}, 1e-7, MRT<float>(t));
}

TEST(StreamCollide, PushesEveryPopulationAlongItsVelocity) {
  // With tau = 1 the post-collision populations are f^eq(p, u): stream an equilibrium with a
  // node-dependent p and check that population i arrives at x + c_i unchanged.
  const Index3 n{9, 4, 3};
  Field<double> src(Q, n), dst(Q, n);
  test::set_marked_equilibrium(src);
  stream_collide(src, dst, BGK<double>(1.0));
  for_each_node(Box{{0, 0, 0}, n}, [&](int x, int y, int z) {
    for (int i = 0; i < Q; ++i)
      EXPECT_NEAR(dst(i, x + cx[i], y + cy[i], z + cz[i]), src(i, x, y, z), 4e-16);  // round-off
  });
}

// Blocks of rows in another order than the whole sweep's give its result bitwise, in every
// slot (ghosts and padding too: each has one writer at most, or none and keeps its garbage).
template <template <class> class Operator, class T>
void compare_row_blocks(const Index3& n, const Operator<T>& collision) {
  for (SweepKernel kernel : {SweepKernel::lines, SweepKernel::nodes}) {
    Field<T> src(Q, n), whole(Q, n);
    test::fill_random(src, 31);
    test::fill_random(whole, 32);
    stream_collide(src, whole, collision, kernel);
    for (const auto& blocks : test::row_tilings(n)) {
      Field<T> by_blocks(Q, n);
      test::fill_random(by_blocks, 32);
      for (const RowBlock& b : blocks) stream_collide_rows(src, by_blocks, collision, b, kernel);
      complete_sweep_stores();
      EXPECT_TRUE(test::same_storage(whole, by_blocks))
          << "kernel " << int(kernel) << ", " << blocks.size() << " blocks";
    }
  }
}

TEST(StreamCollide, BlocksOfRowsEqualTheWholeSweep) {
  test::for_each_row_block_case(
      [](const Index3& n, const auto& collision) { compare_row_blocks(n, collision); });
}

// The check above can fail: a tiling that misses one row leaves that row's slots unwritten.
TEST(StreamCollide, BlocksThatMissARowDiffer) {
  const Index3 n{13, 7, 5};
  Field<double> src(Q, n), whole(Q, n), by_blocks(Q, n);
  test::fill_random(src, 31);
  test::fill_random(whole, 32);
  test::fill_random(by_blocks, 32);
  stream_collide(src, whole, BGK<double>(0.56));
  std::vector<RowBlock> blocks = test::row_tilings(n)[1];
  blocks.erase(blocks.begin() + 9);
  for (const RowBlock& b : blocks) stream_collide_rows(src, by_blocks, BGK<double>(0.56), b);
  complete_sweep_stores();
  EXPECT_FALSE(test::same_storage(whole, by_blocks));
}
