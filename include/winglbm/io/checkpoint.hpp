// checkpoints/checkpoint_<step>.h5 (DESIGN.md section 5): every population of every level as
// global arrays (so a run restarts on any number of ranks), the step, the body state, the
// fine-block origin, the per-period means so far (the closed periods and the open period's
// running sums) and the full resolved configuration, under a format name and version that a
// restart checks before reading anything else.
//
// Crash safety: the file is written as checkpoint_<step>.h5.tmp, closed (which flushes it),
// fsync'ed, and only then renamed; a directory listing ignores *.tmp, so a kill at any moment
// leaves the newest complete checkpoint usable. The run waits only for the write, which ends
// in the operating system's cache; the fsync, the rename and the removal of old checkpoints
// (the part that waits for the disk) run on rank 0 in a background thread of
// CheckpointWriter while the run steps on.
#pragma once

#include <mpi.h>

#include <array>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "winglbm/analysis/coefficients.hpp"
#include "winglbm/lbm/level.hpp"

namespace winglbm {

// Written as the attributes `format` and `format_version`; a restart refuses any other.
inline constexpr const char* checkpoint_format = "winglbm checkpoint";
inline constexpr int checkpoint_format_version = 2;  // 2: the open period's sums

struct CheckpointState {
  long long step = 0;
  std::string config_toml;  // to_toml of the resolved configuration
  std::array<double, 3> body_centre{0, 0, 0}, body_velocity{0, 0, 0};
  std::array<int, 3> block_origin{0, 0, 0};
  std::vector<PeriodMean> periods;
  PeriodMean open_period;  // sums of CL, CT, CP and the sample count (PeriodAverager::open_sums)
  // Free flight: the integrator's force history F^n, F^{n-1} (body/free_body.hpp), how many
  // of them are known, and the per-stroke flight statistics (FlightAverager::save).
  std::array<double, 6> body_forces{0, 0, 0, 0, 0, 0};
  int body_forces_known = 0;
  // The last step's velocity change, which the virtual-mass term of a body with volume needs.
  std::array<double, 3> body_velocity_change{0, 0, 0};
  std::vector<double> flight;
};

template <class T>
struct CheckpointLevel {
  std::string name;
  Level<T>* level;
};

// Writes dir/checkpoints/checkpoint_<step>.h5 (collective) and removes all but the newest
// `keep` complete checkpoints. Returns the path. Test hook: with the environment variable
// WINGLBM_TEST_ABORT_CHECKPOINT set, the write stops after the populations (before the
// rename), as a kill during the write would; set to `kill`, the last rank sends itself
// SIGKILL after the first level's populations, in the middle of the collective write.
template <class T>
std::string write_checkpoint(const std::string& dir, MPI_Comm comm,
                             const std::vector<CheckpointLevel<T>>& levels,
                             const CheckpointState& state, int keep);

// The same in two halves: write() returns once every rank has written the temporary file (the
// run's stall) and leaves its commit (fsync, rename, fsync of the folder, removal of the old
// ones) to a thread on rank 0, which makes no MPI call; wait() joins it. write() waits for the
// previous commit first, so commits never overlap and the newest `keep` are kept in order.
// wait() is collective: a commit that failed on rank 0 throws std::runtime_error on every rank.
class CheckpointWriter {
 public:
  struct Written {
    std::string path;    // the final name, which exists once the commit is done
    double bytes = 0;    // the file's size (rank 0)
    double seconds = 0;  // what the run waited: the previous commit's rest and this write
  };
  CheckpointWriter() = default;
  CheckpointWriter(const CheckpointWriter&) = delete;
  CheckpointWriter& operator=(const CheckpointWriter&) = delete;
  ~CheckpointWriter();  // joins a commit still running (an error is printed, not thrown)

  template <class T>
  Written write(const std::string& dir, MPI_Comm comm,
                const std::vector<CheckpointLevel<T>>& levels, const CheckpointState& state,
                int keep);
  void wait(MPI_Comm comm);
  // Seconds the commits done so far took in the background, and how many there were (rank 0).
  double commit_seconds() const { return commit_seconds_; }
  int commits() const { return commits_; }

 private:
  void join();
  std::thread commit_;
  std::string error_;               // of the last commit, set by its thread
  double last_commit_seconds_ = 0;  // set by the commit's thread
  double commit_seconds_ = 0;       // of the joined commits
  int commits_ = 0;
};

// The metadata of a checkpoint, without the populations (before anything is allocated).
// Throws std::runtime_error saying why for a missing or unreadable file, an HDF5 file that
// is not a winglbm checkpoint (a field file, a foreign file) or one of another format
// version.
CheckpointState read_checkpoint_state(const std::string& path, MPI_Comm comm);

// Fills the levels' populations from the checkpoint (any rank count). Collective.
template <class T>
void read_checkpoint_levels(const std::string& path, MPI_Comm comm,
                            const std::vector<CheckpointLevel<T>>& levels);

// The newest complete checkpoint in dir/checkpoints, if any.
std::optional<std::string> latest_checkpoint(const std::string& dir);

}  // namespace winglbm
