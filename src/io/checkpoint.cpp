#include "winglbm/io/checkpoint.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <regex>
#include <stdexcept>

#include "winglbm/io/hdf5.hpp"
#include "winglbm/io/level_io.hpp"

namespace winglbm {

namespace fs = std::filesystem;

namespace {

// The complete checkpoints of a directory, oldest first.
std::vector<std::pair<long long, fs::path>> complete_checkpoints(const fs::path& dir) {
  std::vector<std::pair<long long, fs::path>> found;
  if (!fs::is_directory(dir)) return found;
  const std::regex name("checkpoint_([0-9]+)\\.h5");
  for (const auto& entry : fs::directory_iterator(dir)) {
    std::smatch m;
    if (!entry.is_regular_file()) continue;  // a folder of that name is not a checkpoint
    const std::string file = entry.path().filename().string();
    if (std::regex_match(file, m, name)) found.emplace_back(std::stoll(m[1]), entry.path());
  }
  std::sort(found.begin(), found.end());
  return found;
}

void fsync_path(const fs::path& p) {
  const int fd = ::open(p.c_str(), O_RDONLY);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
}

// The disk's half of a checkpoint (rank 0): make the temporary file durable, give it its
// name, make the rename durable, and remove all but the newest `keep` complete checkpoints.
void commit(const fs::path& temp_path, const fs::path& final_path, int keep) {
  const fs::path folder = final_path.parent_path();
  fsync_path(temp_path);
  fs::rename(temp_path, final_path);
  fsync_path(folder);
  const auto all = complete_checkpoints(folder);
  for (std::size_t k = 0; k + std::size_t(std::max(keep, 1)) < all.size(); ++k)
    fs::remove(all[k].second);
}

}  // namespace

template <class T>
CheckpointWriter::Written CheckpointWriter::write(const std::string& dir, MPI_Comm comm,
                                                  const std::vector<CheckpointLevel<T>>& levels,
                                                  const CheckpointState& s, int keep) {
  const double begin = MPI_Wtime();
  wait(comm);
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  const fs::path folder = fs::path(dir) / "checkpoints";
  if (rank == 0) fs::create_directories(folder);
  MPI_Barrier(comm);
  const fs::path final_path = folder / ("checkpoint_" + std::to_string(s.step) + ".h5");
  const fs::path temp_path = final_path.string() + ".tmp";
  {
    h5::Handle file = h5::create_parallel(temp_path.string(), comm);
    h5::write_attribute(file, "format", std::string(checkpoint_format));
    h5::write_attribute(file, "format_version", double(checkpoint_format_version));
    h5::write_attribute(file, "step", double(s.step));
    h5::write_attribute(file, "config", s.config_toml);
    h5::write_attribute(file, "body_centre",
                        std::vector<double>(s.body_centre.begin(), s.body_centre.end()));
    h5::write_attribute(file, "body_velocity",
                        std::vector<double>(s.body_velocity.begin(), s.body_velocity.end()));
    h5::write_attribute(file, "block_origin",
                        std::vector<double>{double(s.block_origin[0]), double(s.block_origin[1]),
                                            double(s.block_origin[2])});
    std::vector<double> periods;  // k, CL, CT, CP, samples per closed period
    for (const PeriodMean& p : s.periods)
      periods.insert(periods.end(), {double(p.period), p.CL, p.CT, p.CP, double(p.samples)});
    if (periods.empty()) periods.push_back(-1);  // HDF5 attributes cannot be empty
    h5::write_attribute(file, "periods", periods);
    const PeriodMean& o = s.open_period;
    h5::write_attribute(file, "open_period",
                        std::vector<double>{o.CL, o.CT, o.CP, double(o.samples)});
    std::vector<double> forces(s.body_forces.begin(), s.body_forces.end());
    forces.push_back(s.body_forces_known);
    forces.insert(forces.end(), s.body_velocity_change.begin(), s.body_velocity_change.end());
    h5::write_attribute(file, "body_forces", forces);
    if (!s.flight.empty()) h5::write_attribute(file, "flight", s.flight);
    const char* hook = std::getenv("WINGLBM_TEST_ABORT_CHECKPOINT");
    int size = 1;
    MPI_Comm_size(comm, &size);
    for (const CheckpointLevel<T>& l : levels) {
      write_level_populations(file, l.name, *l.level);
      if (hook && std::strcmp(hook, "kill") == 0 && rank == size - 1) std::raise(SIGKILL);
    }
  }
  if (std::getenv("WINGLBM_TEST_ABORT_CHECKPOINT"))
    throw std::runtime_error("checkpoint write aborted by WINGLBM_TEST_ABORT_CHECKPOINT");
  MPI_Barrier(comm);  // every rank's part is in the file
  Written w;
  w.path = final_path.string();
  if (rank == 0) {
    w.bytes = double(fs::file_size(temp_path));
    commit_ = std::thread([this, temp_path, final_path, keep] {  // no MPI call in here
      const auto t0 = std::chrono::steady_clock::now();
      try {
        commit(temp_path, final_path, keep);
      } catch (const std::exception& e) {
        error_ = "cannot complete checkpoint " + final_path.string() + ": " + e.what();
      }
      last_commit_seconds_ =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    });
  }
  w.seconds = MPI_Wtime() - begin;
  return w;
}

void CheckpointWriter::join() {
  if (!commit_.joinable()) return;
  commit_.join();
  commit_seconds_ += last_commit_seconds_;  // read only once the thread is done
  ++commits_;
}

void CheckpointWriter::wait(MPI_Comm comm) {
  join();
  int failed = error_.empty() ? 0 : 1;
  MPI_Allreduce(MPI_IN_PLACE, &failed, 1, MPI_INT, MPI_MAX, comm);
  if (failed) {
    const std::string why = error_.empty() ? "a checkpoint commit failed on rank 0" : error_;
    error_.clear();
    throw std::runtime_error(why);
  }
}

CheckpointWriter::~CheckpointWriter() {
  join();
  if (!error_.empty()) std::fprintf(stderr, "winglbm: error: %s\n", error_.c_str());
}

template <class T>
std::string write_checkpoint(const std::string& dir, MPI_Comm comm,
                             const std::vector<CheckpointLevel<T>>& levels,
                             const CheckpointState& s, int keep) {
  CheckpointWriter writer;
  const std::string path = writer.write(dir, comm, levels, s, keep).path;
  writer.wait(comm);
  return path;
}

CheckpointState read_checkpoint_state(const std::string& path, MPI_Comm comm) {
  h5::Handle file = h5::open_parallel(path, comm);
  const auto has = [&](const char* name) { return H5Aexists(file, name) > 0; };
  if (!has("format"))
    throw std::runtime_error(has("t_over_T") ? "a field file, not a checkpoint"
                                             : "an HDF5 file without the attribute `format`, "
                                               "not written by winglbm");
  if (h5::read_attribute_string(file, "format") != checkpoint_format)
    throw std::runtime_error("format `" + h5::read_attribute_string(file, "format") + "`, not `" +
                             checkpoint_format + "`");
  const double version =
      has("format_version") ? h5::read_attribute_double(file, "format_version") : 0;
  if (version != checkpoint_format_version)
    throw std::runtime_error("format version " + std::to_string(int(version)) +
                             ", this winglbm reads version " +
                             std::to_string(checkpoint_format_version));
  CheckpointState s;
  s.step = static_cast<long long>(h5::read_attribute_double(file, "step"));
  s.config_toml = h5::read_attribute_string(file, "config");
  const auto c = h5::read_attribute_doubles(file, "body_centre");
  const auto v = h5::read_attribute_doubles(file, "body_velocity");
  const auto o = h5::read_attribute_doubles(file, "block_origin");
  for (int a = 0; a < 3; ++a) {
    s.body_centre[a] = c.at(a);
    s.body_velocity[a] = v.at(a);
    s.block_origin[a] = int(o.at(a));
  }
  if (H5Aexists(file, "body_forces") > 0) {  // absent in checkpoints of older versions
    const auto f = h5::read_attribute_doubles(file, "body_forces");
    for (int k = 0; k < 6; ++k) s.body_forces[k] = f.at(k);
    s.body_forces_known = int(f.at(6));
    for (int k = 0; k < 3 && f.size() >= 10; ++k) s.body_velocity_change[k] = f[7 + k];
  }
  if (H5Aexists(file, "flight") > 0) s.flight = h5::read_attribute_doubles(file, "flight");
  const auto p = h5::read_attribute_doubles(file, "periods");
  for (std::size_t k = 0; k + 5 <= p.size(); k += 5)
    s.periods.push_back({int(p[k]), p[k + 1], p[k + 2], p[k + 3], int(p[k + 4])});
  const auto open = h5::read_attribute_doubles(file, "open_period");
  if (open.size() != 4) throw std::runtime_error("attribute open_period is not 4 numbers");
  s.open_period.CL = open[0];
  s.open_period.CT = open[1];
  s.open_period.CP = open[2];
  s.open_period.samples = int(open[3]);
  return s;
}

template <class T>
void read_checkpoint_levels(const std::string& path, MPI_Comm comm,
                            const std::vector<CheckpointLevel<T>>& levels) {
  h5::Handle file = h5::open_parallel(path, comm);
  for (const CheckpointLevel<T>& l : levels) read_level_populations(file, l.name, *l.level);
}

std::optional<std::string> latest_checkpoint(const std::string& dir) {
  const auto all = complete_checkpoints(fs::path(dir) / "checkpoints");
  if (all.empty()) return std::nullopt;
  return all.back().second.string();
}

template CheckpointWriter::Written CheckpointWriter::write(
    const std::string&, MPI_Comm, const std::vector<CheckpointLevel<double>>&,
    const CheckpointState&, int);
template CheckpointWriter::Written CheckpointWriter::write(
    const std::string&, MPI_Comm, const std::vector<CheckpointLevel<float>>&,
    const CheckpointState&, int);
template std::string write_checkpoint(const std::string&, MPI_Comm,
                                      const std::vector<CheckpointLevel<double>>&,
                                      const CheckpointState&, int);
template std::string write_checkpoint(const std::string&, MPI_Comm,
                                      const std::vector<CheckpointLevel<float>>&,
                                      const CheckpointState&, int);
template void read_checkpoint_levels(const std::string&, MPI_Comm,
                                     const std::vector<CheckpointLevel<double>>&);
template void read_checkpoint_levels(const std::string&, MPI_Comm,
                                     const std::vector<CheckpointLevel<float>>&);

}  // namespace winglbm
