#include "winglbm/io/hdf5.hpp"

#include <hdf5_hl.h>
#include <sys/statvfs.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <type_traits>

#include "winglbm/io/direct_write.hpp"

namespace winglbm::h5 {

namespace {

hid_t check(hid_t id, const std::string& what) {
  if (id < 0) throw std::runtime_error("HDF5: " + what);
  return id;
}

void check_status(herr_t s, const std::string& what) {
  if (s < 0) throw std::runtime_error("HDF5: " + what);
}

// Dataset dimensions in file order and this box's hyperslab.
void shape(const NodeLayout& l, std::vector<hsize_t>& dims, std::vector<hsize_t>& start,
           std::vector<hsize_t>& count) {
  dims = {hsize_t(l.global[2]), hsize_t(l.global[1]), hsize_t(l.global[0])};
  start = {hsize_t(l.box.lo[2]), hsize_t(l.box.lo[1]), hsize_t(l.box.lo[0])};
  count = {hsize_t(l.box.size(2)), hsize_t(l.box.size(1)), hsize_t(l.box.size(0))};
  if (l.components > 1 || l.components_first) {
    if (l.components_first) {
      dims.insert(dims.begin(), hsize_t(l.components));
      start.insert(start.begin(), 0);
      count.insert(count.begin(), hsize_t(l.components));
    } else {
      dims.push_back(hsize_t(l.components));
      start.push_back(0);
      count.push_back(hsize_t(l.components));
    }
  }
}

// This rank's hyperslab of the file space, and a memory space of its box; a rank with an
// empty box still takes part in the collective call, with nothing selected.
Handle select_box(hid_t file_space, const NodeLayout& layout, const std::vector<hsize_t>& start,
                  const std::vector<hsize_t>& count) {
  Handle mem_space(H5Screate_simple(int(count.size()), count.data(), nullptr), H5Sclose);
  if (layout.box.empty()) {
    H5Sselect_none(file_space);
    H5Sselect_none(mem_space);
  } else {
    H5Sselect_hyperslab(file_space, H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr);
  }
  return mem_space;
}

// The descriptions on HDF5's error stack, innermost (the system's or MPI's own words) first.
herr_t collect_error(unsigned n, const H5E_error2_t* e, void* out) {
  auto& text = *static_cast<std::string*>(out);
  if (n < 3 && e->desc && *e->desc) text += (text.empty() ? "" : ": ") + std::string(e->desc);
  return 0;
}

// Test hook: WINGLBM_TEST_FAIL_WRITE=TEXT fails, on the last rank, the first dataset write to
// each file whose name contains TEXT, as a full disk would.
bool injected_write_failure(const std::string& file) {
  const char* hook = std::getenv("WINGLBM_TEST_FAIL_WRITE");
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  return hook && *hook && rank == size - 1 && file.find(hook) != std::string::npos;
}

std::string file_name(hid_t loc) {
  char name[4096] = "";
  if (H5Fget_name(loc, name, sizeof name) < 0) return "(unknown file)";
  return name;
}

// A collective write that fails on one rank (a full disk, a quota) leaves the others waiting
// in the collective, and closing the file is collective too: so say which file and why,
// remove the partial file (no half-written file under any name) and end every rank.
[[noreturn]] void write_failed(const std::string& file, const std::string& dataset,
                               const std::string& error) {
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  std::fprintf(stderr,
               "winglbm: error: cannot write %s (dataset %s, rank %d): %s; the partial file is "
               "removed, the run stops with exit status %d\n",
               file.c_str(), dataset.c_str(), rank, error.empty() ? "unknown error" : error.c_str(),
               write_failure_status);
  std::fflush(stderr);
  std::remove(file.c_str());
  MPI_Abort(MPI_COMM_WORLD, write_failure_status);
  std::abort();
}

// The cause of a failed write_range. The file can only be missing because another rank's
// write failed first and write_failed removed it: strerror's "No such file or directory"
// would hide that rank's message, the real cause.
std::string write_error(int e) {
  if (e == ENOENT)
    return "another rank's write failed first and removed the file (that rank's message gives "
           "the cause)";
  return std::strerror(e);
}

// The test hook's failure (injected_write_failure), as a full disk would fail the write.
void fail_if_injected(const std::string& file, const std::string& dataset) {
  if (injected_write_failure(file))
    write_failed(file, dataset, std::string(std::strerror(ENOSPC)) + " (WINGLBM_TEST_FAIL_WRITE)");
}

Handle transfer_collective() {
  Handle p(H5Pcreate(H5P_DATASET_XFER), H5Pclose);
  H5Pset_dxpl_mpio(p, H5FD_MPIO_COLLECTIVE);
  return p;
}

Handle file_access(MPI_Comm comm) {
  Handle p(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  check_status(H5Pset_fapl_mpio(p, comm, MPI_INFO_NULL), "H5Pset_fapl_mpio");
  // Large datasets start on a block boundary: their ranges can then be written past the page
  // cache (write_rows).
  H5Pset_alignment(p, 1 << 20, kDirectAlignment);
  return p;
}

Handle create_dataset(hid_t parent, const std::string& name, hid_t file_type, hid_t file_space) {
  return Handle(check(H5Dcreate2(parent, name.c_str(), file_type, file_space, H5P_DEFAULT,
                                 H5P_DEFAULT, H5P_DEFAULT),
                      "cannot create dataset " + name),
                H5Dclose);
}

// Whether the file system holding `file` has less room left than `bytes` (for a user).
bool full_file_system(const std::string& file, double bytes) {
  struct statvfs fs {};
  return ::statvfs(file.c_str(), &fs) == 0 && double(fs.f_bavail) * double(fs.f_frsize) < bytes;
}

// A collective write of `data` (mem_type) to dataset `name`; on failure write_failed().
void write_checked(hid_t parent, const std::string& name, hid_t dataset, hid_t mem_type,
                   hid_t mem_space, hid_t file_space, const void* data, double bytes) {
  Handle xfer = transfer_collective();
  const std::string file = file_name(parent);
  fail_if_injected(file, name);
  herr_t status = -1;
  errno = 0;
  H5E_BEGIN_TRY { status = H5Dwrite(dataset, mem_type, mem_space, file_space, xfer, data); }
  H5E_END_TRY;
  if (status < 0) {
    // The system's reason (ENOSPC, EDQUOT, EFBIG) first: MPI-IO's own message is generic, and
    // MPI-IO does not always leave errno set, so a full file system is also checked for.
    const int system_error = errno ? errno : full_file_system(file, bytes) ? ENOSPC : 0;
    std::string error = system_error ? std::strerror(system_error) : "";
    H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, collect_error, &error);
    write_failed(file, name, error);
  }
}

template <class T>
hid_t native_type() {
  if constexpr (std::is_same_v<T, std::uint8_t>) return H5T_NATIVE_UINT8;
  return std::is_same_v<T, double> ? H5T_NATIVE_DOUBLE : H5T_NATIVE_FLOAT;
}

// Calls fn(c, y, z, values of row (y, z)) over one component's buffer of the box.
template <class T, class Row>
void for_each_row(const NodeLayout& l, int c, T* buffer, Row&& fn) {
  const std::size_t nx = std::size_t(l.box.size(0));
  std::size_t k = 0;
  for (int z = 0; z < l.box.size(2); ++z)
    for (int y = 0; y < l.box.size(1); ++y, k += nx) fn(c, y, z, buffer + k);
}

void check_shape(hid_t file_space, const std::vector<hsize_t>& dims, const std::string& name) {
  std::vector<hsize_t> file_dims(std::size_t(H5Sget_simple_extent_ndims(file_space)));
  H5Sget_simple_extent_dims(file_space, file_dims.data(), nullptr);
  if (file_dims != dims) throw std::runtime_error("HDF5: dataset " + name + " has another shape");
}

// Opens dataset `name` written for `layout` (its shape checked): the dataset, its file space,
// and this rank's hyperslab.
Handle open_nodes(hid_t parent, const std::string& name, const NodeLayout& layout,
                  Handle& file_space, std::vector<hsize_t>& start, std::vector<hsize_t>& count) {
  std::vector<hsize_t> dims;
  shape(layout, dims, start, count);
  Handle dataset(check(H5Dopen2(parent, name.c_str(), H5P_DEFAULT), "no dataset " + name),
                 H5Dclose);
  file_space = Handle(H5Dget_space(dataset), H5Sclose);
  check_shape(file_space, dims, name);
  return dataset;
}

}  // namespace

Handle& Handle::operator=(Handle&& o) noexcept {
  if (this != &o) {
    reset();
    id_ = o.id_;
    close_ = o.close_;
    o.id_ = -1;
  }
  return *this;
}

void Handle::reset() {
  if (id_ >= 0 && close_) close_(id_);
  id_ = -1;
}

Handle create_parallel(const std::string& path, MPI_Comm comm) {
  Handle fapl = file_access(comm);
  return Handle(
      check(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl), "cannot create " + path),
      H5Fclose);
}

