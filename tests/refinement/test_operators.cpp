// The per-node operators of the grid interface (refinement/prolongation.hpp,
// refinement/restriction.hpp) on hand-made nodes, without MPI. The references are written
// here from the formulas, not taken from the code under test:
//  * the He-Luo equilibrium of eq. (A.4), f_i = E_i (3p + 3 c.u + 9/2 (c.u)^2 - 3/2 u.u);
//  * a node at equilibrium stays at the same equilibrium on the other lattice (the change of
//    lattice touches only the non-equilibrium part);
//  * the non-equilibrium part scales by tau_f / (2 tau_c) towards the fine lattice and by
//    2 tau_c / tau_f towards the coarse one (Dupuis & Chopard 2003, eq. 14), so the
//    restriction undoes the prolongation's rescale, for BGK, TRT and MRT;
//  * the spatial stencil interpolates a cubic field exactly, the time weights a quadratic
//    (quadratic form) or linear (linear form) history exactly, and the full-weighting filter
//    has unit weight and reproduces a linear field at its centre.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "winglbm/refinement/prolongation.hpp"
#include "winglbm/refinement/restriction.hpp"

using namespace winglbm;

namespace {

constexpr int Q = 15;
// The D3Q15 velocities and weights of the paper (A.2), (A.4), in the code's order.
const int cx[Q] = {0, 1, 0, 0, -1, 0, 0, 1, -1, 1, 1, -1, 1, -1, -1};
const int cy[Q] = {0, 0, 1, 0, 0, -1, 0, 1, 1, -1, 1, -1, -1, 1, -1};
const int cz[Q] = {0, 0, 0, 1, 0, 0, -1, 1, 1, 1, -1, -1, -1, -1, 1};
const double E[Q] = {2. / 9,  1. / 9,  1. / 9,  1. / 9,  1. / 9,  1. / 9,  1. / 9, 1. / 72,
                     1. / 72, 1. / 72, 1. / 72, 1. / 72, 1. / 72, 1. / 72, 1. / 72};

void equilibrium(double p, double ux, double uy, double uz, double (&f)[Q]) {
  for (int i = 0; i < Q; ++i) {
    const double cu = cx[i] * ux + cy[i] * uy + cz[i] * uz;
    f[i] = E[i] * (3 * p + 3 * cu + 4.5 * cu * cu - 1.5 * (ux * ux + uy * uy + uz * uz));
  }
}

// A random non-equilibrium part without mass or momentum (projected off the rows 1, c_x,
// c_y, c_z, of squared norms 15, 10, 10, 10), of size ~1e-3 E_i.
void random_non_equilibrium(unsigned seed, double (&n)[Q]) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> d(-1, 1);
  for (int i = 0; i < Q; ++i) n[i] = 1e-3 * E[i] * d(gen);
  double s = 0, jx = 0, jy = 0, jz = 0;
  for (int i = 0; i < Q; ++i) {
    s += n[i];
    jx += cx[i] * n[i];
    jy += cy[i] * n[i];
    jz += cz[i] * n[i];
  }
  for (int i = 0; i < Q; ++i) n[i] -= s / 15 + (jx * cx[i] + jy * cy[i] + jz * cz[i]) / 10;
}

CollisionSpec spec_of(CollisionKind kind) {
  CollisionSpec c;
  c.kind = kind;
  return c;
}

const double tau_f = 0.52, tau_c = 0.5 + (tau_f - 0.5) / 2;  // eq. (A.7) with dx_c = 2
const CollisionKind kinds[] = {CollisionKind::bgk, CollisionKind::trt, CollisionKind::mrt};

TEST(Prolongation, EquilibriumMapsToTheSameEquilibrium) {
  for (CollisionKind kind : kinds) {
    double f[Q], g[Q], eq[Q];
    equilibrium(1.0 / 3 + 2e-3, 0.03, -0.02, 0.01, eq);
    for (int i = 0; i < Q; ++i) f[i] = eq[i];
    Prolongation(spec_of(kind), tau_f, tau_c).change_lattice(f);
    Restriction(spec_of(kind), tau_f, tau_c).coarse_node<true>(eq, g);
    for (int i = 0; i < Q; ++i) {
      EXPECT_NEAR(f[i], eq[i], 1e-16) << "kind " << int(kind) << " i " << i;
      EXPECT_NEAR(g[i], eq[i], 1e-16) << "kind " << int(kind) << " i " << i;
    }
  }
}

