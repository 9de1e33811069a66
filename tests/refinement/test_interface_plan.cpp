// The interface plans of the two-level grid on 1, 2 and 4 ranks, for a block inside the
// domain, one clipped by two walls and one that wraps around a periodic axis and covers
// another: the volume weights partition the domain; every coarse node an interface stencil
// needs arrives exactly once and from its owner; cubic coarse data are interpolated exactly
// at every fine interface node; and every covered coarse node is restricted exactly once
// (border layer or interior) from its coincident fine node; the fill writes all 15
// populations of every interface node, with the rescaled interpolated values, and nothing
// else. References: the geometry (volumes, counts), the cubic polynomials and eq. (A.4),
// never the code under test.
#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "support/mpi_world.hpp"
#include "winglbm/common/error.hpp"
#include "winglbm/lattice/d3q15.hpp"
#include "winglbm/lbm/level.hpp"
#include "winglbm/refinement/coarse_to_fine.hpp"
#include "winglbm/refinement/fine_to_coarse.hpp"
#include "winglbm/refinement/lagrange.hpp"
#include "winglbm/refinement/two_level_grid.hpp"

using namespace winglbm;

namespace {

using winglbm::test::world_size;

struct Case {
  const char* name;
  Index3 domain;
  std::array<bool, 3> periodic;
  Index3 lo, extent;
  bool wraps;  // a stencil crosses a periodic seam (cubic data are then not smooth there)
};

const Case cases[] = {
    {"interior", {16, 12, 20}, {true, true, false}, {4, 2, 6}, {8, 6, 8}, false},
    {"clipped by walls", {16, 16, 16}, {true, false, false}, {4, -2, 8}, {8, 8, 12}, false},
    {"wrapped and covering", {16, 16, 16}, {true, true, true}, {12, 0, 4}, {8, 16, 6}, true},
};

std::int64_t sum_over_ranks(std::int64_t v) {
  std::int64_t t = 0;
  MPI_Allreduce(&v, &t, 1, MPI_INT64_T, MPI_SUM, MPI_COMM_WORLD);
  return t;
}

// Cubic in each coordinate, different per population.
double cubic_data(int i, double x, double y, double z) {
  return 1 + 0.01 * i + 1e-4 * (x * x * x - 2 * y * y * z + x * y * z + (i + 1) * y * y * y) -
         1e-4 * z * z * z * (1 + 0.1 * i) + 1e-3 * x * y;
}

// Both levels of a case and the coarse-to-fine plan between them, the coarse level holding
// cubic data in the domain position (exact for the cubic interpolation where no stencil
// wraps), posted and interpolated: latest() holds the interface nodes' values.
struct CubicCoarseToFine {
  BlockGeometry block;
  TwoLevelSpec spec;
  Level<double> coarse, fine;
  CoarseToFine<double> c2f;
  CubicCoarseToFine(const Case& c, TimeInterpolation time)
      : block(place_block(c.domain, c.periodic, c.lo, c.extent)),
        spec(make_two_level_spec(block, 0.8, {0, 0, 0}, world_size())),
        coarse(MPI_COMM_WORLD, spec.coarse),
        fine(MPI_COMM_WORLD, spec.fine),
        c2f({MPI_COMM_WORLD, block, coarse.decomposition(), fine.decomposition(),
             coarse.populations(), fine.populations()},
            Prolongation({}, spec.tau_fine, spec.tau_coarse), time) {
    const Decomposition& cd = coarse.decomposition();
    for_each_node(Box{{0, 0, 0}, coarse.populations().interior()}, [&](int x, int y, int z) {
      for (int i = 0; i < d3q15::Q; ++i)
        coarse.populations()(i, x, y, z) = cubic_data(
            i, 2.0 * (cd.box.lo[0] + x), 2.0 * (cd.box.lo[1] + y), 2.0 * (cd.box.lo[2] + z));
    });
    c2f.post(coarse.populations(), coarse.slots());
    c2f.complete();
  }
};

std::int64_t count_interface_nodes(const BlockGeometry& b) {
  std::int64_t n = 0;
  for_each_node(Box{{0, 0, 0}, b.fine_nodes()}, [&](int x, int y, int z) {
    n += b.is_interface_node({x, y, z});
  });
  return n;
}

}  // namespace

