#include "winglbm/io/field_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "winglbm/grid/large_array.hpp"
#include "winglbm/io/descriptions.hpp"
#include "winglbm/io/hdf5.hpp"

namespace winglbm {

namespace fs = std::filesystem;

namespace {

// XDMF orders CoRectMesh dimensions and origin/spacing slowest first: z, y, x.
std::string zyx(const Index3& n, int minus = 0) {
  return std::to_string(n[2] - minus) + " " + std::to_string(n[1] - minus) + " " +
         std::to_string(n[0] - minus);
}

void snapshot_grid(std::ostream& x, const XdmfSnapshot& s, const std::string& in) {
  const std::string& h5 = s.h5;
  x << in << "<Grid Name=\"step_" << s.step
    << "\" GridType=\"Collection\" CollectionType=\"Spatial\">\n"
    << in << " <Time Value=\"" << s.time << "\"/>\n";
  for (const XdmfLevel& l : s.levels) {
    const std::string dims = zyx(l.nodes);
    x << in << " <Grid Name=\"" << l.name << "\" GridType=\"Uniform\">\n"
      << in << "  <Time Value=\"" << s.time << "\"/>\n"
      << in << "  <Topology TopologyType=\"3DCoRectMesh\" Dimensions=\"" << dims << "\"/>\n"
      << in << "  <Geometry GeometryType=\"ORIGIN_DXDYDZ\">\n"
      << in << "   <DataItem Dimensions=\"3\" Format=\"XML\">" << l.origin[2] << " " << l.origin[1]
      << " " << l.origin[0] << "</DataItem>\n"
      << in << "   <DataItem Dimensions=\"3\" Format=\"XML\">" << l.spacing[2] << " "
      << l.spacing[1] << " " << l.spacing[0] << "</DataItem>\n"
      << in << "  </Geometry>\n"
      << in << "  <Attribute Name=\"u\" AttributeType=\"Vector\" Center=\"Node\">\n"
      << in << "   <DataItem Dimensions=\"" << dims << " 3\" NumberType=\"Float\" Precision=\"4\" "
      << "Format=\"HDF\">" << h5 << ":/" << l.name << "/u</DataItem>\n"
      << in << "  </Attribute>\n";
    for (const char* a : {"p", "Q"})
      x << in << "  <Attribute Name=\"" << a << "\" AttributeType=\"Scalar\" Center=\"Node\">\n"
        << in << "   <DataItem Dimensions=\"" << dims << "\" NumberType=\"Float\" Precision=\"4\" "
        << "Format=\"HDF\">" << h5 << ":/" << l.name << "/" << a << "</DataItem>\n"
        << in << "  </Attribute>\n";
    if (l.ghost)
      x << in << "  <Attribute Name=\"vtkGhostType\" AttributeType=\"Scalar\" Center=\"Cell\">\n"
        << in << "   <DataItem Dimensions=\"" << zyx(l.nodes, 1)
        << "\" NumberType=\"UChar\" Precision=\"1\" Format=\"HDF\">" << h5 << ":/" << l.name
        << "/vtkGhostType</DataItem>\n"
        << in << "  </Attribute>\n";
    x << in << " </Grid>\n";
  }
  if (s.points > 0) {
    const std::string n = std::to_string(s.points);
    x << in << " <Grid Name=\"points\" GridType=\"Uniform\">\n"
      << in << "  <Time Value=\"" << s.time << "\"/>\n";
    // One vertex cell per point, with its connectivity, so that every reader draws them.
    if (s.point_index)
      x << in << "  <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n
        << "\" NodesPerElement=\"1\">\n"
        << in << "   <DataItem Dimensions=\"" << n << "\" NumberType=\"Int\" Precision=\"4\" "
        << "Format=\"HDF\">" << h5 << ":/point</DataItem>\n"
        << in << "  </Topology>\n";
    else
      x << in << "  <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n << "\"/>\n";
    x << in << "  <Geometry GeometryType=\"XYZ\">\n"
      << in << "   <DataItem Dimensions=\"" << n << " 3\" NumberType=\"Float\" "
      << "Precision=\"8\" Format=\"HDF\">" << h5 << ":/points</DataItem>\n"
      << in << "  </Geometry>\n"
      << in << "  <Attribute Name=\"part\" AttributeType=\"Scalar\" Center=\"Node\">\n"
      << in << "   <DataItem Dimensions=\"" << n << "\" NumberType=\"Int\" Precision=\"4\" "
      << "Format=\"HDF\">" << h5 << ":/points_part</DataItem>\n"
      << in << "  </Attribute>\n"
      << in << " </Grid>\n";
  }
  x << in << "</Grid>\n";
}

const char* kHeader =
    "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
    "<Xdmf Version=\"3.0\" xmlns:xi=\"http://www.w3.org/2001/XInclude\">\n <Domain>\n";
const char* kFooter = " </Domain>\n</Xdmf>\n";

void write_atomically(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".tmp";
  std::ofstream(tmp) << text;
  fs::rename(tmp, path);
}

// 32 where a coarse cell [o + i s, o + (i + 1) s] lies inside the fine block on every axis.
bool inside(double lo, double hi, double block_lo, double block_hi) {
  const double eps = 1e-9;
  return lo >= block_lo - eps && hi <= block_hi + eps;
}

}  // namespace

std::string xdmf_text(const XdmfSnapshot& snapshot) {
  std::ostringstream x;
  x.precision(10);
  x << kHeader;
  snapshot_grid(x, snapshot, "  ");
  x << kFooter;
  return x.str();
}

std::string xdmf_temporal_text(const std::vector<XdmfSnapshot>& snapshots) {
  std::ostringstream x;
  x.precision(10);
  x << kHeader << "  <Grid Name=\"fields\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const XdmfSnapshot& s : snapshots) snapshot_grid(x, s, "   ");
  x << "  </Grid>\n" << kFooter;
  return x.str();
}

// Per axis, the coarse cells i (between nodes i and i + 1) within the fine block's span: a
// cell is under the block where it is on all three axes.
std::array<std::vector<bool>, 3> hidden_coarse_axes(const Index3& cn, const LevelPlacement& coarse,
                                                    const Index3& fn, const LevelPlacement& fine) {
  std::array<std::vector<bool>, 3> in;
  for (int a = 0; a < 3; ++a) {
    const double block_lo = fine.origin[a], block_hi = fine.origin[a] + (fn[a] - 1) * fine.spacing;
    for (int i = 0; i < std::max(cn[a] - 1, 0); ++i) {
      const double lo = coarse.origin[a] + i * coarse.spacing;
      in[a].push_back(inside(lo, lo + coarse.spacing, block_lo, block_hi));
    }
  }
  return in;
}

std::vector<std::uint8_t> hidden_coarse_cells(const Index3& cn, const LevelPlacement& coarse,
                                              const Index3& fn, const LevelPlacement& fine) {
  const Index3 cells{std::max(cn[0] - 1, 0), std::max(cn[1] - 1, 0), std::max(cn[2] - 1, 0)};
  std::vector<std::uint8_t> ghost(static_cast<std::size_t>(cells[0]) * cells[1] * cells[2], 0);
  const auto in = hidden_coarse_axes(cn, coarse, fn, fine);
  std::size_t k = 0;
  for (int z = 0; z < cells[2]; ++z)
    for (int y = 0; y < cells[1]; ++y)
      for (int x = 0; x < cells[0]; ++x, ++k)
        if (in[0][x] && in[1][y] && in[2][z]) ghost[k] = 32;
  return ghost;
}

template <class T>
void write_field_file(const std::string& path, MPI_Comm comm,
                      const std::vector<LevelView<T>>& levels, const FieldFileInfo& info) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  const bool writer = rank == 0;
  const bool ghost = levels.size() > 1;
  {
    h5::Handle file = h5::create_parallel(path, comm);
    h5::write_attribute(file, "step", info.step);
    h5::write_attribute(file, "t_over_T", info.t_over_T);
    h5::write_attribute(file, "U_ref", info.U_ref);
    h5::write_attribute(file, "L_cells", info.L_cells);
    for (const auto& [name, value] : info.text_attributes) h5::write_attribute(file, name, value);
    for (const auto& [name, value] : info.number_attributes)
      if (H5Aexists(file, name.c_str()) <= 0) h5::write_attribute(file, name, value);
    for (const LevelView<T>& l : levels) write_level_fields(file, l.name, *l.level, l.placement);
    if (ghost) {
      // The coarse cells that the fine block covers, hidden (VTK's ghost convention).
      const LevelView<T>& c = levels[0];
      const LevelView<T>& f = levels[1];
      const Decomposition& d = c.level->decomposition();
      const Index3 cn = d.global;
      const auto in =
          hidden_coarse_axes(cn, c.placement, f.level->decomposition().global, f.placement);
      h5::Handle group = h5::open_group(file, c.name);
      const char* axes[3] = {"xc", "yc", "zc"};
      for (int a = 0; a < 3; ++a) {
        std::vector<double> v(std::size_t(std::max(cn[a] - 1, 0)));
        for (std::size_t i = 0; i < v.size(); ++i)
          v[i] = c.placement.origin[a] + (i + 0.5) * c.placement.spacing;
        h5::write_array(group, axes[a], H5T_NATIVE_DOUBLE, {hsize_t(v.size())}, v, writer);
        h5::make_scale(group, axes[a]);
      }
      // Each rank writes the cells that start at its nodes: no rank holds the whole array.
      h5::NodeLayout cells{{std::max(cn[0] - 1, 0), std::max(cn[1] - 1, 0), std::max(cn[2] - 1, 0)},
                           d.box};
      for (int a = 0; a < 3; ++a) cells.box.hi[a] = std::min(cells.box.hi[a], cells.global[a]);
      const Index3 lo = cells.box.lo;
      const Index3 m = cells.box.empty() ? Index3{0, 0, 0} : cells.box.extent();
      const LargeArray<std::uint8_t> hidden =
          allocate_large<std::uint8_t>(std::size_t(m[0]) * m[1] * m[2]);
      std::size_t k = 0;
      for (int z = 0; z < m[2]; ++z)
        for (int y = 0; y < m[1]; ++y) {
          const bool yz = in[1][lo[1] + y] && in[2][lo[2] + z];
          for (int x = 0; x < m[0]; ++x, ++k) hidden[k] = yz && in[0][lo[0] + x] ? 32 : 0;
        }
      h5::write_nodes_buffer(group, "vtkGhostType", cells, hidden.get());
      h5::attach_scales(group, "vtkGhostType", {"zc", "yc", "xc"});
      for (const char* s : {"xc", "yc", "zc", "vtkGhostType"}) {
        const Description d = describe_field(s);
        h5::describe(group, s, d.units, d.long_name);
      }
    }
    // The points are known on every rank; rank 0 writes them (a collective dataset, one writer).
    const long long n = info.points.cols();
    if (n > 0) {
      // Eigen's 3 x N column-major storage is N x 3 row-major: x y z per point.
      h5::write_array(file, "points", H5T_NATIVE_DOUBLE, {hsize_t(n), 3},
                      std::vector<double>(info.points.data(), info.points.data() + 3 * n), writer);
      std::vector<double> part(info.points_part.begin(), info.points_part.end()), index(n);
      part.resize(std::size_t(n), 0);
      for (long long k = 0; k < n; ++k) index[k] = double(k);
      h5::write_array(file, "points_part", H5T_NATIVE_INT, {hsize_t(n)}, part, writer);
      h5::write_array(file, "point", H5T_NATIVE_INT, {hsize_t(n)}, index, writer);
      h5::write_array(file, "component", H5T_NATIVE_INT, {3}, {0, 1, 2}, writer);
      h5::make_scale(file, "point");
      h5::make_scale(file, "component");
      h5::attach_scales(file, "points", {"point", "component"});
      h5::attach_scales(file, "points_part", {"point"});
      for (const char* s : {"points", "points_part", "point", "component"}) {
        const Description d = describe_field(s);
        h5::describe(file, s, d.units, d.long_name);
      }
    }
  }
  if (rank == 0) {
    XdmfSnapshot s;
    s.h5 = path.substr(path.find_last_of('/') + 1);
    s.step = info.step;
    s.time = info.t_over_T;
    for (std::size_t k = 0; k < levels.size(); ++k) {
      const LevelView<T>& l = levels[k];
      const double h = l.placement.spacing;
      s.levels.push_back({l.name,
                          l.level->decomposition().global,
                          l.placement.origin,
                          {h, h, h},
                          ghost && k == 0});
    }
    s.points = info.points.cols();
    s.point_index = true;
    write_atomically(path.substr(0, path.size() - 3) + ".xmf", xdmf_text(s));
  }
}