Handle open_parallel(const std::string& path, MPI_Comm comm, bool writable) {
  Handle fapl = file_access(comm);
  hid_t id = -1;
  H5E_BEGIN_TRY { id = H5Fopen(path.c_str(), writable ? H5F_ACC_RDWR : H5F_ACC_RDONLY, fapl); }
  H5E_END_TRY;
  return Handle(check(id, "cannot open " + path + " (missing, or not an HDF5 file)"), H5Fclose);
}

Handle create_group(hid_t parent, const std::string& name) {
  return Handle(check(H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                      "cannot create group " + name),
                H5Gclose);
}

Handle open_group(hid_t parent, const std::string& name) {
  return Handle(check(H5Gopen2(parent, name.c_str(), H5P_DEFAULT), "no group " + name), H5Gclose);
}

bool exists(hid_t parent, const std::string& name) {
  htri_t r = 0;
  H5E_BEGIN_TRY { r = H5Lexists(parent, name.c_str(), H5P_DEFAULT); }
  H5E_END_TRY;
  return r > 0;
}

void write_attribute(hid_t loc, const std::string& name, double value) {
  write_attribute(loc, name, std::vector<double>{value});
}

void write_attribute(hid_t loc, const std::string& name, const std::vector<double>& values) {
  const hsize_t n = values.size();
  Handle space(n == 1 ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &n, nullptr), H5Sclose);
  Handle attr(
      check(H5Acreate2(loc, name.c_str(), H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT),
            "cannot create attribute " + name),
      H5Aclose);
  check_status(H5Awrite(attr, H5T_NATIVE_DOUBLE, values.data()), "writing attribute " + name);
}

