#include "winglbm/parallel/decomposition.hpp"

#include <limits>
#include <sstream>

#include "winglbm/common/error.hpp"

namespace winglbm {

namespace {

std::string str(const Index3& v) {
  std::ostringstream s;
  s << "[" << v[0] << ", " << v[1] << ", " << v[2] << "]";
  return s.str();
}

bool fits(const Index3& dims, const Index3& global, int min_nodes) {
  for (int a = 0; a < 3; ++a)
    if (global[a] / dims[a] < min_nodes) return false;
  return true;
}

}  // namespace

Index3 choose_rank_grid(int nranks, const Index3& global, const Index3& requested, int min_nodes) {
  for (int a = 0; a < 3; ++a) {
    if (requested[a] < 0)
      throw ConfigError("parallel.ranks = " + str(requested) +
                        ": components must be >= 0 (0 = automatic)");
  }
  Index3 best{0, 0, 0};
  double best_surface = std::numeric_limits<double>::max();
  for (int px = 1; px <= nranks; ++px) {
    if (nranks % px || (requested[0] > 0 && px != requested[0])) continue;
    for (int py = 1; py <= nranks / px; ++py) {
      if ((nranks / px) % py || (requested[1] > 0 && py != requested[1])) continue;
      const int pz = nranks / px / py;
      if (requested[2] > 0 && pz != requested[2]) continue;
      const Index3 d{px, py, pz};
      if (!fits(d, global, min_nodes)) continue;
      const double bx = double(global[0]) / px, by = double(global[1]) / py,
                   bz = double(global[2]) / pz;
      const double surface = bx * by + by * bz + bx * bz;
      if (surface < best_surface - 1e-9) {
        best_surface = surface;
        best = d;
      }
    }
  }
  if (best[0] == 0) {
    std::ostringstream msg;
    msg << "parallel.ranks = " << str(requested) << ": no rank grid of " << nranks
        << " ranks fits the level of " << str(global) << " nodes";
    const bool all_given = requested[0] > 0 && requested[1] > 0 && requested[2] > 0;
    if (all_given && requested[0] * requested[1] * requested[2] != nranks)
      msg << " (the product " << requested[0] * requested[1] * requested[2]
          << " must equal the number of MPI ranks, " << nranks << ")";
    else
      msg << " with at least " << min_nodes << " nodes per rank along every axis";
    msg << "; use 0 for automatic components";
    throw ConfigError(msg.str());
  }
  return best;
}

Decomposition::Decomposition(MPI_Comm parent, const Index3& global_nodes,
                             const std::array<bool, 3>& periodic_axes, const Index3& rank_grid)
    : dims(rank_grid), global(global_nodes), periodic(periodic_axes) {
  int periods[3] = {periodic[0], periodic[1], periodic[2]};
  // MPI's Cartesian order is row-major (last index fastest); we keep x as the first index.
  MPI_Cart_create(parent, 3, dims.data(), periods, /*reorder=*/0, &comm);
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  MPI_Cart_coords(comm, rank, 3, coords.data());
  box = box_of(global, dims, coords);
  rank_of_coords_.resize(std::size_t(dims[0]) * dims[1] * dims[2]);
  for (int cz = 0; cz < dims[2]; ++cz)
    for (int cy = 0; cy < dims[1]; ++cy)
      for (int cx = 0; cx < dims[0]; ++cx) {
        int c[3] = {cx, cy, cz};
        MPI_Cart_rank(comm, c, &rank_of_coords_[(std::size_t(cz) * dims[1] + cy) * dims[0] + cx]);
      }
  // The rank beyond each face, edge and corner: none beyond a wall (MPI_PROC_NULL).
  neighbour.fill(MPI_PROC_NULL);
  for_each_neighbour(coords, dims, periodic, [&](const Index3& c, int dx, int dy, int dz) {
    MPI_Cart_rank(comm, c.data(), &neighbour[direction_index(dx, dy, dz)]);
  });
}

Decomposition::~Decomposition() {
  if (comm != MPI_COMM_NULL) MPI_Comm_free(&comm);
}

int Decomposition::owner_of(const Index3& node) const {
  Index3 c;
  for (int a = 0; a < 3; ++a) c[a] = split_part(global[a], dims[a], node[a]);
  return rank_of_coords_[(std::size_t(c[2]) * dims[1] + c[1]) * dims[0] + c[0]];
}

}  // namespace winglbm
