// Whether the run makes its coarse steps two per pass over memory (SolverGrid::
// pair_next_two_steps; bitwise the same as one at a time, so the choice changes only the
// time). Whether the pair pays depends on the machine and on the minute: on this project's
// host it gained up to 20 % in some sessions and lost 2-3 % in others (docs/performance.md),
// as the memory's speed against the caches' changes. So by default the run measures: units
// of two advances, paired and one at a time in turn, a few of each (the trial); then the
// faster mode for a stretch of units; then another trial, and so on.
//
// The ranks must pair alike, so the choice is collective: every rank calls begin() at the
// same units in the same order (the run's loop decides identically everywhere), and a trial
// is judged on the slowest rank's means (MPI_MAX), the same on every rank.
#pragma once

#include <mpi.h>

#include <string>

namespace winglbm {

enum class PairMode { automatic, always, never };

// "auto", "always" or "never" (run --pair); throws std::invalid_argument otherwise.
PairMode pair_mode_named(const std::string& name);
const char* pair_mode_name(PairMode mode);

class PairChoice {
 public:
  // trial_units: units of each mode per trial; run_units: units in the faster mode after it.
  PairChoice(MPI_Comm comm, PairMode mode, int trial_units = 4, int run_units = 100);

  // A unit of two advances that may pair starts at this rank's time `now` (seconds), the last
  // one (if any) having ended at the same moment: whether to pair it. Collective in automatic
  // mode at the end of a trial.
  bool begin(double now);
  // The unit started last will not be a clean measure (something else ran inside it: fields,
  // a checkpoint, a health pass) or was cut short: it is not counted.
  void discard() { open_ = false; }
  // The unit started last ended at `now` (its two advances done, nothing else inside).
  void end(double now);
  bool unit_open() const { return open_; }

  PairMode mode() const { return mode_; }
  int trials() const { return trials_; }
  // The last trial's means over the slowest rank, seconds per unit (0: no trial yet).
  double last_paired_seconds() const { return last_paired_; }
  double last_single_seconds() const { return last_single_; }
  // Units paired and one at a time in the runs after the trials (not the trials' own).
  long long chosen_paired_units() const { return chosen_paired_; }
  long long chosen_single_units() const { return chosen_single_; }

 private:
  void judge();

  MPI_Comm comm_;
  PairMode mode_;
  int trial_units_, run_units_;
  bool open_ = false, open_paired_ = false;
  double open_since_ = 0;
  // The trial in progress: measured units and their seconds per mode ([0] one at a time).
  int measured_[2] = {0, 0};
  double seconds_[2] = {0, 0};
  bool in_trial_ = true;
  int trial_turn_ = 0;  // units begun in this trial, for the alternation
  bool chosen_pair_ = true;
  int left_in_run_ = 0;
  int trials_ = 0;
  double last_paired_ = 0, last_single_ = 0;
  long long chosen_paired_ = 0, chosen_single_ = 0;
};

}  // namespace winglbm