void write_attribute(hid_t loc, const std::string& name, const std::string& value) {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type, value.size() + 1);
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle attr(check(H5Acreate2(loc, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT),
                    "cannot create attribute " + name),
              H5Aclose);
  check_status(H5Awrite(attr, type, value.c_str()), "writing attribute " + name);
}

void write_attribute(hid_t loc, const std::string& name, long long value) {
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle attr(check(H5Acreate2(loc, name.c_str(), H5T_STD_I64LE, space, H5P_DEFAULT, H5P_DEFAULT),
                    "cannot create attribute " + name),
              H5Aclose);
  check_status(H5Awrite(attr, H5T_NATIVE_LLONG, &value), "writing attribute " + name);
}

void describe(hid_t parent, const std::string& name, const std::string& units,
              const std::string& long_name) {
  Handle set(check(H5Dopen2(parent, name.c_str(), H5P_DEFAULT), "no dataset " + name), H5Dclose);
  write_attribute(set, "units", units);
  write_attribute(set, "long_name", long_name);
}

void write_array(hid_t parent, const std::string& name, hid_t file_type,
                 const std::vector<hsize_t>& dims, const std::vector<double>& values, bool writer) {
  Handle space(H5Screate_simple(int(dims.size()), dims.data(), nullptr), H5Sclose);
  Handle set(check(H5Dcreate2(parent, name.c_str(), file_type, space, H5P_DEFAULT, H5P_DEFAULT,
                              H5P_DEFAULT),
                   "cannot create dataset " + name),
             H5Dclose);
  Handle mem(H5Screate_simple(int(dims.size()), dims.data(), nullptr), H5Sclose);
  if (!writer) {
    H5Sselect_none(space);
    H5Sselect_none(mem);
  }
  check_status(H5Dwrite(set, H5T_NATIVE_DOUBLE, mem, space, H5P_DEFAULT, values.data()),
               "writing dataset " + name);
}

