// In-place streaming (lbm/stream_collide_aa.hpp). Reference: the two-array push sweep
// (stream_collide.hpp), an independent storage scheme of the same arithmetic. On a periodic
// box whose ghost layers are filled here by hand (the periodic image, as the halo would),
// an even and an odd in-place sweep must give bitwise the populations of two push steps, for
// every collision operator, in double and float, line and node forms alike. The sweeps over
// blocks of rows are compared with the whole sweeps, their reference.
#include <gtest/gtest.h>

#include <cstring>

#include "support/populations.hpp"
#include "winglbm/collision/any.hpp"
#include "winglbm/lbm/stream_collide_aa.hpp"

using namespace winglbm;
using namespace winglbm::d3q15;

namespace {

int wrap(int x, int n) { return (x + n) % n; }

bool owned(const Index3& p, const Index3& n) {
  for (int a = 0; a < 3; ++a)
    if (p[a] < 0 || p[a] >= n[a]) return false;
  return true;
}

template <class F>
void for_each_ghost(const Index3& n, F&& f) {
  for (int z = -1; z <= n[2]; ++z)
    for (int y = -1; y <= n[1]; ++y)
      for (int x = -1; x <= n[0]; ++x)
        if (!owned({x, y, z}, n)) f(x, y, z);
}

// After a push (or odd) sweep: what an owned node streamed into the ghost layer belongs to
// the periodic image of that ghost node.
template <class T>
void fold_periodic(Field<T>& f) {
  const Index3 n = f.interior();
  for_each_ghost(n, [&](int x, int y, int z) {
    for (int i = 0; i < Q; ++i)
      if (owned({x - cx[i], y - cy[i], z - cz[i]}, n))
        f(i, wrap(x, n[0]), wrap(y, n[1]), wrap(z, n[2])) = f(i, x, y, z);
  });
}

// After an even sweep: every ghost slot holds its periodic image's (the pull halo).
template <class T>
void pull_periodic(Field<T>& f) {
  const Index3 n = f.interior();
  for_each_ghost(n, [&](int x, int y, int z) {
    for (int i = 0; i < Q; ++i) f(i, x, y, z) = f(i, wrap(x, n[0]), wrap(y, n[1]), wrap(z, n[2]));
  });
}

template <class T>
bool same_bits(T a, T b) {
  return std::memcmp(&a, &b, sizeof(T)) == 0;
}

template <class T, class Collision>
void compare_with_two_arrays(const Index3& n, const Collision& collision, SweepKernel kernel) {
  Field<T> a(Q, n), b(Q, n), aa(Q, n);
  test::fill_random(a, 21);
  test::fill_random(b, 22);
  test::fill_random(aa, 23);
  for_each_node(Box{{0, 0, 0}, n}, [&](int x, int y, int z) {
    for (int i = 0; i < Q; ++i) aa(i, x, y, z) = a(i, x, y, z);
  });
  for (int pair = 0; pair < 2; ++pair) {
    stream_collide(a, b, collision, kernel);
    fold_periodic(b);
    stream_collide(b, a, collision, kernel);
    fold_periodic(a);

    collide_swap(aa, collision, kernel);
    pull_periodic(aa);
    // Between the two sweeps the swapped state is the first push step's result.
    const PopulationSlots swapped = PopulationSlots::of(aa, Parity::swapped);
    for_each_node(Box{{0, 0, 0}, n}, [&](int x, int y, int z) {
      for (int i = 0; i < Q; ++i)
        ASSERT_TRUE(same_bits(aa.component(0)[swapped.at[i] + aa.index(x, y, z)], b(i, x, y, z)))
            << "swapped, pair " << pair << " i " << i << " at " << x << "," << y << "," << z;
    });
    stream_collide_in_place(aa, collision, kernel);
    fold_periodic(aa);
  }
  int checked = 0;
  for_each_node(Box{{0, 0, 0}, n}, [&](int x, int y, int z) {
    for (int i = 0; i < Q; ++i) {
      ASSERT_TRUE(same_bits(aa(i, x, y, z), a(i, x, y, z)))
          << "i " << i << " at " << x << "," << y << "," << z << ": " << aa(i, x, y, z)
          << " != " << a(i, x, y, z);
      ++checked;
    }
  });
  EXPECT_EQ(checked, Q * n[0] * n[1] * n[2]);
}

template <class T>
void compare_all_operators(const Index3& n) {
  CollisionSpec mrt;
  mrt.kind = CollisionKind::mrt;
  const RelaxationTimes t = relaxation_times(mrt, 0.507);
  for (SweepKernel k : {SweepKernel::lines, SweepKernel::nodes}) {
    compare_with_two_arrays<T>(n, BGK<T>(0.56), k);
    compare_with_two_arrays<T>(n, TRT<T>(t.shear, t.flux), k);
    compare_with_two_arrays<T>(n, MRT<T>(t), k);
  }
}

}  // namespace

TEST(StreamCollideAA, EvenAndOddEqualTwoPushStepsDouble) {
  compare_all_operators<double>({13, 7, 5});
  compare_all_operators<double>({6, 3, 4});  // exactly one line per row
  compare_all_operators<double>({16, 2, 2});
}