std::optional<XdmfSnapshot> read_xdmf_snapshot(const std::string& path, const std::string& h5_ref) {
  hid_t id = -1;
  H5E_BEGIN_TRY { id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT); }
  H5E_END_TRY;
  if (id < 0) return std::nullopt;
  h5::Handle file(id, H5Fclose);
  try {
    XdmfSnapshot s;
    s.h5 = h5_ref;
    s.step = std::llround(h5::read_attribute_double(file, "step"));
    s.time = h5::read_attribute_double(file, "t_over_T");
    for (const char* name : {"coarse", "fine"}) {
      if (!h5::exists(file, name)) continue;
      h5::Handle group = h5::open_group(file, name);
      XdmfLevel l;
      l.name = name;
      const auto origin = h5::read_attribute_doubles(group, "origin");
      const auto spacing = h5::read_attribute_doubles(group, "spacing");
      if (origin.size() != 3 || spacing.size() != 3) return std::nullopt;
      std::copy(origin.begin(), origin.end(), l.origin.begin());
      std::copy(spacing.begin(), spacing.end(), l.spacing.begin());
      if (!h5::exists(group, "p")) return std::nullopt;
      h5::Handle p(H5Dopen2(group, "p", H5P_DEFAULT), H5Dclose);
      h5::Handle space(H5Dget_space(p), H5Sclose);
      hsize_t dims[3] = {0, 0, 0};
      if (H5Sget_simple_extent_ndims(space) != 3) return std::nullopt;
      H5Sget_simple_extent_dims(space, dims, nullptr);
      l.nodes = {int(dims[2]), int(dims[1]), int(dims[0])};
      l.ghost = h5::exists(group, "vtkGhostType");
      s.levels.push_back(l);
    }
    if (s.levels.empty()) return std::nullopt;
    if (h5::exists(file, "points")) {
      h5::Handle p(H5Dopen2(file, "points", H5P_DEFAULT), H5Dclose);
      h5::Handle space(H5Dget_space(p), H5Sclose);
      hsize_t dims[2] = {0, 0};
      H5Sget_simple_extent_dims(space, dims, nullptr);
      s.points = (long long)dims[0];
      s.point_index = h5::exists(file, "point");
    }
    return s;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

int write_temporal_xdmf(const std::string& run_dir, long long up_to_step) {
  std::vector<XdmfSnapshot> snapshots;
  const fs::path fields = fs::path(run_dir) / "fields";
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(fields, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("fields_", 0) != 0 || entry.path().extension() != ".h5") continue;
    std::optional<XdmfSnapshot> s = read_xdmf_snapshot(entry.path().string(), "fields/" + name);
    if (s && s->step <= up_to_step) snapshots.push_back(*s);
  }
  std::sort(snapshots.begin(), snapshots.end(),
            [](const XdmfSnapshot& a, const XdmfSnapshot& b) { return a.step < b.step; });
  if (!snapshots.empty() || fs::exists(fs::path(run_dir) / "fields.xmf"))
    write_atomically(fs::path(run_dir) / "fields.xmf", xdmf_temporal_text(snapshots));
  return int(snapshots.size());
}

template void write_field_file(const std::string&, MPI_Comm, const std::vector<LevelView<double>>&,
                               const FieldFileInfo&);
template void write_field_file(const std::string&, MPI_Comm, const std::vector<LevelView<float>>&,
                               const FieldFileInfo&);

}  // namespace winglbm
