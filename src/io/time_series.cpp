#include "winglbm/io/time_series.hpp"

#include <hdf5_hl.h>

#include <stdexcept>
#include <utility>

#include "winglbm/io/descriptions.hpp"
#include "winglbm/io/hdf5.hpp"

namespace winglbm {

namespace {
void check(herr_t status, const std::string& what) {
  if (status < 0) throw std::runtime_error("HDF5 error: " + what);
}
hid_t checked(hid_t id, const std::string& what) {
  if (id < 0) throw std::runtime_error("HDF5 error: " + what);
  return id;
}
}  // namespace

TimeSeriesWriter::TimeSeriesWriter(const std::string& path, const std::vector<std::string>& columns,
                                   const std::map<std::string, double>& attributes,
                                   const std::map<std::string, std::string>& text_attributes)
    : buffer_(columns.size()) {
  file_ = checked(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT),
                  "cannot create " + path);
  const hsize_t zero = 0, unlimited = H5S_UNLIMITED, chunk = 1024;
  for (const std::string& name : columns) {
    const hid_t space = H5Screate_simple(1, &zero, &unlimited);
    const hid_t props = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_chunk(props, 1, &chunk);
    // Rows arrive as doubles; HDF5 converts the step column to integers as it writes.
    const hid_t type = datasets_.empty() && name == "step" ? H5T_STD_I64LE : H5T_NATIVE_DOUBLE;
    datasets_.push_back(
        checked(H5Dcreate2(file_, name.c_str(), type, space, H5P_DEFAULT, props, H5P_DEFAULT),
                "cannot create dataset " + name + " in " + path));
    H5Pclose(props);
    H5Sclose(space);
    const Description d = describe_column(name);
    h5::write_attribute(datasets_.back(), "units", d.units);
    h5::write_attribute(datasets_.back(), "long_name", d.long_name);
  }
  if (!datasets_.empty()) {
    check(H5DSset_scale(datasets_[0], columns[0].c_str()), "making " + columns[0] + " a scale");
    for (std::size_t c = 1; c < datasets_.size(); ++c)
      check(H5DSattach_scale(datasets_[c], datasets_[0], 0), "attaching " + columns[0]);
  }
  for (const auto& [name, value] : text_attributes) h5::write_attribute(file_, name, value);
  const hid_t scalar = H5Screate(H5S_SCALAR);
  for (const auto& [name, value] : attributes) {
    const hid_t attr = checked(
        H5Acreate2(file_, name.c_str(), H5T_NATIVE_DOUBLE, scalar, H5P_DEFAULT, H5P_DEFAULT),
        "cannot create attribute " + name);
    check(H5Awrite(attr, H5T_NATIVE_DOUBLE, &value), "writing attribute " + name);
    H5Aclose(attr);
  }
  H5Sclose(scalar);
}

TimeSeriesWriter TimeSeriesWriter::reopen(const std::string& path,
                                          const std::vector<std::string>& columns,
                                          double last_step) {
  TimeSeriesWriter w;
  w.buffer_.resize(columns.size());
  H5E_BEGIN_TRY { w.file_ = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT); }
  H5E_END_TRY;
  checked(w.file_, "cannot reopen " + path + " to append to it");
  for (const std::string& name : columns) {
    hid_t d = -1;
    H5E_BEGIN_TRY { d = H5Dopen2(w.file_, name.c_str(), H5P_DEFAULT); }
    H5E_END_TRY;
    w.datasets_.push_back(checked(d, path + " has no column " + name));
  }
  // Rows with step <= last_step stay; steps increase down the file.
  const hid_t step_set = w.datasets_[0];
  const hid_t space = H5Dget_space(step_set);
  hsize_t n = 0;
  H5Sget_simple_extent_dims(space, &n, nullptr);
  H5Sclose(space);
  std::vector<double> steps(n);
  if (n > 0)
    check(H5Dread(step_set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, steps.data()),
          "reading the step column of " + path);
  hsize_t keep = 0;
  while (keep < n && steps[keep] <= last_step) ++keep;
  for (hid_t d : w.datasets_) check(H5Dset_extent(d, &keep), "truncating " + path);
  w.written_ = keep;
  return w;
}

TimeSeriesWriter::TimeSeriesWriter(TimeSeriesWriter&& o) noexcept
    : file_(o.file_),
      datasets_(std::move(o.datasets_)),
      buffer_(std::move(o.buffer_)),
      written_(o.written_) {
  o.file_ = -1;
  o.datasets_.clear();
}

TimeSeriesWriter::~TimeSeriesWriter() {
  if (file_ < 0) return;
  try {
    flush();
  } catch (...) {
    // A destructor must not throw; the rows since the last flush are lost.
  }
  for (hid_t d : datasets_) H5Dclose(d);
  if (file_ >= 0) H5Fclose(file_);
}

void TimeSeriesWriter::append(const std::vector<double>& row) {
  if (row.size() != buffer_.size())
    throw std::logic_error("TimeSeriesWriter::append: wrong number of columns");
  for (std::size_t c = 0; c < row.size(); ++c) buffer_[c].push_back(row[c]);
}

void TimeSeriesWriter::flush() {
  const hsize_t n = buffered_rows();
  if (n > 0) {
    const hsize_t start = written_, total = written_ + n;
    for (std::size_t c = 0; c < datasets_.size(); ++c) {
      check(H5Dset_extent(datasets_[c], &total), "extending a time series");
      const hid_t file_space = H5Dget_space(datasets_[c]);
      H5Sselect_hyperslab(file_space, H5S_SELECT_SET, &start, nullptr, &n, nullptr);
      const hid_t mem_space = H5Screate_simple(1, &n, nullptr);
      check(H5Dwrite(datasets_[c], H5T_NATIVE_DOUBLE, mem_space, file_space, H5P_DEFAULT,
                     buffer_[c].data()),
            "writing a time series");
      H5Sclose(mem_space);
      H5Sclose(file_space);
      buffer_[c].clear();
    }
    written_ = total;
  }
  if (file_ >= 0) H5Fflush(file_, H5F_SCOPE_GLOBAL);
}

}  // namespace winglbm
