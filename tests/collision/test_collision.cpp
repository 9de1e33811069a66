// The collision operators (include/winglbm/collision/) node by node, and the interface's
// moment-by-moment rescaling (refinement/rescale.hpp). References: the D3Q15 moment basis of
// d'Humieres et al. (2002), appendix A, rebuilt here from its polynomials in c_i (not from the
// hand-written rows of collision/moments.hpp), and the BGK operator of eq. (A.3):
//  * TRT and MRT keep p and u (eqs. A.5, A.6);
//  * MRT relaxes every moment m_k of the basis as m_k - s_k (m_k - m_k^eq), s_k its group's
//    rate (collision/spec.hpp);
//  * with every rate 1/tau, MRT is BGK, and TRT with tau- = tau is BGK (to round-off);
//  * TRT is MRT with the even rates at 1/tau and the odd at 1/tau-;
//  * the interface rescales each moment's non-equilibrium part by tau_k,f / (2 tau_k,c) (the
//    odd moments by the stress times), and the two directions are inverse; BGK's form is
//    unchanged.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "winglbm/collision/any.hpp"
#include "winglbm/refinement/restriction.hpp"

using namespace winglbm;
using namespace winglbm::d3q15;

namespace {

// Row k of the basis, evaluated from its polynomial, and the group of the row.
enum Group { conserved, shear, bulk, ghost, flux, xyz };
struct Row {
  double v[Q];
  Group group;
};

std::vector<Row> basis() {
  std::vector<Row> rows;
  auto add = [&](Group g, auto poly) {
    Row r{{}, g};
    for (int i = 0; i < Q; ++i) {
      const double x = cx[i], y = cy[i], z = cz[i], c2 = x * x + y * y + z * z;
      r.v[i] = poly(x, y, z, c2);
    }
    rows.push_back(r);
  };
  add(conserved, [](double, double, double, double) { return 1.0; });
  add(bulk, [](double, double, double, double c2) { return c2 - 2; });
  add(ghost, [](double, double, double, double c2) { return (15 * c2 * c2 - 55 * c2 + 32) / 2; });
  add(conserved, [](double x, double, double, double) { return x; });
  add(conserved, [](double, double y, double, double) { return y; });
  add(conserved, [](double, double, double z, double) { return z; });
  add(flux, [](double x, double, double, double c2) { return (5 * c2 - 13) * x / 2; });
  add(flux, [](double, double y, double, double c2) { return (5 * c2 - 13) * y / 2; });
  add(flux, [](double, double, double z, double c2) { return (5 * c2 - 13) * z / 2; });
  add(shear, [](double x, double, double, double c2) { return 3 * x * x - c2; });
  add(shear, [](double, double y, double z, double) { return y * y - z * z; });
  add(shear, [](double x, double y, double, double) { return x * y; });
  add(shear, [](double, double y, double z, double) { return y * z; });
  add(shear, [](double x, double, double z, double) { return x * z; });
  add(xyz, [](double x, double y, double z, double) { return x * y * z; });
  return rows;
}

double dot(const double (&a)[Q], const double (&b)[Q]) {
  double s = 0;
  for (int i = 0; i < Q; ++i) s += a[i] * b[i];
  return s;
}

void random_populations(double (&f)[Q], unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> d(-1, 1);
  const double ux = 0.05 * d(gen), uy = 0.04 * d(gen), uz = -0.03 * d(gen);
  for (int i = 0; i < Q; ++i)
    f[i] = equilibrium<double>(i, 1.0 / 3, ux, uy, uz) + 0.01 * E[i] * d(gen);
}

double rate(const RelaxationTimes& t, Group g) {
  switch (g) {
    case shear:
      return 1 / t.shear;
    case bulk:
      return 1 / t.bulk;
    case ghost:
      return 1 / t.ghost;
    case flux:
      return 1 / t.flux;
    case xyz:
      return 1 / t.xyz;
    default:
      return 0;
  }
}

template <class Op>
void apply(const Op& op, double (&f)[Q]) {
  op.apply(f);
}

CollisionSpec spec_of(CollisionKind kind, double magic, double bulk_ratio, double ghost_rate,
                      double flux_rate = 1.6) {
  CollisionSpec c;
  c.energy_flux_rate = flux_rate;
  c.kind = kind;
  c.trt_magic = magic;
  c.bulk_viscosity_ratio = bulk_ratio;
  c.ghost_rate = ghost_rate;
  return c;
}

}  // namespace

