// The Lagrangian point sets of DESIGN.md section 2 and appendix A.3. References: the counts
// n x n and L / dx and the volume elements (S/N) dx and dx^3 stated there, the geometry of an
// L x L square partitioned into n x n cells, and the area pi D^2 of a sphere.
// Sums use std::accumulate: GCC 12 with -march=native (AVX-512) warns falsely
// (-Wmaybe-uninitialized inside its own intrinsics) on Eigen's vectorised VectorXd::sum().
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>
#include <utility>

#include "winglbm/ib/lagrangian_points.hpp"
#include "winglbm/kinematics/revolving.hpp"
#include "winglbm/kinematics/rotations.hpp"

using namespace winglbm::ib;
using Eigen::Vector3d;

namespace {
double total(const Eigen::VectorXd& v) { return std::accumulate(v.begin(), v.end(), 0.0); }
}  // namespace
using winglbm::kinematics::BodyState;
using winglbm::kinematics::kPi;
using winglbm::kinematics::RevolvingKinematics;
using winglbm::kinematics::RevolvingParams;

TEST(LagrangianPoints, CountsPerWingAndRod) {
  for (double L : {12.0, 16.0, 40.0}) {
    const int n = static_cast<int>(L);
    auto pts = make_wing_body_points(L, 1.0, Vector3d::UnitY(), true);
    EXPECT_EQ(pts.count(Part::wing0), n * n);
    EXPECT_EQ(pts.count(Part::wing1), n * n);
    EXPECT_EQ(pts.count(Part::rod), n);
    EXPECT_EQ(pts.size(), 2 * n * n + n);
    auto no_rod = make_wing_body_points(L, 1.0, Vector3d::UnitY(), false);
    EXPECT_EQ(no_rod.count(Part::rod), 0);
    EXPECT_EQ(no_rod.size(), 2 * n * n);
  }
  EXPECT_EQ(points_per_side(12.6, 1.0), 13);  // n = round(L / dx)
  EXPECT_EQ(points_per_side(10.0, 0.5), 20);
  EXPECT_THROW(points_per_side(0.2, 1.0), std::invalid_argument);
}

TEST(LagrangianPoints, VolumeElementsAreAreaPerPointTimesDx) {
  // Wing: Delta V = (S/N) dx, so a wing's points sum to L^2 dx; rod: Delta V = dx^3.
  for (double dx : {1.0, 0.5}) {
    const double L = 12.0;
    auto pts = make_wing_body_points(L, dx, Vector3d::UnitX(), true);
    double wing0 = 0;
    for (Eigen::Index i = 0; i < pts.size(); ++i) {
      if (pts.part[i] == Part::wing0) wing0 += pts.dV[i];
      // S/N = dx^2 on the wings; dx^3 on the rod.
      EXPECT_DOUBLE_EQ(pts.dV[i], dx * dx * dx) << to_string(pts.part[i]);
    }
    EXPECT_NEAR(wing0, L * L * dx, 1e-12);
  }
  // L not a whole number of dx: S/N = (L/n)^2 keeps the total area exact.
  auto odd = make_wing_body_points(12.6, 1.0, Vector3d::UnitX(), false);
  EXPECT_NEAR(total(odd.dV), 2 * 12.6 * 12.6, 1e-10);
}

TEST(LagrangianPoints, RetractionPullsTheFreeEdgesInAndKeepsTheRoot) {
  // ib.retraction_cells = r: the points partition [-L/2 + r, L/2 - r] x [0, L - r] in the
  // wing frame (xi, eta), n x n cell centres of that rectangle; Delta V its area per point
  // times dx. The reference is the rectangle written out here, not the code's formula.
  const double L = 12.0, r = 0.75;
  const int n = 12;
  auto pts = make_wing_body_points(L, 1.0, Vector3d::UnitY(), false, r);
  auto flat = make_wing_body_points(L, 1.0, Vector3d::UnitY(), false);
  ASSERT_EQ(pts.size(), flat.size());
  const double hx = (L - 2 * r) / n, he = (L - r) / n;
  double xi_min = 1e9, xi_max = -1e9, eta_min = 1e9, eta_max = -1e9, area = 0;
  for (Eigen::Index k = 0; k < pts.size(); ++k) {
    if (pts.part[k] != Part::wing0) continue;
    xi_min = std::min(xi_min, pts.local(0, k));
    xi_max = std::max(xi_max, pts.local(0, k));
    eta_min = std::min(eta_min, pts.local(2, k));
    eta_max = std::max(eta_max, pts.local(2, k));
    EXPECT_EQ(pts.local(1, k), 0.0);
    area += pts.dV[k];
  }
  EXPECT_NEAR(xi_min, -L / 2 + r + hx / 2, 1e-12);  // leading/trailing edges pulled in
  EXPECT_NEAR(xi_max, L / 2 - r - hx / 2, 1e-12);
  EXPECT_NEAR(eta_min, he / 2, 1e-12);          // the root stays at the rod
  EXPECT_NEAR(eta_max, L - r - he / 2, 1e-12);  // the tip pulled in
  EXPECT_NEAR(area, (L - 2 * r) * (L - r), 1e-10);
  // r = 0 is the paper's point set, bit for bit.
  auto zero = make_wing_body_points(L, 1.0, Vector3d::UnitY(), false, 0.0);
  EXPECT_TRUE((zero.local.array() == flat.local.array()).all());
  EXPECT_TRUE((zero.dV.array() == flat.dV.array()).all());
  EXPECT_THROW(make_wing_body_points(L, 1.0, Vector3d::UnitY(), false, L / 4),
               std::invalid_argument);
  EXPECT_THROW(make_wing_body_points(L, 1.0, Vector3d::UnitY(), false, -0.1),
               std::invalid_argument);
}

