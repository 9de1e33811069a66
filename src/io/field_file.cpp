#include "winglbm/io/field_file.hpp"

#include <fstream>
#include <sstream>

#include "winglbm/io/hdf5.hpp"

namespace winglbm {

std::string xdmf_text(const std::string& h5, const std::vector<XdmfLevel>& levels, long long points,
                      double time) {
  std::ostringstream x;
  x.precision(10);
  x << "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
    << "<Xdmf Version=\"3.0\">\n <Domain>\n"
    << "  <Grid Name=\"winglbm\" GridType=\"Collection\" CollectionType=\"Spatial\">\n"
    << "   <Time Value=\"" << time << "\"/>\n";
  for (const XdmfLevel& l : levels) {
    // XDMF orders CoRectMesh dimensions and origin/spacing slowest first: z, y, x.
    const std::string dims = std::to_string(l.nodes[2]) + " " + std::to_string(l.nodes[1]) + " " +
                             std::to_string(l.nodes[0]);
    x << "   <Grid Name=\"" << l.name << "\" GridType=\"Uniform\">\n"
      << "    <Topology TopologyType=\"3DCoRectMesh\" Dimensions=\"" << dims << "\"/>\n"
      << "    <Geometry GeometryType=\"ORIGIN_DXDYDZ\">\n"
      << "     <DataItem Dimensions=\"3\" Format=\"XML\">" << l.origin[2] << " " << l.origin[1]
      << " " << l.origin[0] << "</DataItem>\n"
      << "     <DataItem Dimensions=\"3\" Format=\"XML\">" << l.spacing[2] << " " << l.spacing[1]
      << " " << l.spacing[0] << "</DataItem>\n"
      << "    </Geometry>\n"
      << "    <Attribute Name=\"u\" AttributeType=\"Vector\" Center=\"Node\">\n"
      << "     <DataItem Dimensions=\"" << dims << " 3\" NumberType=\"Float\" Precision=\"4\" "
      << "Format=\"HDF\">" << h5 << ":/" << l.name << "/u</DataItem>\n    </Attribute>\n";
    for (const char* s : {"p", "Q"})
      x << "    <Attribute Name=\"" << s << "\" AttributeType=\"Scalar\" Center=\"Node\">\n"
        << "     <DataItem Dimensions=\"" << dims << "\" NumberType=\"Float\" Precision=\"4\" "
        << "Format=\"HDF\">" << h5 << ":/" << l.name << "/" << s
        << "</DataItem>\n    </Attribute>\n";
    x << "   </Grid>\n";
  }
  if (points > 0)
    x << "   <Grid Name=\"points\" GridType=\"Uniform\">\n"
      << "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << points << "\"/>\n"
      << "    <Geometry GeometryType=\"XYZ\">\n"
      << "     <DataItem Dimensions=\"" << points << " 3\" NumberType=\"Float\" "
      << "Precision=\"8\" Format=\"HDF\">" << h5 << ":/points</DataItem>\n"
      << "    </Geometry>\n   </Grid>\n";
  x << "  </Grid>\n </Domain>\n</Xdmf>\n";
  return x.str();
}

template <class T>
void write_field_file(const std::string& path, MPI_Comm comm,
                      const std::vector<LevelView<T>>& levels, const FieldFileInfo& info) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  {
    h5::Handle file = h5::create_parallel(path, comm);
    h5::write_attribute(file, "step", double(info.step));
    h5::write_attribute(file, "t_over_T", info.t_over_T);
    h5::write_attribute(file, "U_ref", info.U_ref);
    h5::write_attribute(file, "L_cells", info.L_cells);
    for (const LevelView<T>& l : levels) write_level_fields(file, l.name, *l.level, l.placement);
    // The points are known on every rank; rank 0 writes them (a collective dataset, one writer).
    const long long n = info.points.cols();
    if (n > 0) {
      std::vector<hsize_t> dims{hsize_t(n), 3};
      h5::Handle space(H5Screate_simple(2, dims.data(), nullptr), H5Sclose);
      h5::Handle set(H5Dcreate2(file, "points", H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT,
                                H5P_DEFAULT),
                     H5Dclose);
      std::vector<int> part = info.points_part;
      part.resize(std::size_t(n), 0);
      std::vector<hsize_t> pdims{hsize_t(n)};
      h5::Handle pspace(H5Screate_simple(1, pdims.data(), nullptr), H5Sclose);
      h5::Handle pset(H5Dcreate2(file, "points_part", H5T_NATIVE_INT, pspace, H5P_DEFAULT,
                                 H5P_DEFAULT, H5P_DEFAULT),
                      H5Dclose);
      if (rank != 0) {
        H5Sselect_none(space);
        H5Sselect_none(pspace);
      }
      h5::Handle mem(H5Screate_simple(2, dims.data(), nullptr), H5Sclose);
      h5::Handle pmem(H5Screate_simple(1, pdims.data(), nullptr), H5Sclose);
      if (rank != 0) {
        H5Sselect_none(mem);
        H5Sselect_none(pmem);
      }
      // Eigen's 3 x N column-major storage is N x 3 row-major: x y z per point.
      H5Dwrite(set, H5T_NATIVE_DOUBLE, mem, space, H5P_DEFAULT, info.points.data());
      H5Dwrite(pset, H5T_NATIVE_INT, pmem, pspace, H5P_DEFAULT, part.data());
    }
  }
  if (rank == 0) {
    std::vector<XdmfLevel> xl;
    for (const LevelView<T>& l : levels)
      xl.push_back({l.name,
                    l.level->decomposition().global,
                    l.placement.origin,
                    {l.placement.spacing, l.placement.spacing, l.placement.spacing}});
    std::string h5_name = path.substr(path.find_last_of('/') + 1);
    std::string xmf = path.substr(0, path.size() - 3) + ".xmf";
    std::ofstream(xmf) << xdmf_text(h5_name, xl, info.points.cols(), info.t_over_T);
  }
}

template void write_field_file(const std::string&, MPI_Comm, const std::vector<LevelView<double>>&,
                               const FieldFileInfo&);
template void write_field_file(const std::string&, MPI_Comm, const std::vector<LevelView<float>>&,
                               const FieldFileInfo&);

}  // namespace winglbm
