// Time series files (forces.h5, history.h5): rows come back as appended, and a restart that
// reopens the file drops the rows after its checkpoint step and continues without a gap or a
// duplicate. The reference is the sequence of rows the test itself appended.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <hdf5_hl.h>

#include <cstdio>
#include <vector>

#include "winglbm/io/descriptions.hpp"
#include "winglbm/io/hdf5.hpp"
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

// Each column explains itself: units and long_name from io/descriptions (a column the table
// does not know, as a future one, gets "unknown" and its name), `step` an integer dimension
// scale attached to every other column, and the text attributes at the root.
TEST(TimeSeries, ColumnsCarryUnitsAndHangOnTheStepScale) {
  const std::string path = "time_series_described.h5";
  {
    TimeSeriesWriter w(path, {"step", "CL", "future_column"}, {{"Re", 100.0}}, {{"case", "demo"}});
    w.append({1, 0.5, 7});
    w.append({2, 0.6, 8});
  }
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  EXPECT_EQ(h5::read_attribute_string(f, "case"), "demo");
  const hid_t step = H5Dopen2(f, "step", H5P_DEFAULT);
  const hid_t type = H5Dget_type(step);
  EXPECT_EQ(H5Tget_class(type), H5T_INTEGER);
  EXPECT_EQ(H5DSis_scale(step), 1);
  EXPECT_EQ(h5::read_attribute_string(step, "units"), describe_column("step").units);
  for (const char* name : {"CL", "future_column"}) {
    const hid_t d = H5Dopen2(f, name, H5P_DEFAULT);
    EXPECT_EQ(H5DSis_attached(d, step, 0), 1) << name;
    EXPECT_EQ(h5::read_attribute_string(d, "long_name"), describe_column(name).long_name);
    H5Dclose(d);
  }
  EXPECT_EQ(describe_column("future_column").units, "unknown");
  EXPECT_EQ(describe_column("future_column").long_name, "future_column");
  EXPECT_EQ(describe_column("CL").units, "1 (dimensionless)");
  H5Tclose(type);
  H5Dclose(step);
  H5Fclose(f);
  EXPECT_EQ(read_column(path, "step"), (std::vector<double>{1, 2}));
  std::remove(path.c_str());
}
