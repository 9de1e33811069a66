// Thin RAII helpers over the HDF5 C API for winglbm's files: files opened collectively with
// MPI-IO, attributes, and global node datasets that every rank writes (or reads) as the
// hyperslab of its own box, so no rank ever gathers a level.
#pragma once

#include <hdf5.h>
#include <mpi.h>

#include <functional>
#include <string>
#include <vector>

#include "winglbm/grid/box.hpp"

namespace winglbm::h5 {

// An HDF5 identifier closed by the right H5?close when it goes out of scope.
class Handle {
 public:
  Handle() = default;
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = -1; }
  Handle& operator=(Handle&& o) noexcept;
  ~Handle() { reset(); }
  void reset();
  hid_t get() const { return id_; }
  operator hid_t() const { return id_; }
  bool valid() const { return id_ >= 0; }

 private:
  hid_t id_ = -1;
  herr_t (*close_)(hid_t) = nullptr;
};

// Collective create (truncate) or open of a file with the MPI-IO driver. Throws
// std::runtime_error naming the path when HDF5 fails.
Handle create_parallel(const std::string& path, MPI_Comm comm);
Handle open_parallel(const std::string& path, MPI_Comm comm, bool writable = false);
Handle create_group(hid_t parent, const std::string& name);
Handle open_group(hid_t parent, const std::string& name);
bool exists(hid_t parent, const std::string& name);

void write_attribute(hid_t loc, const std::string& name, double value);
void write_attribute(hid_t loc, const std::string& name, const std::vector<double>& values);
void write_attribute(hid_t loc, const std::string& name, const std::string& value);
void write_attribute(hid_t loc, const std::string& name, long long value);  // 64-bit integer
// The `units` and `long_name` attributes of dataset `name` under `parent`.
void describe(hid_t parent, const std::string& name, const std::string& units,
              const std::string& long_name);
double read_attribute_double(hid_t loc, const std::string& name);
std::vector<double> read_attribute_doubles(hid_t loc, const std::string& name);
std::string read_attribute_string(hid_t loc, const std::string& name);

// A small dataset of shape `dims` (C order) from `values`, written by the ranks with
// `writer` true (in a file opened collectively every rank calls it, and one writes).
void write_array(hid_t parent, const std::string& name, hid_t file_type,
                 const std::vector<hsize_t>& dims, const std::vector<double>& values,
                 bool writer = true);
// Makes the 1-D dataset `name` an HDF5 dimension scale (H5DS) named after itself, and attaches
// scales[d] to dimension d of `dataset`: how netCDF readers (xarray's h5netcdf) find
// coordinates. Collective in a parallel file.
void make_scale(hid_t parent, const std::string& name);
void attach_scales(hid_t parent, const std::string& dataset,
                   const std::vector<std::string>& scales);

// A dataset of shape (components?, nz, ny, nx) over a level of `global` nodes, C order with
// x fastest; `components_first` puts the component axis first (populations), otherwise last
// (vectors, as XDMF wants them). Every rank passes its own `box` (global indices). Collective.
// A write that fails (a full disk) prints the file and the error, removes the file and ends
// every rank with MPI_Abort and exit status write_failure_status: the other ranks could not
// leave the collective otherwise.
inline constexpr int write_failure_status = 3;
struct NodeLayout {
  Index3 global{0, 0, 0};
  Box box;
  int components = 1;
  bool components_first = false;
};
// The dataset from `data`: box.cells() x components values of this rank's box, already in the
// file's order (x fastest; components last or first as `layout` says) and type (S: float,
// double or std::uint8_t): no call per value and no second buffer (the field files).
template <class S>
void write_nodes_buffer(hid_t parent, const std::string& name, const NodeLayout& layout,
                        const S* data);

// The same datasets, components first, for the large ones (checkpoints): stored as T, the
// values of one component and one row at a time, with no per-value call and no buffer of the
// whole box. write_rows fills `out` with the box.size(0) values of row (y, z) of component c
// through `row(c, y, z, out)` (local coordinates), then writes the component collectively
// (one write per component; the buffer holds one component and is reused); read_rows hands
// each row read to `row(c, y, z, in)`. T is float or double; the file type is T's.
template <class T>
void write_rows(hid_t parent, const std::string& name, const NodeLayout& layout,
                const std::function<void(int, int, int, T*)>& row);
template <class T>
void read_rows(hid_t parent, const std::string& name, const NodeLayout& layout,
               const std::function<void(int, int, int, const T*)>& row);

}  // namespace winglbm::h5