TEST(Prolongation, NonEquilibriumScalesByTheRatioOfTauDx) {
  // BGK and TRT (whose odd moments are rescaled as the stress): one factor for all.
  for (CollisionKind kind : {CollisionKind::bgk, CollisionKind::trt}) {
    double eq[Q], n[Q], f[Q], fine[Q], coarse[Q];
    equilibrium(1.0 / 3 - 1e-3, -0.01, 0.04, 0.02, eq);
    random_non_equilibrium(5, n);
    for (int i = 0; i < Q; ++i) f[i] = fine[i] = eq[i] + n[i];
    Prolongation(spec_of(kind), tau_f, tau_c).change_lattice(f);
    Restriction(spec_of(kind), tau_f, tau_c).coarse_node<false>(fine, coarse);
    for (int i = 0; i < Q; ++i) {
      EXPECT_NEAR(f[i], eq[i] + tau_f / (2 * tau_c) * n[i], 1e-16) << "i " << i;
      EXPECT_NEAR(coarse[i], eq[i] + 2 * tau_c / tau_f * n[i], 1e-16) << "i " << i;
    }
  }
}

TEST(Restriction, UndoesTheProlongationsRescale) {
  for (CollisionKind kind : kinds) {
    double eq[Q], n[Q], f[Q], back[Q];
    equilibrium(1.0 / 3, 0.02, 0.01, -0.03, eq);
    random_non_equilibrium(11, n);
    for (int i = 0; i < Q; ++i) f[i] = eq[i] + n[i];
    double g[Q];
    for (int i = 0; i < Q; ++i) g[i] = f[i];
    Prolongation(spec_of(kind), tau_f, tau_c).change_lattice(g);
    Restriction(spec_of(kind), tau_f, tau_c).coarse_node<true>(g, back);
    for (int i = 0; i < Q; ++i) EXPECT_NEAR(back[i], f[i], 1e-16) << "kind " << int(kind);
  }
}

TEST(Restriction, FilteredNonEquilibriumIsRescaled) {
  // coarse_node(eq, F[neq]): the given equilibrium plus 2 tau_c / tau_f times the given part.
  double eq[Q], n[Q], out[Q];
  equilibrium(1.0 / 3, 0.01, 0.0, 0.02, eq);
  random_non_equilibrium(3, n);
  Restriction(CollisionSpec{}, tau_f, tau_c).coarse_node<false>(eq, n, out);
  for (int i = 0; i < Q; ++i) EXPECT_NEAR(out[i], eq[i] + 2 * tau_c / tau_f * n[i], 1e-16);
  // add_filtered: sum += w neq over the 16 values.
  double sum[Restriction::neq_values] = {}, neq[Restriction::neq_values] = {};
  for (int i = 0; i < Q; ++i) neq[i] = n[i];
  Restriction::add_filtered(sum, 0.25, neq);
  Restriction::add_filtered(sum, 0.5, neq);
  for (int i = 0; i < Q; ++i) EXPECT_NEAR(sum[i], 0.75 * n[i], 1e-18);
}

// A block in a 64^3 domain with walls on y (a wall-adjacent stencil is one-sided there).
BlockGeometry test_block() {
  return place_block({64, 64, 64}, {true, false, true}, {8, 0, 16}, {24, 20, 16});
}

double cubic(double x, double y, double z) {
  return 1 + 0.1 * x - 0.02 * y + 0.03 * z + 1e-3 * x * y * z + 2e-4 * x * x * x -
         1e-4 * y * y * z + 3e-5 * z * z * z;
}

TEST(Prolongation, SpatialStencilIsExactForCubicFields) {
  const BlockGeometry b = test_block();
  const Index3 nc = b.coarse_nodes();
  // Coincident, one axis midway, two and three axes midway; next to the wall y = 0 and away;
  // positions chosen so that no stencil wraps around the periodic axes.
  const Index3 positions[] = {{20, 10, 30}, {21, 10, 30}, {21, 1, 30}, {21, 3, 31}, {23, 17, 35}};
  for (const Index3& pos : positions) {
    std::vector<StencilNode> s;
    append_prolongation_stencil(b, pos, s);
    // The coarse values at the stencil nodes (coarse node j at fine position 2j), node by node.
    std::vector<double> values(s.size() * Q);
    std::vector<StencilNode> local(s.size());
    for (std::size_t k = 0; k < s.size(); ++k) {
      const std::int64_t g = s[k].node;
      const int x = int(g % nc[0]), y = int((g / nc[0]) % nc[1]), z = int(g / (nc[0] * nc[1]));
      for (int i = 0; i < Q; ++i) values[k * Q + i] = (1 + i) * cubic(2.0 * x, 2.0 * y, 2.0 * z);
      local[k] = {std::int64_t(k), s[k].weight};
    }
    double I[Q];
    Prolongation::interpolate_space(local.data(), local.data() + local.size(), values.data(), I);
    for (int i = 0; i < Q; ++i)
      EXPECT_NEAR(I[i], (1 + i) * cubic(pos[0], pos[1], pos[2]), 1e-12)
          << "at " << pos[0] << " " << pos[1] << " " << pos[2];
  }
}

