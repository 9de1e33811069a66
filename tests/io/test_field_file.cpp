// Field files as a user opens them: the datasets the .xmf names exist with the shapes it
// states, the points are where the solver had them, and the file is readable without MPI.
// (The XML itself is parsed by tests/io/check_xmf.py, run by ctest with Debian's Python.)
#include <gtest/gtest.h>
#include <hdf5.h>
#include <mpi.h>

#include <fstream>
#include <regex>
#include <sstream>

#include "winglbm/io/field_file.hpp"
#include "winglbm/io/hdf5.hpp"

using namespace winglbm;

TEST(FieldFile, XdmfNamesTheDatasetsOfTheFile) {
  int size = 1, rank = 0;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  LevelSpec spec;
  spec.nodes = {12, 10, 8};
  spec.periodic = {true, false, false};
  spec.tau = 0.6;
  spec.rank_grid = choose_rank_grid(size, spec.nodes, {0, 0, 0});
  Level<double> level(MPI_COMM_WORLD, spec);
  level.set_equilibrium([](int x, int, int) { return d3q15::Moments{1.0 / 3, 0.01 * x, 0, 0}; });
  FieldFileInfo info;
  info.step = 40;
  info.t_over_T = 0.5;
  info.U_ref = 0.05;
  info.L_cells = 4;
  info.points = Eigen::Matrix3Xd::Random(3, 7);
  info.points_part = {0, 0, 0, 1, 1, 1, 2};
  const std::string path = "field_file_np" + std::to_string(size) + ".h5";
  write_field_file<double>(path, MPI_COMM_WORLD,
                           {{"coarse", &level, LevelPlacement{{1, 2, 3}, 2.0}}}, info);
  MPI_Barrier(MPI_COMM_WORLD);
  if (rank != 0) return;

  std::ifstream in(path.substr(0, path.size() - 3) + ".xmf");
  std::stringstream text;
  text << in.rdbuf();
  const std::string xmf = text.str();
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  // Every HDF reference of the XDMF names a dataset of the file with the stated dimensions.
  const std::regex item("Dimensions=\"([0-9 ]+)\"[^>]*Format=\"HDF\">([^:<]+):(/[^<]+)<");
  int found = 0;
  for (auto it = std::sregex_iterator(xmf.begin(), xmf.end(), item); it != std::sregex_iterator();
       ++it) {
    const std::string dims = (*it)[1], file_name = (*it)[2], dataset = (*it)[3];
    EXPECT_EQ(file_name, path);
    const hid_t d = H5Dopen2(file, dataset.c_str(), H5P_DEFAULT);
    ASSERT_GE(d, 0) << dataset;
    const hid_t space = H5Dget_space(d);
    hsize_t shape[4];
    const int rankd = H5Sget_simple_extent_dims(space, shape, nullptr);
    std::string got;
    for (int k = 0; k < rankd; ++k) got += (k ? " " : "") + std::to_string(shape[k]);
    EXPECT_EQ(got, dims) << dataset;
    H5Sclose(space);
    H5Dclose(d);
    ++found;
  }
  EXPECT_EQ(found, 6);  // u, p, Q, and the points: connectivity, positions, part
  // The points come back as written, x y z per row.
  std::vector<double> pts(21);
  const hid_t d = H5Dopen2(file, "points", H5P_DEFAULT);
  H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, pts.data());
  H5Dclose(d);
  for (int k = 0; k < 7; ++k)
    for (int a = 0; a < 3; ++a) EXPECT_EQ(pts[3 * k + a], info.points(a, k));
  EXPECT_EQ(h5::read_attribute_double(file, "step"), 40.0);
  H5Fclose(file);
}
