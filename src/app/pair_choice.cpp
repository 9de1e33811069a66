#include "winglbm/app/pair_choice.hpp"

#include <stdexcept>

namespace winglbm {

PairMode pair_mode_named(const std::string& name) {
  if (name == "auto") return PairMode::automatic;
  if (name == "always") return PairMode::always;
  if (name == "never") return PairMode::never;
  throw std::invalid_argument("--pair: \"" + name + "\" is not auto, always or never");
}

const char* pair_mode_name(PairMode mode) {
  if (mode == PairMode::automatic) return "auto";
  return mode == PairMode::always ? "always" : "never";
}

PairChoice::PairChoice(MPI_Comm comm, PairMode mode, int trial_units, int run_units)
    : comm_(comm),
      mode_(mode),
      trial_units_(trial_units < 1 ? 1 : trial_units),
      run_units_(run_units < 1 ? 1 : run_units) {}

bool PairChoice::begin(double now) {
  if (mode_ != PairMode::automatic) return mode_ == PairMode::always;
  if (in_trial_ && measured_[0] >= trial_units_ && measured_[1] >= trial_units_) judge();
  bool pair = chosen_pair_;
  open_ = in_trial_;  // only the trials' units are measured
  if (in_trial_) {
    // In turn, paired first; a mode that has its units already gives way to the other.
    pair = trial_turn_++ % 2 == 0;
    if (measured_[pair] >= trial_units_) pair = !pair;
  } else {
    (pair ? chosen_paired_ : chosen_single_) += 1;
    if (--left_in_run_ <= 0) {  // the next unit starts a new trial
      in_trial_ = true;
      trial_turn_ = 0;
      measured_[0] = measured_[1] = 0;
      seconds_[0] = seconds_[1] = 0;
    }
  }
  open_paired_ = pair;
  open_since_ = now;
  return pair;
}

void PairChoice::end(double now) {
  if (!open_) return;
  open_ = false;
  measured_[open_paired_] += 1;
  seconds_[open_paired_] += now - open_since_;
}

void PairChoice::judge() {
  double local[2] = {seconds_[0] / measured_[0], seconds_[1] / measured_[1]}, slowest[2] = {0, 0};
  MPI_Allreduce(local, slowest, 2, MPI_DOUBLE, MPI_MAX, comm_);
  last_single_ = slowest[0];
  last_paired_ = slowest[1];
  chosen_pair_ = last_paired_ < last_single_;
  ++trials_;
  in_trial_ = false;
  left_in_run_ = run_units_;
}

}  // namespace winglbm
