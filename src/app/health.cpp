#include "winglbm/app/health.hpp"

#include <algorithm>
#include <array>
#include <climits>
#include <cmath>

#include "winglbm/lattice/d3q15.hpp"

namespace winglbm {

namespace {

// Sends `place` from rank `owner` to all (level index into `levels`, then the node).
template <class T>
NodePlace share(const std::vector<LevelView<T>>& levels, int owner, int level, const Index3& node,
                MPI_Comm comm) {
  int buffer[4] = {level, node[0], node[1], node[2]};
  MPI_Bcast(buffer, 4, MPI_INT, owner, comm);
  return {levels.at(std::size_t(buffer[0])).name, {buffer[1], buffer[2], buffer[3]}};
}

// Which of this rank's nodes of level `l` lie within a finer level's nodes: their values there
// are restricted from that level (refinement/restriction.hpp), so a fault is named where it was
// computed. A node is covered when it is inside a finer level on every axis, so the test is
// kept per axis, once per check: `axis[a][i]` for local index i along axis a, one set per
// finer level.
struct Cover {
  std::array<std::vector<char>, 3> axis;
};

template <class T>
std::vector<Cover> finer_levels_over(const std::vector<LevelView<T>>& levels, std::size_t l) {
  const LevelPlacement& at = levels[l].placement;
  const Level<T>& level = *levels[l].level;
  const Index3& lo = level.decomposition().box.lo;
  const Index3 n_local = level.populations().interior();
  std::vector<Cover> covers;
  for (const LevelView<T>& finer : levels) {
    const LevelPlacement& p = finer.placement;
    if (p.spacing >= at.spacing) continue;
    const Index3& n = finer.level->decomposition().global;
    Cover c;
    for (int a = 0; a < 3; ++a) {
      c.axis[a].resize(std::size_t(n_local[a]));
      for (int i = 0; i < n_local[a]; ++i) {
        const double position = at.origin[a] + at.spacing * (lo[a] + i);
        c.axis[a][std::size_t(i)] =
            position >= p.origin[a] && position <= p.origin[a] + p.spacing * (n[a] - 1);
      }
    }
    covers.push_back(std::move(c));
  }
  return covers;
}

// One row (f_i of node x at row[i][x]): per node its mass, sum f_i in the order i = 0 .. 14 in
// double, and |u|^2 with u of eq. (A.6), eight nodes at a time as vectors of doubles (float
// populations widened), then the last ones one by one; returns the row's mass (eight lanes
// summed at the end: a single chain of additions would wait out the adder's latency at every
// node). The check then reads these two short arrays (in L1) instead of fifteen streams.
template <class T>
double row_mass_and_speed(const T* const* row, int n, double* mass, double* u2) {
  typedef double V __attribute__((vector_size(8 * sizeof(double))));
  typedef T Vt __attribute__((vector_size(8 * sizeof(T))));
  V lanes{};
  int x = 0;
  for (; x + 8 <= n; x += 8) {
    V fi[d3q15::Q];
    for (int i = 0; i < d3q15::Q; ++i) {
      Vt v;
      __builtin_memcpy(&v, row[i] + x, sizeof v);
      fi[i] = __builtin_convertvector(v, V);
    }
    V m = fi[0];
    for (int i = 1; i < d3q15::Q; ++i) m += fi[i];
    const d3q15::Velocity<V> u = d3q15::velocity(fi);
    const V s = u.x * u.x + u.y * u.y + u.z * u.z;
    lanes += m;
    __builtin_memcpy(mass + x, &m, sizeof m);
    __builtin_memcpy(u2 + x, &s, sizeof s);
  }
  double total = 0;
  for (int l = 0; l < 8; ++l) total += lanes[l];
  for (; x < n; ++x) {
    double fi[d3q15::Q];
    for (int i = 0; i < d3q15::Q; ++i) fi[i] = double(row[i][x]);
    double m = fi[0];
    for (int i = 1; i < d3q15::Q; ++i) m += fi[i];
    const d3q15::Velocity<double> u = d3q15::velocity(fi);
    mass[x] = m;
    u2[x] = u.x * u.x + u.y * u.y + u.z * u.z;
    total += m;
  }
  return total;
}

}  // namespace

double FlowHealth::max_mach() const { return max_speed * std::sqrt(3.0); }  // c_s = 1/sqrt(3)

std::string to_string(const NodePlace& p) {
  return p.level + " level, node (" + std::to_string(p.node[0]) + ", " + std::to_string(p.node[1]) +
         ", " + std::to_string(p.node[2]) + ")";
}

template <class T>
FlowHealth flow_health(const std::vector<LevelView<T>>& levels, MPI_Comm comm) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  double mass = 0, speed2 = -1;
  int bad_level = -1, fast_level = 0;
  Index3 bad_node{0, 0, 0}, fast_node{0, 0, 0};
  for (std::size_t l = 0; l < levels.size(); ++l) {
    const Level<T>& level = *levels[l].level;
    const Index3& lo = level.decomposition().box.lo;
    const std::vector<Cover> covers = finer_levels_over(levels, l);
    // Row by row (x fastest, as for_each_node): f_i of node (x, y, z) at row_i[x].
    const Field<T>& f = level.populations();
    const Index3 n = f.interior();
    std::vector<const Cover*> over_row;  // the covers that hold the row's (y, z)
    std::vector<double> row_mass(std::size_t(std::max(n[0], 0))), row_u2(row_mass.size());
    for (int z = 0; z < n[2]; ++z)
      for (int y = 0; y < n[1]; ++y) {
        const T* row_i[d3q15::Q];
        for (int i = 0; i < d3q15::Q; ++i)
          row_i[i] = f.component(0) + level.slots().at[i] + f.index(0, y, z);
        mass += row_mass_and_speed(row_i, n[0], row_mass.data(), row_u2.data());
        over_row.clear();
        for (const Cover& c : covers)
          if (c.axis[1][std::size_t(y)] && c.axis[2][std::size_t(z)]) over_row.push_back(&c);
        for (int x = 0; x < n[0]; ++x) {
          const double node_mass = row_mass[std::size_t(x)];
          bool covered = false;
          for (const Cover* c : over_row) covered = covered || c->axis[0][std::size_t(x)];
          if (covered) continue;
          const double u2 = row_u2[std::size_t(x)];
          if (!std::isfinite(node_mass) || !std::isfinite(u2)) {
            if (bad_level < 0) {
              bad_level = int(l);
              bad_node = {lo[0] + x, lo[1] + y, lo[2] + z};
            }
          } else if (u2 > speed2) {
            speed2 = u2;
            fast_level = int(l);
            fast_node = {lo[0] + x, lo[1] + y, lo[2] + z};
          }
        }
      }
  }
  FlowHealth h;
  MPI_Allreduce(&mass, &h.mass, 1, MPI_DOUBLE, MPI_SUM, comm);
  const int mine = bad_level >= 0 ? rank : INT_MAX;
  int first_bad = INT_MAX;
  MPI_Allreduce(&mine, &first_bad, 1, MPI_INT, MPI_MIN, comm);
  h.finite = first_bad == INT_MAX && std::isfinite(h.mass);
  if (first_bad != INT_MAX)
    h.first_non_finite = share(levels, first_bad, bad_level, bad_node, comm);
  struct {
    double value;
    int rank;
  } local{speed2, rank}, fastest{0, 0};
  MPI_Allreduce(&local, &fastest, 1, MPI_DOUBLE_INT, MPI_MAXLOC, comm);
  h.max_speed = std::sqrt(std::max(fastest.value, 0.0));
  h.fastest = share(levels, fastest.rank, fast_level, fast_node, comm);
  return h;
}

template FlowHealth flow_health(const std::vector<LevelView<double>>&, MPI_Comm);
template FlowHealth flow_health(const std::vector<LevelView<float>>&, MPI_Comm);

}  // namespace winglbm