TEST(MomentBasis, RowsAreOrthogonal) {
  const auto rows = basis();
  for (std::size_t a = 0; a < rows.size(); ++a)
    for (std::size_t b = 0; b < a; ++b) EXPECT_EQ(dot(rows[a].v, rows[b].v), 0.0) << a << " " << b;
}

TEST(Collision, TrtAndMrtKeepPressureAndVelocity) {
  for (CollisionKind kind : {CollisionKind::trt, CollisionKind::mrt}) {
    const CollisionSpec c = spec_of(kind, 3.0 / 16, 10, 1.2);
    const auto op = make_collision<double>(c, 0.507);
    double f[Q];
    random_populations(f, 3);
    const Moments before = moments(f);
    std::visit([&](const auto& o) { apply(o, f); }, op);
    const Moments after = moments(f);
    EXPECT_NEAR(after.p, before.p, 1e-16);
    EXPECT_NEAR(after.ux, before.ux, 1e-16);
    EXPECT_NEAR(after.uy, before.uy, 1e-16);
    EXPECT_NEAR(after.uz, before.uz, 1e-16);
  }
}

TEST(Collision, MrtRelaxesEveryMomentAtItsRate) {
  const auto rows = basis();
  for (double tau : {0.503, 0.56, 1.3}) {
    const CollisionSpec c = spec_of(CollisionKind::mrt, 0.21, 7.0, 1.3);
    const RelaxationTimes t = relaxation_times(c, tau);
    double f[Q], eq[Q];
    random_populations(f, 7);
    const Moments m = moments(f);
    for (int i = 0; i < Q; ++i) eq[i] = equilibrium<double>(i, m.p, m.ux, m.uy, m.uz);
    double before[Q];
    for (int i = 0; i < Q; ++i) before[i] = f[i];
    MRT<double>(t).apply(f);
    for (const Row& r : rows) {
      const double neq_before = dot(r.v, before) - dot(r.v, eq);
      const double expected = dot(r.v, eq) + (1 - rate(t, r.group)) * neq_before;
      EXPECT_NEAR(dot(r.v, f), expected, 5e-15)  // round-off of sums of up to 15 terms ~ 1
          << "group " << r.group << " tau " << tau;
    }
  }
}

TEST(Collision, MrtWithAllRatesAtOneOverTauIsBgk) {
  for (double tau : {0.5005, 0.52, 0.8}) {
    // bulk ratio 1: tau_e = tau; ghost and flux rates 1/tau; TRT: Lambda = (tau - 1/2)^2.
    const CollisionSpec c = spec_of(CollisionKind::mrt, 0, 1, 1 / tau, 1 / tau);
    const RelaxationTimes t = relaxation_times(c, tau);
    const RelaxationTimes trt =
        relaxation_times(spec_of(CollisionKind::trt, (tau - 0.5) * (tau - 0.5), 1, 1), tau);
    EXPECT_NEAR(trt.flux, tau, 1e-14);
    double a[Q], b[Q], tr[Q];
    random_populations(a, 11);
    for (int i = 0; i < Q; ++i) tr[i] = b[i] = a[i];
    MRT<double>(t).apply(a);
    BGK<double>(tau).apply(b);
    TRT<double>(tau, trt.flux).apply(tr);
    for (int i = 0; i < Q; ++i) {
      EXPECT_NEAR(a[i], b[i], 1e-16) << "MRT, i " << i << " tau " << tau;
      EXPECT_NEAR(tr[i], b[i], 1e-16) << "TRT, i " << i << " tau " << tau;
    }
  }
}

