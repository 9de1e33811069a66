// Where a run's wall time went (`winglbm run --profile`, and summary.json's "profile"): the
// time loop and the end's checkpoint split into phases, each timed (rank 0's MPI_Wtime) around
// the calls that do it, so that the phases partition the interval; `other` is what no phase
// holds (the ranks' agreement each step, the interface's bookkeeping, the final energy sum).
// The sweeps' share comes from the two-level grid's own phase clock (TwoLevelProfile), less
// the halo exchange that each level times inside its step (Level::set_halo_timer).
#pragma once

#include <mpi.h>

#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "winglbm/refinement/two_level_grid.hpp"

namespace winglbm {

class RunProfile {
 public:
  // What run.cpp and Simulation time directly; the grid's phases are read from its clocks.
  enum Phase {
    grid_step,    // SolverGrid::step, the immersed boundary inside it included
    ib,           // the immersed boundary (multi-direct forcing) of each fine step
    ib_sums,      // of it, its sums over the ranks (with its own imbalance: the ranks meet
                  // before it, ib_wait)
    ib_wait,      // the ranks meeting before it (a barrier, profiled runs only): what they
                  // waited for the slowest, which its first sum would hold otherwise
    body_follow,  // moving the body and the fine block after it, between steps
    history,      // force / energy history rows, their file, progress lines
    fields,       // field files
    checkpoint,   // checkpoints (with their summary.json)
    health,       // the whole-flow health check
    timed_count
  };

  explicit RunProfile(bool two_level) : two_level_(two_level) {}

  void start() { start_ = MPI_Wtime(); }
  void stop() { stop_ = MPI_Wtime(); }
  void add(Phase p, double seconds) { seconds_[p] += seconds; }
  // Runs fn() and adds its time to `p`; returns what fn returns.
  template <class Fn>
  auto timed(Phase p, Fn&& fn) {
    const double t0 = MPI_Wtime();
    if constexpr (std::is_void_v<decltype(fn())>) {
      fn();
      add(p, MPI_Wtime() - t0);
    } else {
      auto r = fn();
      add(p, MPI_Wtime() - t0);
      return r;
    }
  }
  // A file written: its bytes and the seconds of writing it alone (for MB/s).
  void add_checkpoint(double bytes, double seconds) { checkpoints_.add(bytes, seconds); }
  // The checkpoints' commits (fsync, rename) done in the background so far, and their seconds.
  void set_checkpoint_commits(int count, double seconds) {
    commits_ = count;
    commit_seconds_ = seconds;
  }
  // The checkpoints' bytes over their write and commit seconds: the disk's rate for them, to
  // set against `dd ... conv=fdatasync`.
  double committed_mb_per_s() const {
    const double t = checkpoints_.seconds + commit_seconds_;
    return t > 0 ? checkpoints_.bytes / t / 1e6 : 0;
  }
  void add_field_file(double bytes, double seconds) { field_files_.add(bytes, seconds); }
  void count_steps(long long steps) { steps_ += steps; }

  // The clocks the grid adds to: its two-level phases, each level's halo exchange.
  TwoLevelProfile* two_level() { return &two_level_phases_; }
  double* halo_seconds(bool coarse) { return coarse ? &halo_coarse_ : &halo_fine_; }

  struct Row {
    std::string key, name;  // summary.json's key, the table's name
    double seconds = 0;
  };
  // The partition: rows that sum to total_seconds() (the last one "other").
  std::vector<Row> rows() const;
  // From start() to stop(), or to now before stop().
  double total_seconds() const;
  // The immersed boundary's share of the time step (grid step with it, on rank 0), and the
  // same without its sums over the ranks: its own work, where rank 0 does not wait.
  double ib_share_of_step() const;
  double ib_work_share_of_step() const;
  // The ranks' wait for the slowest before the immersed boundary (ib_wait), likewise.
  double wait_share_of_step() const;

  // Collective, after stop(): every rank's rows to rank 0, which keeps each phase's least and
  // most seconds over the ranks and the rank of the most. A phase where rank 0 waits for a
  // slower rank (an allreduce, a transfer) is long on rank 0 and short on that rank: the
  // spread names the imbalance that rank 0's clock alone books to the phase it waits in.
  void gather_ranks(MPI_Comm comm);

  std::string table() const;  // for rank 0 to print
  std::string json() const;   // summary.json's "profile" object (inline)

 private:
  struct Files {
    int count = 0;
    double bytes = 0, seconds = 0;
    void add(double b, double s) {
      ++count;
      bytes += b;
      seconds += s;
    }
    double mb_per_s() const { return seconds > 0 ? bytes / seconds / 1e6 : 0; }
  };

  bool two_level_;
  double start_ = 0, stop_ = -1;
  double seconds_[timed_count] = {};
  TwoLevelProfile two_level_phases_;
  double halo_coarse_ = 0, halo_fine_ = 0;
  Files checkpoints_, field_files_;
  int commits_ = 0;
  double commit_seconds_ = 0;
  long long steps_ = 0;
  int ranks_ = 0;                     // ranks gathered (0: not gathered)
  std::vector<double> least_, most_;  // per row of rows(), over the ranks
  std::vector<int> most_rank_;
};

}  // namespace winglbm
