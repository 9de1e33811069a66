// Per-step time series (forces, energies, body state) as extendible 1-D HDF5 datasets, one
// per column, written by one rank. Rows are buffered and written at flush(), which also
// flushes the file, so a crash loses at most the rows since the last flush.
#pragma once

#include <hdf5.h>

#include <map>
#include <string>
#include <vector>

namespace winglbm {

class TimeSeriesWriter {
 public:
  // Creates (truncates) `path` with one dataset per column and the given scalar and text
  // attributes. Each column has `units` and `long_name` (io/descriptions.hpp); the first column
  // (`step`) is stored as a 64-bit integer and is the dimension scale of all the others, so
  // xarray reads the file as variables over `step`.
  TimeSeriesWriter(const std::string& path, const std::vector<std::string>& columns,
                   const std::map<std::string, double>& attributes,
                   const std::map<std::string, std::string>& text_attributes = {});
  // Reopens an existing file for a restart: keeps the rows whose `step` column is at most
  // `last_step` (rows a crashed run wrote after its checkpoint are dropped) and appends after
  // them, so the series has neither gaps nor duplicates. Throws when the columns differ.
  static TimeSeriesWriter reopen(const std::string& path, const std::vector<std::string>& columns,
                                 double last_step);
  TimeSeriesWriter(TimeSeriesWriter&& other) noexcept;
  TimeSeriesWriter(const TimeSeriesWriter&) = delete;
  TimeSeriesWriter& operator=(const TimeSeriesWriter&) = delete;
  ~TimeSeriesWriter();

  void append(const std::vector<double>& row);  // one value per column, in order
  void flush();
  std::size_t rows() const { return written_ + buffered_rows(); }

 private:
  TimeSeriesWriter() = default;
  std::size_t buffered_rows() const { return buffer_.empty() ? 0 : buffer_[0].size(); }
  hid_t file_ = -1;
  std::vector<hid_t> datasets_;
  std::vector<std::vector<double>> buffer_;  // per column
  std::size_t written_ = 0;
};

}  // namespace winglbm