TEST(Collision, BgkBulkRelaxesOnlyTheEnergyApartFromBgk) {
  // BGK_BULK: every moment at BGK's tau but the energy e at tau_e = 1/2 + ratio (tau - 1/2).
  // At ratio 1 it is BGK (the independent scalar kernel of bgk.hpp); at ratio 10 only e differs.
  for (double tau : {0.5005, 0.52, 0.8}) {
    const RelaxationTimes ten = relaxation_times(spec_of(CollisionKind::bgk_bulk, 0, 10, 1), tau);
    EXPECT_EQ(ten.shear, tau);
    EXPECT_EQ(ten.ghost, tau);
    EXPECT_EQ(ten.flux, tau);
    EXPECT_EQ(ten.xyz, tau);
    EXPECT_NEAR(ten.bulk, 0.5 + 10 * (tau - 0.5), 1e-15);
    double a[Q], b[Q];
    random_populations(a, 13);
    for (int i = 0; i < Q; ++i) b[i] = a[i];
    std::visit([&](const auto& o) { apply(o, a); },
               make_collision<double>(spec_of(CollisionKind::bgk_bulk, 0, 1, 1), tau));
    BGK<double>(tau).apply(b);
    for (int i = 0; i < Q; ++i) EXPECT_NEAR(a[i], b[i], 1e-16) << "i " << i << " tau " << tau;
  }
}

TEST(Collision, TrtIsMrtWithEvenRatesAtOneOverTau) {
  const double tau = 0.512, tau_minus = 0.5 + 3.0 / 16 / (tau - 0.5);
  const CollisionSpec trt = spec_of(CollisionKind::trt, 3.0 / 16, 10, 1);
  // MRT's ghost rate is epsilon's and m_xyz's: equal to 1/tau and 1/tau- at once only if
  // tau = tau-, so m_xyz is set here through a TRT-like MRT of two rates.
  RelaxationTimes t{tau, tau, tau, tau_minus, tau_minus};
  double a[Q], b[Q];
  random_populations(a, 5);
  for (int i = 0; i < Q; ++i) b[i] = a[i];
  std::visit([&](const auto& o) { apply(o, a); }, make_collision<double>(trt, tau));
  MRT<double>(t).apply(b);
  for (int i = 0; i < Q; ++i) EXPECT_NEAR(a[i], b[i], 1e-16) << i;
}

TEST(Collision, RelaxationTimesOfTheTwoLevels) {
  // Same nu, Lambda and bulk viscosity on both levels: tau_c - 1/2 = (tau_f - 1/2) / 2.
  const double tau_f = 0.51, tau_c = 0.5 + (tau_f - 0.5) / 2;
  const CollisionSpec c = spec_of(CollisionKind::mrt, 3.0 / 16, 10, 1.1);
  const RelaxationTimes f = relaxation_times(c, tau_f), k = relaxation_times(c, tau_c);
  const RelaxationTimes ft = relaxation_times(spec_of(CollisionKind::trt, 3.0 / 16, 1, 1), tau_f),
                        kt = relaxation_times(spec_of(CollisionKind::trt, 3.0 / 16, 1, 1), tau_c);
  EXPECT_NEAR((ft.shear - 0.5) * (ft.flux - 0.5), 3.0 / 16, 1e-15);
  EXPECT_NEAR((kt.shear - 0.5) * (kt.xyz - 0.5), 3.0 / 16, 1e-15);
  EXPECT_EQ(f.flux, 1 / 1.6);
  EXPECT_EQ(f.xyz, 1 / 1.1);
  // zeta = (2/9)(tau_e - 1/2) dx: the same physical bulk viscosity (dx_c = 2).
  EXPECT_NEAR(2.0 / 9 * (f.bulk - 0.5), 2 * 2.0 / 9 * (k.bulk - 0.5), 1e-15);
  EXPECT_NEAR(2.0 / 9 * (f.bulk - 0.5), 10 * 2.0 / 3 * (tau_f - 0.5) / 3, 1e-15);
  EXPECT_EQ(f.ghost, 1 / 1.1);
  EXPECT_EQ(k.ghost, 1 / 1.1);
  const RelaxationTimes b = relaxation_times(CollisionSpec{}, tau_f);
  EXPECT_EQ(b.shear, tau_f);
  EXPECT_EQ(b.bulk, tau_f);
  EXPECT_EQ(b.flux, tau_f);
  EXPECT_EQ(b.xyz, tau_f);
}

