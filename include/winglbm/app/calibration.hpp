// This machine's measured speed, for `winglbm check`'s time estimates: `winglbm bench
// --calibrate` times the one-level kernel and the two-level step on the ranks it runs on and
// keeps the per-rank rates in a small JSON file, one entry per (precision, ranks); check and
// the start of a run take the entry that fits the plan, and say which rate they used.
#pragma once

#include <string>
#include <vector>

#include "winglbm/common/error.hpp"

namespace winglbm {

struct RunPlan;

// The rate check assumes without a calibration file: lattice updates per second measured
// for a two-level run with wings on one core of a 2-core laptop.
constexpr double assumed_updates_per_rank_second = 15e6;

struct CalibrationEntry {
  std::string precision;  // "double" or "float"
  int ranks = 0;
  double kernel_mlups_per_rank = 0;     // one periodic level (bench --cells N)
  double two_level_mlups_per_rank = 0;  // the two-level step (bench --fine-fraction F)
  // The same with the coarse steps paired (bench --fine-fraction F --pair); 0: not measured
  // (a file of an older winglbm).
  double two_level_paired_mlups_per_rank = 0;
  std::string date;  // UTC, ISO 8601
  std::string host;
  std::string code_version;
  int kernel_cells = 0, two_level_cells = 0;
  double fine_fraction = 0;
  int steps = 0, repeats = 0;
  double load_average = -1;  // the 1-minute load when it was measured (-1: unknown)
  // One immersed-boundary forcing (ib.iterations = 5) on the ranks running, all of its
  // collectives included: fixed + per_point x points seconds (-1: not measured).
  double ib_seconds_fixed = -1, ib_seconds_per_point = -1;
};

// A calibration file that is not one (bad JSON, a missing or mistyped field): the message
// names the file.
class CalibrationError : public ConfigError {
 public:
  using ConfigError::ConfigError;
};

// $WINGLBM_CALIBRATION, else $XDG_CONFIG_HOME/winglbm/calibration.json, else
// $HOME/.config/winglbm/calibration.json ("" when none of these is set).
std::string calibration_path();

// The file's entries; none when it does not exist. Throws CalibrationError.
std::vector<CalibrationEntry> read_calibration(const std::string& path);
// Adds `entry` to the file, replacing the one of the same precision and ranks (the folder is
// created; the file replaced whole, through a temporary). Throws CalibrationError.
void write_calibration(const std::string& path, const CalibrationEntry& entry);

// The per-rank rate a plan's time estimate uses and where it came from.
struct EstimateRate {
  double updates_per_rank_second = assumed_updates_per_rank_second;
  bool calibrated = false;
  std::string source;  // one line for a reader: "calibrated ... in FILE" or "assumed ..."
  // The immersed boundary's wall seconds per fine step of a plan (its points and
  // iterations), from the same entry; 0 when it has none or the entry did not time it.
  double ib_seconds_per_fine_step = 0;
  std::string ib_source;  // "" when the plan has no immersed boundary
};

// From the entries of `path` (calibration_path() when empty) of the plan's precision: the
// two-level rate for a two-level plan (the paired one where the plan's coarse steps pair,
// why_no_coarse_pairs, its block stays put and the paired rate is the faster, as run --pair
// auto chooses: a block that follows the body pairs only
// while the body is near its centre, so it gets the unpaired rate; the unpaired one also where
// the entry has no paired rate), the kernel rate for one level, of the entry whose rank
// count is nearest the plan's (ties: the larger, whose per-rank rate is the lower); the
// assumed rate when the file or such an entry is missing. The immersed boundary: the entry's
// forcing time for the plan's points, scaled by (ib.iterations + 1) / 6 (one interpolation
// and spreading pass each, and the first), the same wall time at any rank count (the
// points' ranks work while the others wait in its collectives). Throws CalibrationError.
EstimateRate estimate_rate(const RunPlan& plan, std::string path = "");
// The same for the start of a run, which a bad calibration file must not stop: the assumed
// rate, with the file's error in its source line.
EstimateRate estimate_rate_or_assumed(const RunPlan& plan);

}  // namespace winglbm