TEST(Prolongation, TimeWeightsInterpolateTheHistory) {
  // I at t-2, t, t+2 of a + b s + quad c s^2 (s = time - t), interpolated to t+1 (or t+2).
  const double a = 0.3, b = -0.07, c = 0.011;
  auto at = [&](double s) { return a + b * s + c * s * s; };
  auto interpolate = [&](const TimeWeights& w, double quad) {
    double h[3][Q], out[Q];
    for (int k = 0; k < 3; ++k)
      for (int i = 0; i < Q; ++i)
        h[k][i] = a + b * (2 * k - 2) + quad * c * (2 * k - 2) * (2 * k - 2);
    Prolongation::interpolate_time(
        w,
        [&](int k, double(&v)[Q]) {
          for (int i = 0; i < Q; ++i) v[i] = h[k][i];
        },
        out);
    return out[0];
  };
  const TimeWeights quadratic = time_weights(TimeInterpolation::quadratic, 1, 2);
  EXPECT_NEAR(interpolate(quadratic, 1), at(1), 1e-15);
  const TimeWeights linear = time_weights(TimeInterpolation::linear, 1, 2);
  EXPECT_NEAR(interpolate(linear, 0), a + b, 1e-15);
  // Right after priming the quadratic form has no I(t-2): linear.
  const TimeWeights primed = time_weights(TimeInterpolation::quadratic, 1, 1);
  EXPECT_EQ(primed.previous, 0);
  EXPECT_NEAR(interpolate(primed, 0), a + b, 1e-15);
  // Sub-step 2 ends at t+2: I(t+2) itself, the older histories not read.
  const TimeWeights end = time_weights(TimeInterpolation::quadratic, 2, 2);
  EXPECT_EQ(end.next, 1);
  EXPECT_EQ(end.current, 0);
  EXPECT_EQ(end.previous, 0);
  EXPECT_NEAR(interpolate(end, 1), at(2), 1e-15);
}

TEST(Restriction, FullWeightingHasUnitWeightAndKeepsLinearFields) {
  const BlockGeometry b = test_block();
  const Index3 nf = b.fine_nodes();
  auto linear = [](const Index3& q) { return 0.5 + 0.1 * q[0] - 0.2 * q[1] + 0.05 * q[2]; };
  // A twin in the interior: 27 neighbours, the tensor product of (1/4, 1/2, 1/4).
  const Index3 q{10, 8, 6};
  const std::vector<StencilNode> s = full_weighting_stencil(b, q);
  ASSERT_EQ(s.size(), 27u);
  double total = 0, value = 0;
  for (const StencilNode& e : s) {
    const Index3 m{int(e.node % nf[0]), int((e.node / nf[0]) % nf[1]),
                   int(e.node / (std::int64_t(nf[0]) * nf[1]))};
    const double w1[3] = {0.25, 0.5, 0.25};
    EXPECT_DOUBLE_EQ(e.weight, w1[m[0] - q[0] + 1] * w1[m[1] - q[1] + 1] * w1[m[2] - q[2] + 1]);
    total += e.weight;
    value += e.weight * linear(m);
  }
  EXPECT_NEAR(total, 1, 1e-15);
  EXPECT_NEAR(value, linear(q), 1e-14);
  // On the wall y = 0: the 9 neighbours beyond it dropped, the rest renormalised to 1.
  const std::vector<StencilNode> w = full_weighting_stencil(b, {10, 0, 6});
  ASSERT_EQ(w.size(), 18u);
  double wall_total = 0;
  for (const StencilNode& e : w) wall_total += e.weight;
  EXPECT_NEAR(wall_total, 1, 1e-15);
  // The twin of coarse node c is the fine node at the same domain position 2c.
  const Index3 c{8, 3, 12};
  const Index3 t = twin_of(b, c);
  for (int a = 0; a < 3; ++a) EXPECT_EQ(b.fine_position(a, t[a]), 2 * c[a]);
}

}  // namespace
