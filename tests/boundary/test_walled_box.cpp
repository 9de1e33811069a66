// Walled boxes stepped by Level (lbm/level.hpp), whose walls are boundary/walls.hpp, on 1, 2
// and 4 ranks. References:
// - rest: f = f^eq(p0, 0) is a fixed point of collision, streaming, bounce-back and the slip
//   force (a uniform field streams onto itself and has no slip), so a closed box at rest
//   stays at rest to round-off;
// - no-slip: after the slip-cancelling force every wall node has u = 0 (eq. A.6 with the
//   force of eq. A.9 equal to -u*), whatever the flow;
// - the whole walled box, and its mass, against an independent serial D3Q15 BGK written
//   here from the paper (Appendix A: eqs. A.3-A.9 and the bounce-back of A.4, with the
//   edge/corner rule of walls.hpp), on a plain array of the global domain.
// On-node bounce-back does not conserve mass exactly (the populations a wall node pushes out
// differ from those it reflects until the flow is steady), so the closed box's mass is
// checked against the reference's, and its drift is printed.
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "support/gather.hpp"
#include "support/mpi_world.hpp"
#include "winglbm/lbm/level.hpp"

using namespace winglbm;

namespace {

constexpr double tau = 0.56;

LevelSpec box_spec(const Index3& nodes, const std::array<bool, 3>& periodic,
                   const std::array<double, 3>& force) {
  LevelSpec spec;
  spec.nodes = nodes;
  spec.periodic = periodic;
  spec.tau = tau;
  spec.body_force = force;
  spec.rank_grid = choose_rank_grid(test::world_size(), nodes, {0, 0, 0});
  return spec;
}

// A flow that reaches every wall, edge and corner.
d3q15::Moments initial(int x, int y, int z) {
  return {1.0 / 3 + 1e-3 * std::cos(0.7 * x + 0.3 * z), 0.03 * std::sin(0.5 * y + 0.2 * x),
          0.02 * std::cos(0.4 * z) * std::sin(0.6 * x), 0.025 * std::sin(0.3 * x + 0.5 * y)};
}

// The reference: one serial D3Q15 BGK lattice over the whole domain, push streaming,
// walls on the outermost nodes of every non-periodic axis.
struct SerialLattice {
  Index3 n;
  std::array<bool, 3> periodic;
  std::array<double, 3> force;
  std::vector<double> f;  // [node][i], node x-fastest