TEST(InterfacePlan, VolumeWeightsPartitionTheDomain) {
  for (const Case& c : cases) {
    const BlockGeometry b = place_block(c.domain, c.periodic, c.lo, c.extent);
    double fine = 0, coarse = 0, inside = 0;
    for_each_node(Box{{0, 0, 0}, b.fine_nodes()}, [&](int x, int y, int z) {
      fine += b.fine_weight({x, y, z});
    });
    for_each_node(Box{{0, 0, 0}, b.coarse_nodes()}, [&](int x, int y, int z) {
      coarse += b.coarse_weight({x, y, z});
    });
    inside = double(b.extent[0]) * b.extent[1] * b.extent[2];
    const double volume = double(c.domain[0]) * c.domain[1] * c.domain[2];
    EXPECT_DOUBLE_EQ(fine, inside) << c.name;
    EXPECT_DOUBLE_EQ(fine + coarse, volume) << c.name;
  }
  const BlockGeometry clipped =
      place_block(cases[1].domain, cases[1].periodic, cases[1].lo, cases[1].extent);
  EXPECT_EQ(clipped.faces[1][0], FaceKind::wall);
  EXPECT_EQ(clipped.faces[1][1], FaceKind::interface);
  EXPECT_EQ(clipped.faces[2][1], FaceKind::wall);
  EXPECT_EQ(clipped.extent[2], 8);
  const BlockGeometry wrapped =
      place_block(cases[2].domain, cases[2].periodic, cases[2].lo, cases[2].extent);
  EXPECT_EQ(wrapped.faces[1][0], FaceKind::periodic);
  EXPECT_EQ(wrapped.fine_position(0, 6), 2);  // 12 + 6 wraps to 2
}

TEST(InterfacePlan, EveryStencilNodeArrivesOnceAndCubicsAreExact) {
  for (const Case& c : cases) {
    CubicCoarseToFine setup(c, TimeInterpolation::quadratic);
    const BlockGeometry& b = setup.block;
    const CoarseToFine<double>& c2f = setup.c2f;
    EXPECT_EQ(sum_over_ranks(c2f.interface_nodes()), count_interface_nodes(b)) << c.name;

    // Exactly once: no coarse node twice in the receive buffer, and each node's stencil,
    // recomputed here from the 1-D rule, is what the plan's buffer positions hold.
    const auto& received = c2f.received_coarse_nodes();
    EXPECT_EQ(std::set<std::int64_t>(received.begin(), received.end()).size(), received.size());
    const Index3 nc = b.coarse_nodes();
    double max_err = 0;
    for (std::int64_t n = 0; n < c2f.interface_nodes(); ++n) {
      const Index3 q = c2f.interface_node_positions()[n];
      std::array<AxisStencil, 3> s;
      for (int a = 0; a < 3; ++a)
        s[a] = axis_stencil(b.fine_position(a, q[a]), nc[a], b.periodic[a]);
      std::map<std::int64_t, double> expected;
      for (int k = 0; k < s[2].count; ++k)
        for (int j = 0; j < s[1].count; ++j)
          for (int i = 0; i < s[0].count; ++i)
            expected[(std::int64_t(s[2].node[k]) * nc[1] + s[1].node[j]) * nc[0] + s[0].node[i]] =
                s[0].weight[i] * s[1].weight[j] * s[2].weight[k];
      std::map<std::int64_t, double> got;
      for (const auto& [pos, w] : c2f.stencil_of(n)) got[received[pos]] += w;
      ASSERT_EQ(got.size(), expected.size()) << c.name;
      for (const auto& [g, w] : expected) {
        ASSERT_EQ(got.count(g), 1u) << c.name;
        EXPECT_DOUBLE_EQ(got[g], w);
      }
      if (c.wraps) continue;
      for (int i = 0; i < d3q15::Q; ++i) {
        const double exact = cubic_data(i, b.fine_position(0, q[0]), b.fine_position(1, q[1]),
                                        b.fine_position(2, q[2]));
        max_err = std::max(max_err, std::abs(c2f.latest(std::int64_t(n), i) - exact));
      }
    }
    EXPECT_LT(max_err, 1e-12) << c.name;
  }
}