TEST(Rescale, EveryMomentScalesByItsOwnTimes) {
  const auto rows = basis();
  const double tau_f = 0.508, tau_c = 0.5 + (tau_f - 0.5) / 2;
  for (CollisionKind kind : {CollisionKind::trt, CollisionKind::mrt}) {
    const CollisionSpec c = spec_of(kind, 3.0 / 16, 10, 1.2);
    RelaxationTimes tf = relaxation_times(c, tau_f), tc = relaxation_times(c, tau_c);
    tf.flux = tf.xyz = tf.shear;  // the odd moments are rescaled as the stress (rescale.hpp)
    tc.flux = tc.xyz = tc.shear;
    for (bool to_coarse : {false, true}) {
      const NonEquilibriumRescale r = to_coarse ? NonEquilibriumRescale::to_coarse(c, tau_f, tau_c)
                                                : NonEquilibriumRescale::to_fine(c, tau_f, tau_c);
      EXPECT_EQ(r.by_moment(), kind == CollisionKind::mrt);  // TRT: BGK's single factor
      double f[Q], eq[Q], before[Q];
      random_populations(f, 9);
      const Moments m = moments(f);
      for (int i = 0; i < Q; ++i) {
        eq[i] = equilibrium<double>(i, m.p, m.ux, m.uy, m.uz);
        before[i] = f[i];
      }
      if (to_coarse) {
        const double fine[Q] = {f[0], f[1], f[2],  f[3],  f[4],  f[5],  f[6], f[7],
                                f[8], f[9], f[10], f[11], f[12], f[13], f[14]};
        Restriction(c, tau_f, tau_c).coarse_node<true>(fine, f);
      } else {
        Prolongation(c, tau_f, tau_c).change_lattice(f);
      }
      for (const Row& row : rows) {
        auto times = [&](const RelaxationTimes& t) {
          return row.group == shear   ? t.shear
                 : row.group == bulk  ? t.bulk
                 : row.group == ghost ? t.ghost
                 : row.group == flux  ? t.flux
                                      : t.xyz;
        };
        const double factor = row.group == conserved ? 1
                              : to_coarse            ? 2 * times(tc) / times(tf)
                                                     : times(tf) / (2 * times(tc));
        const double expected = dot(row.v, eq) + factor * (dot(row.v, before) - dot(row.v, eq));
        EXPECT_NEAR(dot(row.v, f), expected, 1e-15)
            << "kind " << int(kind) << " group " << row.group << " to coarse " << to_coarse;
      }
    }
    // Fine -> coarse -> fine is the identity.
    double f[Q], g[Q];
    random_populations(f, 13);
    for (int i = 0; i < Q; ++i) g[i] = f[i];
    double h[Q];
    Restriction(c, tau_f, tau_c).coarse_node<true>(g, h);
    Prolongation(c, tau_f, tau_c).change_lattice(h);
    for (int i = 0; i < Q; ++i) g[i] = h[i];
    for (int i = 0; i < Q; ++i) EXPECT_NEAR(g[i], f[i], 1e-16);
  }
}

TEST(Rescale, BgkKeepsTheSingleFactor) {
  const NonEquilibriumRescale a = NonEquilibriumRescale::to_fine(CollisionSpec{}, 0.52, 0.51);
  const NonEquilibriumRescale b = NonEquilibriumRescale::to_fine(0.52, 0.51);
  EXPECT_FALSE(a.by_moment());
  EXPECT_EQ(a.factor, b.factor);
  const NonEquilibriumRescale c = NonEquilibriumRescale::to_coarse(CollisionSpec{}, 0.52, 0.51);
  EXPECT_FALSE(c.by_moment());
  EXPECT_EQ(c.factor, NonEquilibriumRescale::to_coarse(0.52, 0.51).factor);
}