TEST(LagrangianPoints, EachWingIsAPlanarLByLSquareFromTheBodyCentre) {
  // Revolving wings at an arbitrary time and pitch: each wing's points must be an n x n
  // grid of spacing h = L/n in one plane, its cells tiling an L x L square whose root edge
  // mid-point is the body centre.
  const double L = 16.0, dx = 1.0;
  const int n = 16;
  const double h = L / n;
  const RevolvingKinematics k(RevolvingParams{35, 1000});
  const BodyState body{Vector3d(100.5, 80.25, 99.0), Vector3d::Zero()};
  auto pts = make_wing_body_points(k, L, dx, true, 123.4, body);
  for (Part wing : {Part::wing0, Part::wing1}) {
    const Eigen::Index base = wing == Part::wing0 ? 0 : n * n;
    // Points i + n j of the wing: i along the chord, j along the span.
    auto P = [&](int i, int j) -> Vector3d { return pts.X.col(base + i + n * j); };
    const Vector3d chord = (P(n - 1, 0) - P(0, 0)) / ((n - 1) * h);
    const Vector3d span = (P(0, n - 1) - P(0, 0)) / ((n - 1) * h);
    EXPECT_NEAR(chord.norm(), 1.0, 1e-13);
    EXPECT_NEAR(span.norm(), 1.0, 1e-13);
    EXPECT_NEAR(chord.dot(span), 0.0, 1e-13);
    const Vector3d normal = chord.cross(span);
    std::set<std::pair<long, long>> cells;
    for (Eigen::Index q = base; q < base + n * n; ++q) {
      ASSERT_EQ(pts.part[q], wing);
      const Vector3d r = pts.X.col(q) - P(0, 0);
      EXPECT_NEAR(r.dot(normal), 0.0, 1e-12);  // one plane
      const double a = r.dot(chord) / h, b = r.dot(span) / h;
      EXPECT_NEAR(a, std::round(a), 1e-12);  // on the grid of cell centres
      EXPECT_NEAR(b, std::round(b), 1e-12);
      cells.insert({std::lround(a), std::lround(b)});
    }
    // n^2 distinct cells indexed 0..n-1 on both axes: the partition of the whole square.
    EXPECT_EQ(cells.size(), static_cast<std::size_t>(n * n));
    EXPECT_EQ(cells.begin()->first, 0);
    EXPECT_EQ(cells.rbegin()->first, n - 1);
    // Root edge mid-point: half a cell before P(0, 0) along the span, (L - h)/2 along the chord.
    const Vector3d root_mid = P(0, 0) + 0.5 * (L - h) * chord - 0.5 * h * span;
    EXPECT_LT((root_mid - body.centre).norm(), 1e-12);
  }
}

TEST(LagrangianPoints, RodPointsAreSpacedDxThroughTheCentre) {
  const double L = 20.0;
  auto pts = make_wing_body_points(L, 1.0, Vector3d(0, 2, 0), true);  // axis normalised
  std::vector<double> s;
  for (Eigen::Index i = 0; i < pts.size(); ++i)
    if (pts.part[i] == Part::rod) {
      EXPECT_EQ(pts.local(0, i), 0.0);
      EXPECT_EQ(pts.local(2, i), 0.0);
      s.push_back(pts.local(1, i));
    }
  ASSERT_EQ(s.size(), 20u);
  std::sort(s.begin(), s.end());
  for (std::size_t i = 1; i < s.size(); ++i) EXPECT_NEAR(s[i] - s[i - 1], 1.0, 1e-13);
  EXPECT_NEAR(s.front() + s.back(), 0.0, 1e-13);  // centred on the body centre
  EXPECT_NEAR(s.back() - s.front(), L - 1.0, 1e-13);
}

TEST(LagrangianPoints, SpherePointsCoverTheSurfaceEvenly) {
  const double D = 10.0, dx = 1.0;
  auto pts = make_sphere_points(D, dx);
  const Eigen::Index N = std::lround(kPi * D * D);
  ASSERT_EQ(pts.size(), N);
  EXPECT_EQ(pts.count(Part::sphere), N);
  EXPECT_NEAR(total(pts.dV), kPi * D * D * dx, 1e-10);  // total area times dx
  for (Eigen::Index i = 0; i < N; ++i) EXPECT_NEAR(pts.local.col(i).norm(), D / 2, 1e-12);
  // Evenly spread: the centroid is at the centre to O(1/N), and every point's nearest
  // neighbour is at about the spacing dx (a golden spiral gives ~0.8-1.1 dx away from the poles).
  EXPECT_LT(pts.local.rowwise().mean().norm(), 2.0 * D / static_cast<double>(N));
  double lo = 1e300, hi = 0;
  for (Eigen::Index i = 0; i < N; ++i) {
    double nn = 1e300;
    for (Eigen::Index j = 0; j < N; ++j)
      if (j != i) nn = std::min(nn, (pts.local.col(i) - pts.local.col(j)).norm());
    lo = std::min(lo, nn);
    hi = std::max(hi, nn);
  }
  EXPECT_GT(lo, 0.5 * dx);
  EXPECT_LT(hi, 1.5 * dx);
  // A coarser target spacing gives fewer points.
  EXPECT_EQ(make_sphere_points(D, dx, 2.0).size(), std::lround(kPi * D * D / 4));
}
