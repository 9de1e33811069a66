#include "winglbm/app/health.hpp"

#include <algorithm>
#include <climits>
#include <cmath>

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

// Which of this rank's nodes of level `l` lie within a finer level's nodes, per axis, one set
// per finer level: a node is covered when it is inside that level on every axis.
template <class T>
std::vector<AxisCover> finer_levels_over(const std::vector<LevelView<T>>& levels, std::size_t l) {
  const LevelPlacement& at = levels[l].placement;
  const Level<T>& level = *levels[l].level;
  const Index3& lo = level.decomposition().box.lo;
  const Index3 n_local = level.populations().interior();
  std::vector<AxisCover> covers;
  for (const LevelView<T>& finer : levels) {
    const LevelPlacement& p = finer.placement;
    if (p.spacing >= at.spacing) continue;
    const Index3& n = finer.level->decomposition().global;
    AxisCover c;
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
std::vector<std::vector<AxisCover>> health_covers(const std::vector<LevelView<T>>& levels) {
  std::vector<std::vector<AxisCover>> covers;
  for (std::size_t l = 0; l < levels.size(); ++l) covers.push_back(finer_levels_over(levels, l));
  return covers;
}

template <class T>
FlowHealth flow_health(const std::vector<LevelView<T>>& levels, MPI_Comm comm) {
  std::vector<std::vector<AxisCover>> covers = health_covers(levels);
  std::vector<RowHealth::Summary> mine;
  for (std::size_t l = 0; l < levels.size(); ++l) {
    const Level<T>& level = *levels[l].level;
    RowHealth rows;
    rows.start(level.populations().interior(), std::move(covers[l]));
    rows.measure_all(level.populations(), level.slots());
    mine.push_back(rows.summary());
  }
  return agreed_health(levels, mine, comm);
}

template <class T>
FlowHealth agreed_health(const std::vector<LevelView<T>>& levels,
                         const std::vector<RowHealth::Summary>& mine, MPI_Comm comm) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  // This rank's answer: levels in order, the first fault and the first fastest node kept.
  double mass = 0, speed2 = -1;
  int bad_level = -1, fast_level = 0;
  Index3 bad_node{0, 0, 0}, fast_node{0, 0, 0};
  for (std::size_t l = 0; l < levels.size(); ++l) {
    const RowHealth::Summary& s = mine.at(l);
    const Index3& lo = levels[l].level->decomposition().box.lo;
    mass += s.mass;
    if (bad_level < 0 && s.non_finite) {
      bad_level = int(l);
      for (int a = 0; a < 3; ++a) bad_node[a] = lo[a] + s.first_non_finite[a];
    }
    if (s.speed2 > speed2) {
      speed2 = s.speed2;
      fast_level = int(l);
      for (int a = 0; a < 3; ++a) fast_node[a] = lo[a] + s.fastest[a];
    }
  }
  FlowHealth h;
  MPI_Allreduce(&mass, &h.mass, 1, MPI_DOUBLE, MPI_SUM, comm);
  const int bad = bad_level >= 0 ? rank : INT_MAX;
  int first_bad = INT_MAX;
  MPI_Allreduce(&bad, &first_bad, 1, MPI_INT, MPI_MIN, comm);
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

template std::vector<std::vector<AxisCover>> health_covers(const std::vector<LevelView<double>>&);
template std::vector<std::vector<AxisCover>> health_covers(const std::vector<LevelView<float>>&);
template FlowHealth flow_health(const std::vector<LevelView<double>>&, MPI_Comm);
template FlowHealth flow_health(const std::vector<LevelView<float>>&, MPI_Comm);
template FlowHealth agreed_health(const std::vector<LevelView<double>>&,
                                  const std::vector<RowHealth::Summary>&, MPI_Comm);
template FlowHealth agreed_health(const std::vector<LevelView<float>>&,
                                  const std::vector<RowHealth::Summary>&, MPI_Comm);

}  // namespace winglbm