TEST(StreamCollideAA, EvenAndOddEqualTwoPushStepsFloat) {
  compare_all_operators<float>({13, 7, 5});
  compare_all_operators<float>({14, 3, 3});  // exactly one line per row
  compare_all_operators<float>({33, 2, 3});
}

// The accessor's swapped map is what the even sweep leaves: with tau = 1 and a node-dependent
// p, f_i(x + c_i) after the even sweep (found through the map) is f^eq_i of node x.
TEST(StreamCollideAA, SwappedSlotsHoldTheStreamedPopulations) {
  const Index3 n{9, 4, 3};
  Field<double> f(Q, n), ref(Q, n);
  test::set_marked_equilibrium(f);
  stream_collide(f, ref, BGK<double>(1.0));
  collide_swap(f, BGK<double>(1.0));
  const PopulationSlots s = PopulationSlots::of(f, Parity::swapped);
  for_each_node(Box{{1, 1, 1}, {n[0] - 1, n[1] - 1, n[2] - 1}}, [&](int x, int y, int z) {
    for (int i = 0; i < Q; ++i)
      EXPECT_EQ(f.component(0)[s.at[i] + f.index(x, y, z)], ref(i, x, y, z));
  });
}

// Blocks of rows in another order than the whole sweep's give its result bitwise in every slot:
// in place, each node reads and writes only its own 15 slots.
template <template <class> class Operator, class T>
void compare_row_blocks(const Index3& n, const Operator<T>& collision) {
  for (SweepKernel kernel : {SweepKernel::lines, SweepKernel::nodes})
    for (bool even : {true, false}) {
      Field<T> whole(Q, n);
      test::fill_random(whole, 41);
      if (even)
        collide_swap(whole, collision, kernel);
      else
        stream_collide_in_place(whole, collision, kernel);
      for (const auto& blocks : test::row_tilings(n)) {
        Field<T> by_blocks(Q, n);
        test::fill_random(by_blocks, 41);
        for (const RowBlock& b : blocks) {
          if (even)
            collide_swap_rows(by_blocks, collision, b, kernel);
          else
            stream_collide_in_place_rows(by_blocks, collision, b, kernel);
        }
        EXPECT_TRUE(test::same_storage(whole, by_blocks))
            << (even ? "even" : "odd") << " sweep, kernel " << int(kernel) << ", " << blocks.size()
            << " blocks";
      }
    }
}

TEST(StreamCollideAA, BlocksOfRowsEqualTheWholeSweeps) {
  test::for_each_row_block_case(
      [](const Index3& n, const auto& collision) { compare_row_blocks(n, collision); });
}

// A hole (RowBlock::hole, Level::leave_unswept): its nodes keep their 15 slots as they were
// (in the lines form the whole lines within it: line j holds nodes j lanes - 1 to j lanes +
// lanes - 2), and every other slot is the whole sweep's, bitwise.
template <class T>
void compare_hole(const Index3& n, const Box& hole) {
  constexpr int lanes = detail::kLineBytes / sizeof(T);
  const BGK<T> collision(0.56);
  for (SweepKernel kernel : {SweepKernel::lines, SweepKernel::nodes})
    for (bool even : {true, false}) {
      Field<T> start(Q, n), whole(Q, n), holed(Q, n), expected(Q, n);
      for (Field<T>* f : {&start, &whole, &holed, &expected}) test::fill_random(*f, 43);
      RowBlock rows = RowBlock::all(holed);
      rows.hole = hole;
      if (even) {
        collide_swap(whole, collision, kernel);
        collide_swap(expected, collision, kernel);
        collide_swap_rows(holed, collision, rows, kernel);
      } else {
        stream_collide_in_place(whole, collision, kernel);
        stream_collide_in_place(expected, collision, kernel);
        stream_collide_in_place_rows(holed, collision, rows, kernel);
      }
      int left_lo = hole.lo[0], left_hi = hole.hi[0];
      if (kernel == SweepKernel::lines) {
        left_lo = (hole.lo[0] + lanes) / lanes * lanes - 1;
        left_hi = (hole.hi[0] + 1) / lanes * lanes - 1;
      }
      ASSERT_LT(left_lo, left_hi) << "the case leaves no line";
      const detail::InPlaceSlots at =
          even ? detail::InPlaceSlots::even(start) : detail::InPlaceSlots::odd(start);
      int left = 0;
      for_each_node(Box{{left_lo, hole.lo[1], hole.lo[2]}, {left_hi, hole.hi[1], hole.hi[2]}},
                    [&](int x, int y, int z) {
                      for (int i = 0; i < Q; ++i) {
                        const std::int64_t k = at.load[i] + start.index(x, y, z);
                        expected.component(0)[k] = start.component(0)[k];
                      }
                      ++left;
                    });
      EXPECT_GT(left, 0);
      EXPECT_TRUE(test::same_storage(expected, holed))
          << (even ? "even" : "odd") << " sweep, kernel " << int(kernel);
      EXPECT_FALSE(test::same_storage(whole, holed)) << "nothing was left";
    }
}

TEST(StreamCollideAA, AHolesNodesKeepTheirSlots) {
  compare_hole<double>({40, 5, 4}, Box{{3, 1, 1}, {36, 4, 3}});
  compare_hole<float>({40, 5, 4}, Box{{3, 1, 1}, {36, 4, 3}});
}
