// Field files as a user opens them: the datasets the .xmf names exist with the shapes it
// states, the points are where the solver had them, and the file is readable without MPI.
// (The XML itself is parsed by tests/io/check_xmf.py, run by ctest with Debian's Python.)
#include <gtest/gtest.h>
#include <hdf5.h>
#include <mpi.h>

#include <filesystem>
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

// The coarse cells under the fine block, and only those, are VTK's hidden cells (32).
TEST(FieldFile, CoarseCellsUnderTheFineBlockAreHidden) {
  const Index3 coarse{8, 6, 5};
  const Index3 fine{5, 3, 5};  // spans x 4..8, y 2..4, z 2..6 in fine cells
  const auto g = hidden_coarse_cells(coarse, LevelPlacement{{0, 0, 0}, 2.0}, fine,
                                     LevelPlacement{{4, 2, 2}, 1.0});
  ASSERT_EQ(g.size(), std::size_t(7 * 5 * 4));
  std::size_t k = 0, hidden = 0;
  for (int z = 0; z < 4; ++z)
    for (int y = 0; y < 5; ++y)
      for (int x = 0; x < 7; ++x, ++k) {
        const bool under = (x == 2 || x == 3) && y == 1 && (z == 1 || z == 2);
        EXPECT_EQ(g[k], under ? 32 : 0) << x << " " << y << " " << z;
        hidden += g[k] != 0;
      }
  EXPECT_EQ(hidden, 4u);
}

// With two levels each rank writes the vtkGhostType of the coarse cells at its own nodes: the
// dataset read back on rank 0 is hidden_coarse_cells of the whole level (the test above), on 1
// and 2 ranks alike.
TEST(FieldFile, EveryRankWritesItsPartOfTheHiddenCells) {
  int size = 1, rank = 0;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  LevelSpec cs, fs;
  cs.nodes = {10, 9, 12};
  fs.nodes = {7, 5, 9};
  cs.tau = fs.tau = 0.6;
  cs.rank_grid = choose_rank_grid(size, cs.nodes, {0, 0, 0});
  fs.rank_grid = choose_rank_grid(size, fs.nodes, {0, 0, 0});
  Level<double> coarse(MPI_COMM_WORLD, cs), fine(MPI_COMM_WORLD, fs);
  const LevelPlacement cp{{0, 0, 0}, 2.0}, fp{{4, 6, 2}, 1.0};
  FieldFileInfo info;
  const std::string path = "field_file_ghost_np" + std::to_string(size) + ".h5";
  write_field_file<double>(path, MPI_COMM_WORLD, {{"coarse", &coarse, cp}, {"fine", &fine, fp}},
                           info);
  MPI_Barrier(MPI_COMM_WORLD);
  if (rank != 0) return;
  const auto want = hidden_coarse_cells(cs.nodes, cp, fs.nodes, fp);
  std::size_t hidden = 0;
  for (auto g : want) hidden += g != 0;
  EXPECT_EQ(hidden, std::size_t(3 * 2 * 4));  // x 4..10, y 6..10, z 2..10 in fine cells
  std::vector<std::uint8_t> got(want.size(), 99);
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  const hid_t d = H5Dopen2(file, "coarse/vtkGhostType", H5P_DEFAULT);
  ASSERT_GE(d, 0);
  const hid_t space = H5Dget_space(d);
  hsize_t shape[3];
  ASSERT_EQ(H5Sget_simple_extent_dims(space, shape, nullptr), 3);
  EXPECT_EQ(shape[0], 11u);
  EXPECT_EQ(shape[1], 8u);
  EXPECT_EQ(shape[2], 9u);
  H5Dread(d, H5T_NATIVE_UINT8, H5S_ALL, H5S_ALL, H5P_DEFAULT, got.data());
  H5Sclose(space);
  H5Dclose(d);
  H5Fclose(file);
  EXPECT_EQ(got, want);
}

// fields.xmf lists the complete field files of a run folder up to a step, in step order, and
// leaves out those after it (a crashed run's, before a restart rewrites them) and broken ones.
TEST(FieldFile, TemporalXdmfIsRebuiltFromTheFilesPresent) {
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  LevelSpec spec;
  spec.nodes = {6, 5, 4};
  spec.periodic = {true, false, false};
  spec.tau = 0.6;
  spec.rank_grid = choose_rank_grid(size, spec.nodes, {0, 0, 0});
  Level<double> level(MPI_COMM_WORLD, spec);
  level.set_equilibrium([](int, int, int) { return d3q15::Moments{1.0 / 3, 0, 0, 0}; });
  const std::string dir = "temporal_np" + std::to_string(size);
  if (rank == 0) {
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir + "/fields");
  }
  MPI_Barrier(MPI_COMM_WORLD);
  for (long long step : {300, 100, 200}) {
    FieldFileInfo info;
    info.step = step;
    info.t_over_T = step / 100.0;
    write_field_file<double>(dir + "/fields/fields_" + std::to_string(step) + ".h5", MPI_COMM_WORLD,
                             {{"coarse", &level, LevelPlacement{}}}, info);
  }
  if (rank != 0) return;
  std::ofstream(dir + "/fields/fields_150.h5") << "a crash while writing";
  EXPECT_EQ(write_temporal_xdmf(dir, 250), 2);
  std::ifstream in(dir + "/fields.xmf");
  std::stringstream text;
  text << in.rdbuf();
  const std::string xmf = text.str();
  const auto at100 = xmf.find("fields/fields_100.h5"), at200 = xmf.find("fields/fields_200.h5");
  EXPECT_NE(at100, std::string::npos);
  EXPECT_NE(at200, std::string::npos);
  EXPECT_LT(at100, at200);
  EXPECT_EQ(xmf.find("fields_300"), std::string::npos);
  EXPECT_EQ(xmf.find("fields_150"), std::string::npos);
  EXPECT_NE(xmf.find("CollectionType=\"Temporal\""), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir + "/fields.xmf.tmp"));
}
