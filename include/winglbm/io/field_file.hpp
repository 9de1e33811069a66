// fields/fields_<step>.h5 and its XDMF companions (DESIGN.md section 5): the flow on every
// level, written collectively, and the Lagrangian points, so that ParaView opens the levels
// and the wings together, and h5py and xarray read them with their units and coordinates.
#pragma once

#include <mpi.h>

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <optional>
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
  // Root attributes naming the run (case, model, config, code_version, ...).
  std::map<std::string, std::string> text_attributes;
  std::map<std::string, double> number_attributes;  // Re, alpha_deg, tau_fine, ...
};

// Writes `path` (collective) and, from rank 0, `path` with .h5 replaced by .xmf. The first
// level is the coarse one: its cells under the next level's block are flagged hidden.
template <class T>
void write_field_file(const std::string& path, MPI_Comm comm,
                      const std::vector<LevelView<T>>& levels, const FieldFileInfo& info);

// What the XDMF of a field file states about it.
struct XdmfLevel {
  std::string name;
  Index3 nodes;
  std::array<double, 3> origin, spacing;
  bool ghost = false;  // has the cell attribute vtkGhostType
};
struct XdmfSnapshot {
  std::string h5;  // the field file as the XDMF refers to it (relative to the .xmf)
  long long step = 0;
  double time = 0;  // t/T
  std::vector<XdmfLevel> levels;
  long long points = 0;
  bool point_index = false;  // has the dataset `point` (the polyvertex connectivity)
};

// One field file alone: a spatial collection of a uniform grid per level (3DCoRectMesh, u a
// vector, p and Q scalars, vtkGhostType on the coarse cells) and the points as a polyvertex.
std::string xdmf_text(const XdmfSnapshot& snapshot);
// A run's snapshots as one temporal collection of such spatial collections.
std::string xdmf_temporal_text(const std::vector<XdmfSnapshot>& snapshots);

// Reads what the XDMF needs from a field file (serial HDF5; any rank); nothing when the file
// is not a complete field file.
std::optional<XdmfSnapshot> read_xdmf_snapshot(const std::string& path, const std::string& h5_ref);

// Rebuilds run_dir/fields.xmf (through a temporary file and a rename) from the field files in
// run_dir/fields with a step at most `up_to_step`, in step order. Returns how many it lists.
int write_temporal_xdmf(const std::string& run_dir, long long up_to_step);

// Per coarse cell (C order, (nz-1, ny-1, nx-1)): 32 (VTK's hidden cell) where the cell lies
// inside the fine block, 0 elsewhere. Node counts and placements in x, y, z order.
std::vector<std::uint8_t> hidden_coarse_cells(const Index3& coarse_nodes,
                                              const LevelPlacement& coarse,
                                              const Index3& fine_nodes, const LevelPlacement& fine);

}  // namespace winglbm
