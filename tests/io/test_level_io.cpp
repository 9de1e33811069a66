// Field and checkpoint files of one level: a file written on one rank count is read back on
// another, and the values are those the solver held (populations bitwise; fields to float
// precision, they are stored as float32). The reference is the solver state gathered to rank 0.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <mpi.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "support/gather.hpp"
#include "support/mpi_world.hpp"
#include "winglbm/io/hdf5.hpp"
#include "winglbm/io/level_io.hpp"

using namespace winglbm;

namespace {

using winglbm::test::world_rank;

LevelSpec walled(MPI_Comm comm) {
  LevelSpec spec;
  spec.nodes = {10, 9, 11};
  spec.periodic = {true, false, false};
  spec.tau = 0.55;
  int size = 1;
  MPI_Comm_size(comm, &size);
  spec.rank_grid = choose_rank_grid(size, spec.nodes, {0, 0, 0});
  return spec;
}

void start(Level<double>& level, int steps) {
  level.set_equilibrium([](int x, int y, int z) {
    return d3q15::Moments{1.0 / 3 + 1e-4 * z, 0.02 * std::sin(0.6 * x) * std::sin(0.3 * y),
                          0.01 * std::cos(0.6 * x) * std::sin(0.3 * z), 0.0};
  });
  for (int s = 0; s < steps; ++s) level.step();
}

// The same name on every rank (collective opens), distinct between the rank counts that
// ctest may run at the same time in this directory.
std::string temp_name(const std::string& stem) {
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  return "level_io_" + stem + "_np" + std::to_string(size) + ".h5";
}

}  // namespace

TEST(LevelIO, PopulationsWrittenOnAllRanksReadOnOne) {
  const std::string path = temp_name("w2s");
  Level<double> world(MPI_COMM_WORLD, walled(MPI_COMM_WORLD));
  start(world, 7);
  {
    h5::Handle file = h5::create_parallel(path, MPI_COMM_WORLD);
    write_level_populations(file, "coarse", world);
  }
  const auto expected = test::gather_state(world);
  MPI_Barrier(MPI_COMM_WORLD);
  if (world_rank() == 0) {
    Level<double> one(MPI_COMM_SELF, walled(MPI_COMM_SELF));
    {
      h5::Handle file = h5::open_parallel(path, MPI_COMM_SELF);
      read_level_populations(file, "coarse", one);
    }
    const auto got = test::gather_state(one);
    for (std::size_t g = 0; g < expected.ux.size(); ++g) {
      ASSERT_EQ(got.ux[g], expected.ux[g]);
      ASSERT_EQ(got.p[g], expected.p[g]);
    }
    std::remove(path.c_str());
  }
}

TEST(LevelIO, PopulationsWrittenOnOneRankReadOnAll) {
  const std::string path = temp_name("s2w");
  std::vector<double> reference;
  if (world_rank() == 0) {
    Level<double> one(MPI_COMM_SELF, walled(MPI_COMM_SELF));
    start(one, 5);
    h5::Handle file = h5::create_parallel(path, MPI_COMM_SELF);
    write_level_populations(file, "fine", one);
    const auto s = test::gather_state(one);
    reference = s.uz;
  }
  MPI_Barrier(MPI_COMM_WORLD);
  Level<double> world(MPI_COMM_WORLD, walled(MPI_COMM_WORLD));
  {
    h5::Handle file = h5::open_parallel(path, MPI_COMM_WORLD);
    read_level_populations(file, "fine", world);
  }
  const auto got = test::gather_state(world);
  if (world_rank() == 0) {
    for (std::size_t g = 0; g < reference.size(); ++g) ASSERT_EQ(got.uz[g], reference[g]);
    std::remove(path.c_str());
  }
}

