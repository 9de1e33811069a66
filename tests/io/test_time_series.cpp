// Time series files (forces.h5, history.h5): rows come back as appended, and a restart that
// reopens the file drops the rows after its checkpoint step and continues without a gap or a
// duplicate. The reference is the sequence of rows the test itself appended.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <cstdio>
#include <vector>

#include "winglbm/io/time_series.hpp"

using namespace winglbm;

namespace {
std::vector<double> read_column(const std::string& path, const std::string& name) {
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t d = H5Dopen2(f, name.c_str(), H5P_DEFAULT);
  const hid_t s = H5Dget_space(d);
  hsize_t n = 0;
  H5Sget_simple_extent_dims(s, &n, nullptr);
  std::vector<double> v(n);
  if (n) H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  H5Sclose(s);
  H5Dclose(d);
  H5Fclose(f);
  return v;
}
}  // namespace

TEST(TimeSeries, ReopenDropsRowsAfterTheCheckpointAndAppends) {
  const std::string path = "time_series_test.h5";
  {
    TimeSeriesWriter w(path, {"step", "CL"}, {{"Re", 100.0}});
    for (int s = 0; s < 10; ++s) w.append({double(s), 0.1 * s});
    w.flush();
    w.append({10.0, 1.0});  // flushed by the destructor
  }
  EXPECT_EQ(read_column(path, "step").size(), 11u);
  {
    // The crashed run had reached step 10; its checkpoint was at step 5.
    TimeSeriesWriter w = TimeSeriesWriter::reopen(path, {"step", "CL"}, 5.0);
    EXPECT_EQ(w.rows(), 6u);
    for (int s = 6; s < 9; ++s) w.append({double(s), 0.1 * s});
  }
  const auto steps = read_column(path, "step");
  const auto cl = read_column(path, "CL");
  ASSERT_EQ(steps.size(), 9u);
  for (std::size_t k = 0; k < steps.size(); ++k) {
    EXPECT_EQ(steps[k], double(k));
    EXPECT_DOUBLE_EQ(cl[k], 0.1 * double(k));
  }
  EXPECT_THROW(TimeSeriesWriter::reopen(path, {"step", "CD"}, 5.0), std::runtime_error);
  std::remove(path.c_str());
}