TEST(InterfacePlan, FillRebuildsTheInterfaceLayerAndNothingElse) {
  for (const Case& c : cases) {
    CubicCoarseToFine setup(c, TimeInterpolation::linear);
    const BlockGeometry& b = setup.block;
    const TwoLevelSpec& spec = setup.spec;
    Field<double>& f = setup.fine.populations();
    f.fill(NAN);  // what the fill leaves alone stays NaN
    setup.c2f.fill(f, setup.fine.slots(), 2);

    const Box& box = setup.fine.decomposition().box;
    const double factor = spec.tau_fine / (2 * spec.tau_coarse);  // to the fine lattice
    int wrong_set = 0, wrong_value = 0, nodes = 0;
    for_each_node(Box{{0, 0, 0}, f.interior()}, [&](int x, int y, int z) {
      const Index3 q{box.lo[0] + x, box.lo[1] + y, box.lo[2] + z};
      if (!b.is_interface_node(q)) {
        for (int i = 0; i < d3q15::Q; ++i) wrong_set += !std::isnan(f(i, x, y, z));
        return;
      }
      ++nodes;
      // The exact rescaled value: moments of the cubic data at the node, eq. (A.4).
      double fi[d3q15::Q];
      for (int i = 0; i < d3q15::Q; ++i)
        fi[i] = cubic_data(i, b.fine_position(0, q[0]), b.fine_position(1, q[1]),
                           b.fine_position(2, q[2]));
      const d3q15::Moments m = d3q15::moments(fi);
      for (int i = 0; i < d3q15::Q; ++i) {
        const double v = f(i, x, y, z);
        if (std::isnan(v)) {
          ++wrong_set;
          continue;
        }
        const double eq = d3q15::equilibrium<double>(i, m.p, m.ux, m.uy, m.uz);
        wrong_value += std::abs(v - (eq + factor * (fi[i] - eq))) > 1e-12;
      }
    });
    EXPECT_GT(sum_over_ranks(nodes), 0) << c.name;
    EXPECT_EQ(sum_over_ranks(wrong_set), 0) << c.name;
    if (!c.wraps) {
      EXPECT_EQ(sum_over_ranks(wrong_value), 0) << c.name;
    }
  }
}

TEST(InterfacePlan, EveryCoveredCoarseNodeIsRestrictedOnceFromItsTwin) {
  for (const Case& c : cases) {
    const BlockGeometry b = place_block(c.domain, c.periodic, c.lo, c.extent);
    const TwoLevelSpec spec = make_two_level_spec(b, 0.8, {0, 0, 0}, world_size());
    Level<double> coarse(MPI_COMM_WORLD, spec.coarse), fine(MPI_COMM_WORLD, spec.fine);
    FineToCoarse<double> f2c({MPI_COMM_WORLD, b, coarse.decomposition(), fine.decomposition(),
                              coarse.populations(), fine.populations()},
                             Restriction({}, spec.tau_fine, spec.tau_coarse));
    // Expected count: per axis, the coarse nodes the block covers less those on an interface
    // face, from the extents alone.
    std::int64_t expected = 1;
    for (int a = 0; a < 3; ++a) {
      int n = b.faces[a][0] == FaceKind::periodic ? b.domain_cells[a] / 2 : b.extent[a] / 2 + 1;
      for (int side = 0; side < 2; ++side) n -= b.faces[a][side] == FaceKind::interface;
      expected *= n;
    }
    EXPECT_EQ(sum_over_ranks(f2c.restricted_nodes()), expected) << c.name;
    EXPECT_GT(sum_over_ranks(f2c.border_nodes()), 0) << c.name;

    // Fine: at equilibrium with moments that encode the domain position; coarse: marked.
    auto state = [](int x, int y, int z) {
      return d3q15::Moments{1.0 / 3 + 1e-3 * x, 1e-3 * y, 1e-3 * z, 1e-4 * (x + y + z)};
    };
    fine.set_equilibrium([&](int x, int y, int z) {
      return state(b.fine_position(0, x), b.fine_position(1, y), b.fine_position(2, z));
    });
    coarse.populations().fill(-1.0);
    f2c.restrict_to(fine.populations(), fine.slots(), coarse.populations(),
                    coarse.slots());  // the border layer
    f2c.restrict_interior(fine.populations(), fine.slots(), coarse.populations(), coarse.slots());
    const Decomposition& cd = coarse.decomposition();
    int wrong = 0;
    for_each_node(Box{{0, 0, 0}, coarse.populations().interior()}, [&](int x, int y, int z) {
      const Index3 g{cd.box.lo[0] + x, cd.box.lo[1] + y, cd.box.lo[2] + z};
      const d3q15::Moments m = coarse.moments_at(x, y, z);
      if (b.is_restricted(g)) {
        const d3q15::Moments e = state(2 * g[0], 2 * g[1], 2 * g[2]);
        wrong += std::abs(m.p - e.p) > 1e-14 || std::abs(m.ux - e.ux) > 1e-14 ||
                 std::abs(m.uy - e.uy) > 1e-14 || std::abs(m.uz - e.uz) > 1e-14;
      } else {
        wrong += coarse.populations()(0, x, y, z) != -1.0;
      }
    });
    EXPECT_EQ(sum_over_ranks(wrong), 0) << c.name;
  }
}