TEST(LevelIO, FieldsHoldTheSolverValues) {
  const std::string path = temp_name("fields");
  Level<double> world(MPI_COMM_WORLD, walled(MPI_COMM_WORLD));
  start(world, 3);
  {
    h5::Handle file = h5::create_parallel(path, MPI_COMM_WORLD);
    write_level_fields(file, "coarse", world, LevelPlacement{{0, 0, 0}, 2.0});
  }
  const auto expected = test::gather_state(world);
  MPI_Barrier(MPI_COMM_WORLD);
  if (world_rank() != 0) return;
  // Read back with the plain serial API, as a post-processing tool would.
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  const Index3 n = expected.nodes;
  const std::size_t count = std::size_t(n[0]) * n[1] * n[2];
  std::vector<float> u(count * 3), p(count);
  const hid_t du = H5Dopen2(file, "coarse/u", H5P_DEFAULT);
  ASSERT_GE(du, 0);
  H5Dread(du, H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, u.data());
  const hid_t dp = H5Dopen2(file, "coarse/p", H5P_DEFAULT);
  H5Dread(dp, H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, p.data());
  for (std::size_t g = 0; g < expected.ux.size(); ++g) {
    EXPECT_NEAR(u[3 * g + 0], expected.ux[g], 1e-8);
    EXPECT_NEAR(u[3 * g + 1], expected.uy[g], 1e-8);
    EXPECT_NEAR(u[3 * g + 2], expected.uz[g], 1e-8);
    EXPECT_NEAR(p[g], expected.p[g], 1e-7);
  }
  // Q of eq. (13) from the gathered velocities by central differences of spacing 2 (written
  // here, not the solver's q_criterion), at the nodes whose neighbours are all inside the box.
  std::vector<float> q(count);
  const hid_t dq = H5Dopen2(file, "coarse/Q", H5P_DEFAULT);
  ASSERT_GE(dq, 0);
  H5Dread(dq, H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, q.data());
  H5Dclose(dq);
  const std::vector<double>* comp[3] = {&expected.ux, &expected.uy, &expected.uz};
  int checked = 0;
  for (int z = 1; z + 1 < n[2]; ++z)
    for (int y = 1; y + 1 < n[1]; ++y)
      for (int x = 1; x + 1 < n[0]; ++x) {
        double g[3][3];
        for (int i = 0; i < 3; ++i) {
          const std::vector<double>& c = *comp[i];
          g[i][0] = (c[expected.at(x + 1, y, z)] - c[expected.at(x - 1, y, z)]) / 4.0;
          g[i][1] = (c[expected.at(x, y + 1, z)] - c[expected.at(x, y - 1, z)]) / 4.0;
          g[i][2] = (c[expected.at(x, y, z + 1)] - c[expected.at(x, y, z - 1)]) / 4.0;
        }
        double tr = 0;
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j) tr += g[i][j] * g[j][i];
        EXPECT_NEAR(q[expected.at(x, y, z)], -tr, 1e-7 * std::abs(tr) + 1e-12) << x << y << z;
        ++checked;
      }
  EXPECT_EQ(checked, (n[0] - 2) * (n[1] - 2) * (n[2] - 2));
  const hid_t group = H5Gopen2(file, "coarse", H5P_DEFAULT);
  EXPECT_EQ(h5::read_attribute_doubles(group, "spacing"), std::vector<double>(3, 2.0));
  EXPECT_NE(h5::read_attribute_string(group, "Q_convention").find("eq. 13"), std::string::npos);
  H5Gclose(group);
  H5Dclose(du);
  H5Dclose(dp);
  H5Fclose(file);
  std::remove(path.c_str());
}

// What writing a level's fields adds to a rank's memory, against level_fields_bytes (the
// figure `winglbm check` reports): the rise of the resident set's high-water mark (VmHWM, reset
// through /proc/self/clear_refs) over the resident set before the write. The reference is the
// kernel's count of the pages the write touches; the estimate may miss MPI-IO's and HDF5's own
// buffers, so it is held to 15 % below and 5 % above.
namespace {
long long proc_status_kib(const char* key) {
  FILE* f = std::fopen("/proc/self/status", "r");
  if (!f) return -1;
  char line[256];
  long long v = -1;
  const std::size_t n = std::strlen(key);
  while (std::fgets(line, sizeof line, f))
    if (std::strncmp(line, key, n) == 0) v = std::atoll(line + n);
  std::fclose(f);
  return v;
}
}  // namespace

TEST(LevelIO, FieldWriteMemoryIsItsEstimate) {
  const std::string path = temp_name("fields_memory");
  LevelSpec spec;
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  spec.nodes = {128, 128, 128 * size};
  spec.periodic = {true, false, false};
  spec.tau = 0.55;
  spec.rank_grid = {1, 1, size};
  Level<double> level(MPI_COMM_WORLD, spec);
  start(level, 1);
  {
    std::FILE* reset = std::fopen("/proc/self/clear_refs", "w");
    if (!reset || std::fputs("5", reset) < 0) GTEST_SKIP() << "cannot reset VmHWM here";
    std::fclose(reset);
  }
  const long long before = proc_status_kib("VmRSS:");
  ASSERT_GT(before, 0);
  MPI_Barrier(MPI_COMM_WORLD);
  {
    h5::Handle file = h5::create_parallel(path, MPI_COMM_WORLD);
    write_level_fields(file, "fine", level, LevelPlacement{});
  }
  const double rise = 1024.0 * double(proc_status_kib("VmHWM:") - before);
  const double estimate = double(level_fields_bytes(level.populations().interior()));
  std::printf("rank %d: field write raised the resident set by %.1f MiB, estimate %.1f MiB\n",
              world_rank(), rise / (1 << 20), estimate / (1 << 20));
  EXPECT_GT(estimate, 0.85 * rise);
  EXPECT_LT(estimate, 1.05 * rise);
  MPI_Barrier(MPI_COMM_WORLD);
  if (world_rank() == 0) std::remove(path.c_str());
}

TEST(LevelIO, MissingOrCorruptFileIsAClearError) {
  if (world_rank() != 0) return;
  EXPECT_THROW(h5::open_parallel("no_such_checkpoint.h5", MPI_COMM_SELF), std::runtime_error);
  const std::string junk = temp_name("junk");
  std::FILE* f = std::fopen(junk.c_str(), "w");
  std::fputs("not hdf5", f);
  std::fclose(f);
  EXPECT_THROW(h5::open_parallel(junk, MPI_COMM_SELF), std::runtime_error);
  std::remove(junk.c_str());
}
