// fields/fields_<step>.h5 and its XDMF companion (DESIGN.md section 5): the flow on every
// level, written collectively, and the Lagrangian points, so that ParaView opens the levels
// and the wings together and Python reads them with h5py.
#pragma once

#include <mpi.h>

#include <Eigen/Core>
#include <string>
#include <vector>

#include "winglbm/io/level_io.hpp"

namespace winglbm {

template <class T>
struct LevelView {
  std::string name;  // "coarse", "fine"
  const Level<T>* level;
  LevelPlacement placement;
};

struct FieldFileInfo {
  long long step = 0;
  double t_over_T = 0;
  double U_ref = 0;
  double L_cells = 0;
  Eigen::Matrix3Xd points;       // domain positions in fine cells (may be empty)
  std::vector<int> points_part;  // 0, 1 wings, 2 rod, 3 sphere
};

// Writes `path` (collective) and, from rank 0, `path` with .h5 replaced by .xmf.
template <class T>
void write_field_file(const std::string& path, MPI_Comm comm,
                      const std::vector<LevelView<T>>& levels, const FieldFileInfo& info);

// The XDMF text for a field file (a temporal-less collection: one uniform grid per level on
// 3DCORECTMesh, u as a vector, p and Q as scalars, and the points as a polyvertex grid).
struct XdmfLevel {
  std::string name;
  Index3 nodes;
  std::array<double, 3> origin, spacing;
};
std::string xdmf_text(const std::string& h5_name, const std::vector<XdmfLevel>& levels,
                      long long points, double time);

}  // namespace winglbm
