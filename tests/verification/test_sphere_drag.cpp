// Drag of a sphere in a uniform stream (the "translating" verification body of issue 4, in
// the sphere's frame), against the Schiller-Naumann correlation
//   C_D = 24 / Re (1 + 0.15 Re^0.687)   (Schiller & Naumann 1933; Clift, Grace & Weber 1978)
// which fits measured drag within about 5 % for Re < 800.
//
// Set-up: a sphere of D cells held fixed at (3D, W/2, W/2) in a box periodic on all sides,
// 10 D long in x and W = 6 D wide. A fringe region (the first 1.5 D in x) relaxes the flow to
// (U, 0, 0) each step, g = s(x) ((U, 0, 0) - u), which removes the wake before it re-enters
// and supplies the uniform inflow (the fringe method of Spalart & Watmuff 1993). The drag is
// F_aero.x of eq. (A.20) averaged over the last 10 % of the run, after 16 D/U.
// C_D = F / (1/2 U^2 pi D^2 / 4). No blockage correction is applied: D/W = 1/6 (the lateral
// periodic images raise the drag by a few per cent) — the reported error includes it.
// Label `validation` (minutes on 2 cores): jobs/validate_sphere.sh runs it.
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "winglbm/ib/multi_direct_forcing.hpp"
#include "winglbm/lbm/level.hpp"

using namespace winglbm;

namespace {

double schiller_naumann(double re) { return 24.0 / re * (1.0 + 0.15 * std::pow(re, 0.687)); }

int env_int(const char* name, int fallback) {
  const char* v = std::getenv(name);
  return v ? std::atoi(v) : fallback;
}

double sphere_drag(double re, int d) {
  const double u = 0.04, nu = u * d / re;
  LevelSpec spec;
  spec.nodes = {10 * d, 6 * d, 6 * d};
  spec.periodic = {true, true, true};
  spec.tau = 0.5 + 3 * nu;
  int size = 1, rank = 0;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  spec.rank_grid = choose_rank_grid(size, spec.nodes, {0, 0, 0});
  Level<double> level(MPI_COMM_WORLD, spec);
  level.set_equilibrium([&](int, int, int) { return d3q15::Moments{1.0 / 3, u, 0, 0}; });

  ib::LagrangianPoints pts = ib::make_sphere_points(d, 1.0);
  const Eigen::Vector3d centre(3.0 * d + 0.25, 3.0 * d + 0.1, 3.0 * d - 0.15);
  for (Eigen::Index k = 0; k < pts.size(); ++k) pts.X.col(k) = centre + pts.local.col(k);
  ib::MultiDirectForcing<double> ib(level.decomposition(), 5);

  const Decomposition& dec = level.decomposition();
  const double fringe = 1.5 * d;
  auto strength = [&](int gx) {  // smooth bump over the fringe, peak 0.1 per step
    if (gx >= fringe) return 0.0;
    const double s = std::sin(M_PI * gx / fringe);
    return 0.1 * s * s;
  };
  const int steps = int(16.0 * d / u);
  double drag = 0;
  int samples = 0;
  for (int s = 1; s <= steps; ++s) {
    level.step();
    Field<double>& f = level.populations();
    for_each_node(Box{{0, 0, 0}, f.interior()}, [&](int x, int y, int z) {
      const double k = strength(dec.box.lo[0] + x);
      if (k == 0) return;
      double fi[d3q15::Q];
      for (int i = 0; i < d3q15::Q; ++i) fi[i] = f(i, x, y, z);
      const d3q15::Moments m = d3q15::moments(fi);
      d3q15::add_force(fi, k * (u - m.ux), -k * m.uy, -k * m.uz);
      for (int i = 0; i < d3q15::Q; ++i) f(i, x, y, z) = fi[i];
    });
    const auto r = ib.apply(f, pts);
    if (s > steps - steps / 10) {
      drag += r.force.x();
      ++samples;
    }
    if (rank == 0 && s % (steps / 8) == 0)
      std::printf("  Re %.0f D %d: step %d/%d C_D %.4f\n", re, d, s, steps,
                  r.force.x() / (0.5 * u * u * M_PI * d * d / 4));
  }
  return drag / samples / (0.5 * u * u * M_PI * d * d / 4);
}

}  // namespace

TEST(SphereDrag, SchillerNaumannWithinFivePercent) {
  const int d = env_int("WINGLBM_SPHERE_D", 12);
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  for (double re : {20.0, 100.0}) {
    const double cd = sphere_drag(re, d), ref = schiller_naumann(re);
    if (rank == 0)
      std::printf(
          "sphere D = %d cells, Re = %.0f: C_D = %.4f, Schiller-Naumann %.4f, "
          "error %+.1f %%\n",
          d, re, cd, ref, 100 * (cd / ref - 1));
    EXPECT_NEAR(cd / ref, 1.0, 0.05) << "Re " << re;
  }
}