// The restriction of the time step takes the filter's f - f^eq from the first fine sweep's
// collision (BGK's row tap, FineToCoarse::start_border_tapped) and sums it axis by axis,
// x first, row by row in the sweep's order; restrict_to computes f - f^eq from the
// populations and sums the 27 stencil terms in Field order. The two are the same filter, so
// the border layers they restrict must agree to round-off (1e-14 against values of 1/36 to
// 2/9 whose filtered non-equilibrium part is ~1e-3: a wrong or missing term is >= 1e-6), for
// every block above, one covering a periodic x axis (its x stencils wrap across the seam) and
// one clipped by an x wall (x weights renormalised), on every split of the ranks running, in
// place and with two arrays.
TEST(InterfacePlan, RowTapFilterIsTheFilterOfThePopulations) {
  std::vector<Case> all(std::begin(cases), std::end(cases));
  all.push_back({"covering x", {16, 16, 16}, {true, true, true}, {0, 4, 2}, {16, 8, 10}, true});
  all.push_back(
      {"clipped by an x wall", {16, 16, 16}, {false, true, true}, {-2, 4, 2}, {10, 8, 10}, false});
  const int size = world_size();
  for (const Case& c : all) {
    const BlockGeometry b = place_block(c.domain, c.periodic, c.lo, c.extent);
    if (!c.periodic[0]) {
      EXPECT_EQ(b.faces[0][0], FaceKind::wall) << c.name;  // the x stencils cut by the wall
    }
    for (Streaming streaming : {Streaming::aa, Streaming::two_array}) {
      int grids = 0;  // the splits that fit this block
      for (const Index3& grid : test::rank_grids(size)) {
        const std::string name = std::string(c.name) +
                                 (streaming == Streaming::aa ? ", aa" : ", two arrays") +
                                 ", ranks " + std::to_string(grid[0]) + " x " +
                                 std::to_string(grid[1]) + " x " + std::to_string(grid[2]);
        TwoLevelSpec spec;
        try {
          spec = make_two_level_spec(b, 0.8, {0, 0, 0}, size, grid);
        } catch (const ConfigError&) {
          continue;  // a split with fewer than 2 nodes per rank along an axis
        }
        ++grids;
        spec.fine.streaming = streaming;
        Level<double> packed(MPI_COMM_WORLD, spec.coarse), tapped(MPI_COMM_WORLD, spec.coarse);
        Level<double> fine(MPI_COMM_WORLD, spec.fine);
        FineToCoarse<double> f2c({MPI_COMM_WORLD, b, packed.decomposition(), fine.decomposition(),
                                  packed.populations(), fine.populations()},
                                 Restriction({}, spec.tau_fine, spec.tau_coarse));
        // A flow with a non-equilibrium part that varies along every axis, in every population.
        const Decomposition& fd = fine.decomposition();
        fine.set_equilibrium([&](int x, int y, int z) {
          return d3q15::Moments{1.0 / 3, 0.02 + 1e-3 * x, -1e-3 * y, 2e-3 * z};
        });
        for_each_node(Box{{0, 0, 0}, fine.populations().interior()}, [&](int x, int y, int z) {
          const Index3 q{fd.box.lo[0] + x, fd.box.lo[1] + y, fd.box.lo[2] + z};
          for (int i = 0; i < d3q15::Q; ++i)
            fine.populations()(i, x, y, z) +=
                1e-3 * std::sin(0.7 * q[0] + 0.3 * i) * std::cos(0.5 * q[1] - 0.4 * q[2] + 0.1 * i);
        });
        packed.populations().fill(-1.0);
        tapped.populations().fill(-1.0);
        f2c.restrict_to(fine.populations(), fine.slots(), packed.populations(), packed.slots());
        const PopulationSlots at = fine.slots();
        RowTap<double>* tap = f2c.start_border_tapped();
        ASSERT_NE(tap, nullptr) << name;
        fine.step({}, tap);
        f2c.finish_border(fine.populations(), at, tapped.populations(), tapped.slots());
        double max_diff = 0;
        std::int64_t restricted = 0;
        for_each_node(Box{{0, 0, 0}, packed.populations().interior()}, [&](int x, int y, int z) {
          restricted += packed.populations()(0, x, y, z) != -1.0;
          for (int i = 0; i < d3q15::Q; ++i)
            max_diff = std::max(max_diff, std::abs(packed.populations()(i, x, y, z) -
                                                   tapped.populations()(i, x, y, z)));
        });
        double worst = 0;
        MPI_Allreduce(&max_diff, &worst, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
        EXPECT_EQ(sum_over_ranks(restricted), sum_over_ranks(f2c.border_nodes())) << name;
        EXPECT_GT(sum_over_ranks(f2c.border_nodes()), 0) << name;
        EXPECT_LE(worst, 1e-14) << name;
      }
      EXPECT_GT(grids, 0) << c.name;
    }
  }
}