  std::size_t at(const Index3& g) const { return (std::size_t(g[2]) * n[1] + g[1]) * n[0] + g[0]; }
  bool outside(const Index3& g) const {
    for (int a = 0; a < 3; ++a)
      if (!periodic[a] && (g[a] < 0 || g[a] >= n[a])) return true;
    return false;
  }
  Index3 wrap(Index3 g) const {
    for (int a = 0; a < 3; ++a) g[a] = (g[a] % n[a] + n[a]) % n[a];
    return g;
  }
  bool on_wall(const Index3& g) const {
    for (int a = 0; a < 3; ++a)
      if (!periodic[a] && (g[a] == 0 || g[a] == n[a] - 1)) return true;
    return false;
  }
  static double feq(int i, double p, const double* u) {
    using namespace d3q15;
    const double cu = cx[i] * u[0] + cy[i] * u[1] + cz[i] * u[2];
    const double uu = u[0] * u[0] + u[1] * u[1] + u[2] * u[2];
    return E[i] * (3 * p + 3 * cu + 4.5 * cu * cu - 1.5 * uu);  // eq. (A.4)
  }
  void moments(const double* fi, double& p, double* u) const {
    p = 0;
    u[0] = u[1] = u[2] = 0;
    for (int i = 0; i < d3q15::Q; ++i) {
      p += fi[i];
      for (int a = 0; a < 3; ++a) u[a] += d3q15::c(i, a) * fi[i];
    }
    p /= 3;  // eqs. (A.5), (A.6)
  }
  template <class Fn>
  void each(Fn&& fn) const {
    for (int z = 0; z < n[2]; ++z)
      for (int y = 0; y < n[1]; ++y)
        for (int x = 0; x < n[0]; ++x) fn(Index3{x, y, z});
  }
  void init() {
    f.assign(std::size_t(n[0]) * n[1] * n[2] * d3q15::Q, 0);
    each([&](const Index3& g) {
      const auto m = initial(g[0], g[1], g[2]);
      const double u[3] = {m.ux, m.uy, m.uz};
      for (int i = 0; i < d3q15::Q; ++i) f[at(g) * 15 + i] = feq(i, m.p, u);
    });
  }
  void step() {
    using namespace d3q15;
    std::vector<double> post(f.size()), next(f.size(), 0);
    each([&](const Index3& g) {  // collision, eq. (A.3)
      const double* fi = &f[at(g) * 15];
      double p, u[3];
      moments(fi, p, u);
      for (int i = 0; i < Q; ++i) post[at(g) * 15 + i] = fi[i] - (fi[i] - feq(i, p, u)) / tau;
    });
    each([&](const Index3& g) {  // streaming to x + c_i; beyond a wall a population is lost
      for (int i = 0; i < Q; ++i) {
        const Index3 d{g[0] + cx[i], g[1] + cy[i], g[2] + cz[i]};
        if (!outside(d)) next[at(wrap(d)) * 15 + i] = post[at(g) * 15 + i];
      }
    });
    each([&](const Index3& g) {  // bounce-back and the slip-cancelling force
      if (!on_wall(g)) return;
      double* fi = &next[at(g) * 15];
      for (int i = 1; i < Q; ++i) {
        if (!outside({g[0] - cx[i], g[1] - cy[i], g[2] - cz[i]})) continue;
        const bool pair_out = outside({g[0] + cx[i], g[1] + cy[i], g[2] + cz[i]});
        fi[i] = pair_out ? post[at(g) * 15 + opposite[i]] : fi[opposite[i]];
      }
      double p, u[3];
      moments(fi, p, u);
      for (int i = 0; i < Q; ++i) fi[i] -= 3 * E[i] * (cx[i] * u[0] + cy[i] * u[1] + cz[i] * u[2]);
    });
    each([&](const Index3& g) {  // uniform body force on the other nodes, eq. (A.9)
      if (on_wall(g)) return;
      for (int i = 0; i < Q; ++i)
        next[at(g) * 15 + i] += 3 * E[i] * (cx[i] * force[0] + cy[i] * force[1] + cz[i] * force[2]);
    });
    f.swap(next);
  }
  double mass() const {
    double m = 0;
    for (double v : f) m += v;
    return m / 3;
  }
};

double level_mass(const Level<double>& level) {
  double m = 0;
  for_each_node(Box{{0, 0, 0}, level.populations().interior()},
                [&](int x, int y, int z) { m += level.moments_at(x, y, z).p; });
  double total = 0;
  MPI_Allreduce(&m, &total, 1, MPI_DOUBLE, MPI_SUM, level.decomposition().comm);
  return total;
}

void compare_with_serial(const Index3& nodes, const std::array<bool, 3>& periodic,
                         const std::array<double, 3>& force, int steps) {
  Level<double> level(MPI_COMM_WORLD, box_spec(nodes, periodic, force));
  level.set_equilibrium(initial);
  SerialLattice ref{nodes, periodic, force, {}};
  ref.init();
  const double m0 = ref.mass();
  double worst_mass = 0;
  for (int s = 0; s < steps; ++s) {
    level.step();
    ref.step();
    worst_mass = std::max(worst_mass, std::abs(level_mass(level) - ref.mass()));
  }
  EXPECT_LE(worst_mass, 1e-11 * m0);
  const auto state = test::gather_state(level);
  if (test::world_rank() != 0) return;
  double worst = 0, max_u = 0;
  ref.each([&](const Index3& g) {
    double p, u[3];
    ref.moments(&ref.f[ref.at(g) * 15], p, u);
    const std::size_t k = state.at(g[0], g[1], g[2]);
    worst = std::max({worst, std::abs(state.p[k] - p), std::abs(state.ux[k] - u[0]),
                      std::abs(state.uy[k] - u[1]), std::abs(state.uz[k] - u[2])});
    max_u = std::max(max_u, std::abs(u[0]) + std::abs(u[1]) + std::abs(u[2]));
  });
  std::printf(
      "%d x %d x %d, periodic %d%d%d, %d steps: max difference to the serial reference "
      "%.2e; mass drift %.2e of %.6f\n",
      nodes[0], nodes[1], nodes[2], periodic[0], periodic[1], periodic[2], steps, worst,
      ref.mass() - m0, m0);
  EXPECT_GT(max_u, 1e-3);  // the flow is still there
  EXPECT_LE(worst, 1e-12);
}

}  // namespace

TEST(WalledBox, ClosedBoxAgainstSerialReference) {
  compare_with_serial({9, 8, 10}, {false, false, false}, {0, 0, 0}, 60);
}

TEST(WalledBox, PaperBoundariesWithForceAgainstSerialReference) {
  compare_with_serial({8, 9, 10}, {true, false, false}, {2e-5, -1e-5, 1e-5}, 60);
}

TEST(WalledBox, RestStaysAtRest) {
  const double p0 = 0.3;
  Level<double> level(MPI_COMM_WORLD, box_spec({7, 8, 9}, {false, false, false}, {0, 0, 0}));
  level.set_equilibrium([&](int, int, int) { return d3q15::Moments{p0, 0, 0, 0}; });
  for (int s = 0; s < 100; ++s) level.step();
  double worst = 0;
  const Field<double>& f = level.populations();
  for (int i = 0; i < d3q15::Q; ++i)
    for_each_node(Box{{0, 0, 0}, f.interior()}, [&](int x, int y, int z) {
      worst = std::max(worst, std::abs(f(i, x, y, z) - 3 * d3q15::E[i] * p0));
    });
  EXPECT_LE(worst, 1e-15);
}

TEST(WalledBox, WallNodesHaveNoVelocity) {
  const Index3 nodes{8, 7, 9};
  Level<double> level(MPI_COMM_WORLD, box_spec(nodes, {true, false, false}, {1e-5, 2e-5, 0}));
  level.set_equilibrium(initial);
  const Box& b = level.decomposition().box;
  for (int s = 0; s < 30; ++s) {
    level.step();
    for_each_node(Box{{0, 0, 0}, level.populations().interior()}, [&](int x, int y, int z) {
      const int gy = b.lo[1] + y, gz = b.lo[2] + z;
      if (gy != 0 && gy != nodes[1] - 1 && gz != 0 && gz != nodes[2] - 1) return;
      const auto m = level.moments_at(x, y, z);
      EXPECT_NEAR(std::abs(m.ux) + std::abs(m.uy) + std::abs(m.uz), 0.0, 1e-15);
    });
  }
}
