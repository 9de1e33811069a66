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
    for (int z = 0; z < n[2]; ++z)
      for (int y = 0; y < n[1]; ++y) {
        const T* row_i[d3q15::Q];
        for (int i = 0; i < d3q15::Q; ++i)
          row_i[i] = f.component(0) + level.slots().at[i] + f.index(0, y, z);
        over_row.clear();
        for (const Cover& c : covers)
          if (c.axis[1][std::size_t(y)] && c.axis[2][std::size_t(z)]) over_row.push_back(&c);
        for (int x = 0; x < n[0]; ++x) {
          T fi[d3q15::Q];
          double node_mass = 0;
          for (int i = 0; i < d3q15::Q; ++i) node_mass += fi[i] = row_i[i][x];
          mass += node_mass;
          bool covered = false;
          for (const Cover* c : over_row) covered = covered || c->axis[0][std::size_t(x)];
          if (covered) continue;
          const d3q15::Moments m = d3q15::moments(fi);
          const double u2 = m.ux * m.ux + m.uy * m.uy + m.uz * m.uz;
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
