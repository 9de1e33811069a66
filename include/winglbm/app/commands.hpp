// The three subcommands of DESIGN.md section 5. Each returns the process exit status:
// 0 success, 2 an input error (reported by rank 0, naming the key), 1 anything else.
#pragma once

#include <mpi.h>

#include <string>
#include <vector>

#include "winglbm/app/pair_choice.hpp"

namespace winglbm {

struct RunOptions {
  std::string config_path;
  std::vector<std::string> overrides;  // --set section.key=value
  std::string out_dir;                 // --out, overrides output.dir when not empty
  std::string restart;                 // --restart latest|FILE (issue #5)
  bool profile = false;                // --profile: print where the wall time went at the end
  // --pair auto|always|never (--no-pair: never): whether the coarse steps go two per pass over
  // memory; auto measures which is faster (app/pair_choice.hpp). The same results to the bit.
  PairMode pair = PairMode::automatic;
};

struct CheckOptions {
  std::string config_path;
  std::vector<std::string> overrides;
  int ranks = 0;      // --ranks N: plan for N ranks instead of the ranks running the check
  bool json = false;  // --json: the plan as one JSON object instead of the text
};

struct BenchOptions {
  int cells = 128;  // nodes per side of the periodic cube
  int steps = 50;
  std::string precision = "double";
  int warmup = 5;
  int repeats = 3;  // timed repeats; the best is reported
  // > 0: time the two-level grid instead, a fine block of this fraction of the cube's side
  // (the paper's D / W = 0.25) centred in it, and beside it one level of the same updates.
  double fine_fraction = 0;
  // Time the kernel (--cells) and the two-level step (--fine-fraction, default 0.25) and keep
  // their per-rank rates in the calibration file (app/calibration.hpp).
  bool calibrate = false;
  // Time the immersed boundary's forcing alone (two spheres of points in the --cells cube):
  // ms per forcing of each, and the fit fixed + per point.
  bool ib = false;
  // Time Level::step_pair (two in-place steps in one pass) against step(); step() in turn
  // within each repeat, on a cube of --cells walled in y and z, periodic in x, split along z.
  bool pair = false;
  // the population storage: aa (in place, the runs' default) or two_array
  std::string streaming = "aa";
  // the collision operator timed: bgk, trt or mrt (as lattice.collision, default parameters)
  std::string collision = "bgk";
};

int run_command(const RunOptions& options, MPI_Comm world);
int check_command(const CheckOptions& options, MPI_Comm world);
int bench_command(const BenchOptions& options, MPI_Comm world);

}  // namespace winglbm
