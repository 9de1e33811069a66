// The progress line rank 0 prints every few seconds of a long run.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

namespace winglbm {

class Progress {
 public:
  // Steps are the run's own (a restart starts at `first_step`, not 0), so that the line shows
  // where the run stands: step/total_steps and t/T of the whole run, the rate and ETA from the
  // steps of this invocation. `cells_per_step`: lattice updates per step over all ranks.
  Progress(std::int64_t first_step, std::int64_t total_steps, int period_steps,
           double cells_per_step, double seconds, bool enabled);
  // True when a line is due at this step (rank 0's clock; the others never print).
  bool due() const;
  // Prints the line: step, t/T, steps/s, MLUPS since the previous line, ETA, and `extra`.
  void report(std::int64_t step, const std::string& extra);
  double elapsed_seconds() const;
  double mean_mlups(std::int64_t steps_done) const;

 private:
  using clock = std::chrono::steady_clock;
  std::int64_t total_steps_;
  int period_steps_;
  double cells_per_step_, seconds_;
  bool enabled_;
  clock::time_point start_, last_;
  std::int64_t last_step_;
};

std::string format_duration(double seconds);  // h:mm:ss

}  // namespace winglbm