void make_scale(hid_t parent, const std::string& name) {
  Handle set(check(H5Dopen2(parent, name.c_str(), H5P_DEFAULT), "no dataset " + name), H5Dclose);
  check_status(H5DSset_scale(set, name.c_str()), "making " + name + " a dimension scale");
}

void attach_scales(hid_t parent, const std::string& dataset,
                   const std::vector<std::string>& scales) {
  Handle set(check(H5Dopen2(parent, dataset.c_str(), H5P_DEFAULT), "no dataset " + dataset),
             H5Dclose);
  for (std::size_t d = 0; d < scales.size(); ++d) {
    Handle scale(check(H5Dopen2(parent, scales[d].c_str(), H5P_DEFAULT), "no scale " + scales[d]),
                 H5Dclose);
    check_status(H5DSattach_scale(set, scale, unsigned(d)),
                 "attaching " + scales[d] + " to " + dataset);
  }
}

std::vector<double> read_attribute_doubles(hid_t loc, const std::string& name) {
  Handle attr(check(H5Aopen(loc, name.c_str(), H5P_DEFAULT), "no attribute " + name), H5Aclose);
  Handle space(H5Aget_space(attr), H5Sclose);
  std::vector<double> v(std::size_t(H5Sget_simple_extent_npoints(space)));
  check_status(H5Aread(attr, H5T_NATIVE_DOUBLE, v.data()), "reading attribute " + name);
  return v;
}

double read_attribute_double(hid_t loc, const std::string& name) {
  const auto v = read_attribute_doubles(loc, name);
  if (v.size() != 1) throw std::runtime_error("HDF5: attribute " + name + " is not a scalar");
  return v[0];
}

std::string read_attribute_string(hid_t loc, const std::string& name) {
  Handle attr(check(H5Aopen(loc, name.c_str(), H5P_DEFAULT), "no attribute " + name), H5Aclose);
  Handle type(H5Aget_type(attr), H5Tclose);
  std::string s(H5Tget_size(type), '\0');
  Handle mem(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(mem, s.size());
  check_status(H5Aread(attr, mem, s.data()), "reading attribute " + name);
  while (!s.empty() && s.back() == '\0') s.pop_back();
  return s;
}

namespace {

// Whether `mine` holds on every rank of the file's communicator (collective).
bool all_ranks_agree(hid_t loc, bool mine) {
  Handle file(H5Iget_file_id(loc), H5Fclose);
  Handle fapl(H5Fget_access_plist(file), H5Pclose);
  MPI_Comm comm = MPI_COMM_NULL;
  MPI_Info info = MPI_INFO_NULL;
  if (H5Pget_fapl_mpio(fapl, &comm, &info) < 0) return false;  // not a parallel file
  int all = mine ? 1 : 0;
  MPI_Allreduce(MPI_IN_PLACE, &all, 1, MPI_INT, MPI_MIN, comm);
  MPI_Comm_free(&comm);
  if (info != MPI_INFO_NULL) MPI_Info_free(&info);
  return all == 1;
}

// Whether this rank's part of a dataset of `layout` is one contiguous range of the file per
// component (components first) or in all (components last): its box spans the whole x and y
// extent (the ranks split z only, as on a few local ranks). Decided alike on every rank (the
// dataset's creation is collective).
bool slab_ranges(hid_t parent, const NodeLayout& layout) {
  return all_ranks_agree(parent, direct_io_wanted() && (layout.box.empty() ||
                                                        (layout.box.size(0) == layout.global[0] &&
                                                         layout.box.size(1) == layout.global[1])));
}

// A dataset whose storage is allocated at its creation and never filled: its ranges are then
// written in full, past HDF5, at its file offset (write_rows_direct, write_range_direct).
Handle create_allocated_dataset(hid_t parent, const std::string& name, hid_t type,
                                hid_t file_space) {
  Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  H5Pset_layout(dcpl, H5D_CONTIGUOUS);
  H5Pset_alloc_time(dcpl, H5D_ALLOC_TIME_EARLY);
  H5Pset_fill_time(dcpl, H5D_FILL_TIME_NEVER);
  Handle dataset(
      check(H5Dcreate2(parent, name.c_str(), type, file_space, H5P_DEFAULT, dcpl, H5P_DEFAULT),
            "cannot create dataset " + name),
      H5Dclose);
  if (H5Dget_offset(dataset) == HADDR_UNDEF)
    throw std::runtime_error("HDF5: dataset " + name + " has no storage allocated");
  return dataset;
}

// data[0 .. bytes) at `offset` of dataset `name`'s file, through a staging buffer of at most
// 32 MiB congruent to the file offset (write_range's direct middle needs it), its pieces
// starting on block boundaries past the first; on failure write_failed().
void write_range_direct(hid_t parent, const std::string& name, const char* data, std::size_t bytes,
                        std::uint64_t offset) {
  const std::string file = file_name(parent);
  fail_if_injected(file, name);
  if (bytes == 0) return;
  if (reinterpret_cast<std::uintptr_t>(data) % kDirectAlignment == offset % kDirectAlignment) {
    if (const int e = write_range(file, data, bytes, offset))
      write_failed(file, name, write_error(e));
    return;
  }
  constexpr std::size_t piece = std::size_t(32) << 20;  // a multiple of kDirectAlignment
  DirectBuffer buffer(std::min(bytes, piece));
  std::size_t done = 0;
  while (done < bytes) {
    const std::uint64_t at = offset + done;
    // up to the next multiple of `piece` in the file: later pieces start aligned
    const std::size_t n = std::min<std::size_t>(bytes - done, piece - std::size_t(at % piece));
    char* staged = buffer.for_offset(at);
    std::memcpy(staged, data + done, n);
    if (const int e = write_range(file, staged, n, at)) write_failed(file, name, write_error(e));
    done += n;
  }
}

// Where a rank's box spans the whole x and y extent (the ranks split z only, as on a few local
// ranks), its part of each component is one contiguous range of the dataset: then the dataset
// is allocated at creation, with no fill (the ranges cover it), and each rank writes its
// ranges itself at the dataset's file offset, past the page cache (direct_write.hpp); the file
// is the same HDF5 file as with the collective write.
template <class T>
void write_rows_direct(hid_t parent, const std::string& name, const NodeLayout& layout,
                       hid_t dataset, const std::function<void(int, int, int, T*)>& row) {
  const haddr_t base = H5Dget_offset(dataset);
  const std::string file = file_name(parent);
  fail_if_injected(file, name);
  const std::uint64_t plane = std::uint64_t(layout.global[0]) * layout.global[1] * sizeof(T);
  const std::size_t bytes = std::size_t(layout.box.cells()) * sizeof(T);
  DirectBuffer buffer(bytes);  // one component at a time
  for (int c = 0; c < layout.components; ++c) {
    const std::uint64_t offset =
        base + (std::uint64_t(c) * layout.global[2] + std::uint64_t(layout.box.lo[2])) * plane;
    char* data = buffer.for_offset(offset);
    for_each_row(layout, c, reinterpret_cast<T*>(data), row);
    if (const int e = write_range(file, data, bytes, offset))
      write_failed(file, name, write_error(e));
  }
}

}  // namespace

template <class S>
void write_nodes_buffer(hid_t parent, const std::string& name, const NodeLayout& layout,
                        const S* data) {
  std::vector<hsize_t> dims, start, count;
  shape(layout, dims, start, count);
  const std::size_t n = std::size_t(layout.box.cells()) * layout.components;
  Handle file_space(H5Screate_simple(int(dims.size()), dims.data(), nullptr), H5Sclose);
  if (!layout.components_first && slab_ranges(parent, layout)) {
    // Components last: this rank's part is one range, in the buffer's order.
    Handle dataset = create_allocated_dataset(parent, name, native_type<S>(), file_space);
    const std::uint64_t plane =
        std::uint64_t(layout.global[0]) * layout.global[1] * layout.components * sizeof(S);
    write_range_direct(parent, name, reinterpret_cast<const char*>(data), sizeof(S) * n,
                       H5Dget_offset(dataset) + std::uint64_t(layout.box.lo[2]) * plane);
    return;
  }
  Handle dataset = create_dataset(parent, name, native_type<S>(), file_space);
  Handle mem_space = select_box(file_space, layout, start, count);
  write_checked(parent, name, dataset, native_type<S>(), mem_space, file_space, data,
                sizeof(S) * n);
}

template void write_nodes_buffer(hid_t, const std::string&, const NodeLayout&, const float*);
template void write_nodes_buffer(hid_t, const std::string&, const NodeLayout&, const double*);
template void write_nodes_buffer(hid_t, const std::string&, const NodeLayout&, const std::uint8_t*);

template <class T>
void write_rows(hid_t parent, const std::string& name, const NodeLayout& layout,
                const std::function<void(int, int, int, T*)>& row) {
  std::vector<hsize_t> dims, start, count;
  shape(layout, dims, start, count);  // components first
  Handle file_space(H5Screate_simple(int(dims.size()), dims.data(), nullptr), H5Sclose);
  if (slab_ranges(parent, layout)) {
    Handle dataset = create_allocated_dataset(parent, name, native_type<T>(), file_space);
    write_rows_direct(parent, name, layout, dataset, row);
    return;
  }
  Handle dataset = create_dataset(parent, name, native_type<T>(), file_space);
  std::vector<T> buffer(std::size_t(layout.box.cells()));
  count[0] = 1;  // one component at a time
  for (int c = 0; c < layout.components; ++c) {
    for_each_row(layout, c, buffer.data(), row);
    start[0] = hsize_t(c);
    Handle mem_space = select_box(file_space, layout, start, count);
    write_checked(parent, name, dataset, native_type<T>(), mem_space, file_space, buffer.data(),
                  sizeof(T) * buffer.size());
  }
}

template <class T>
void read_rows(hid_t parent, const std::string& name, const NodeLayout& layout,
               const std::function<void(int, int, int, const T*)>& row) {
  std::vector<hsize_t> start, count;
  Handle file_space;
  const Handle dataset = open_nodes(parent, name, layout, file_space, start, count);
  std::vector<T> buffer(std::size_t(layout.box.cells()));
  Handle xfer = transfer_collective();
  count[0] = 1;
  for (int c = 0; c < layout.components; ++c) {
    start[0] = hsize_t(c);
    Handle mem_space = select_box(file_space, layout, start, count);
    check_status(H5Dread(dataset, native_type<T>(), mem_space, file_space, xfer, buffer.data()),
                 "reading dataset " + name);
    for_each_row(layout, c, static_cast<const T*>(buffer.data()), row);
  }
}

template void write_rows(hid_t, const std::string&, const NodeLayout&,
                         const std::function<void(int, int, int, double*)>&);
template void write_rows(hid_t, const std::string&, const NodeLayout&,
                         const std::function<void(int, int, int, float*)>&);
template void read_rows(hid_t, const std::string&, const NodeLayout&,
                        const std::function<void(int, int, int, const double*)>&);
template void read_rows(hid_t, const std::string&, const NodeLayout&,
                        const std::function<void(int, int, int, const float*)>&);

}  // namespace winglbm::h5
