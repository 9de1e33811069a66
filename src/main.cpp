// winglbm: immersed-boundary lattice Boltzmann for flapping and revolving wings.
// The command line of DESIGN.md section 5: run, check, bench.
#include <mpi.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "winglbm/app/commands.hpp"

int main(int argc, char** argv) {
  // FUNNELED: the checkpoint writer's commit thread (io/checkpoint.hpp) makes no MPI call.
  int provided = MPI_THREAD_SINGLE;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);

  CLI::App app{"winglbm: MPI-parallel IB-LBM (D3Q15) for flapping and revolving wings"};
  app.require_subcommand(1);

  winglbm::RunOptions run;
  auto* run_cmd = app.add_subcommand("run", "run a case");
  run_cmd->add_option("config", run.config_path, "input file (TOML)")->required();
  run_cmd->add_option("--set", run.overrides, "override an input key: section.key=value");
  run_cmd->add_option("--out", run.out_dir, "output directory (overrides output.dir)");
  run_cmd->add_option("--restart", run.restart, "restart from a checkpoint: latest or FILE");
  std::string pair = "auto";
  bool no_pair = false;
  auto* pair_option = run_cmd->add_option(
      "--pair", pair,
      "the coarse level's steps two per pass over memory away from the fine block: "
      "auto (default: whichever is faster, measured in turn as the run goes), "
      "always or never (the same results to the last bit)");
  pair_option->check(CLI::IsMember({"auto", "always", "never"}));
  run_cmd->add_flag("--no-pair", no_pair, "the same as --pair never")->excludes(pair_option);
  run_cmd->add_flag("--profile", run.profile,
                    "print where the wall time went at the end (always in summary.json)");

  winglbm::CheckOptions check;
  auto* check_cmd = app.add_subcommand(
      "check", "print derived parameters, grid, decomposition and memory; report input errors");
  check_cmd->add_option("config", check.config_path, "input file (TOML)")->required();
  check_cmd->add_option("--set", check.overrides, "override an input key: section.key=value");
  check_cmd->add_option("--ranks", check.ranks,
                        "plan for this many ranks (default: the ranks running the check)");
  check_cmd->add_flag("--json", check.json, "print the plan as one JSON object (for scripts)");

  winglbm::BenchOptions bench;
  auto* bench_cmd = app.add_subcommand("bench", "LBM kernel speed in MLUPS");
  bench_cmd->add_option("--cells", bench.cells, "nodes per side of the periodic cube");
  bench_cmd->add_option("--steps", bench.steps, "timed steps per repeat");
  bench_cmd->add_option("--repeat", bench.repeats, "timed repeats (the best is reported)");
  bench_cmd->add_option("--precision", bench.precision, "double or float")
      ->check(CLI::IsMember({"double", "float"}));
  bench_cmd
      ->add_option("--streaming", bench.streaming,
                   "the population storage: aa (in place, the default of runs) or two_array")
      ->check(CLI::IsMember({"two_array", "aa"}));
  bench_cmd
      ->add_option("--collision", bench.collision,
                   "the collision operator timed: bgk (default), trt or mrt (as a run's "
                   "lattice.collision, default parameters)")
      ->check(CLI::IsMember({"bgk", "trt", "mrt"}));
  bench_cmd->add_option("--fine-fraction", bench.fine_fraction,
                        "time the two-level grid: fine block side / cube side (e.g. 0.25); "
                        "MLUPS count coarse + 2 x fine nodes per coarse step");
  bench_cmd->add_flag("--calibrate", bench.calibrate,
                      "time the kernel and the two-level step (fine fraction 0.25 unless "
                      "given) and keep their per-rank rates for check's estimates "
                      "($WINGLBM_CALIBRATION, else ~/.config/winglbm/calibration.json)");
  bench_cmd->add_flag(
      "--pair", bench.pair,
      "time two in-place steps in one pass (temporal blocking) against two "
      "steps, on a cube walled in y and z and periodic in x (the paper's "
      "coarse level), split along z; with --fine-fraction, the two-level step "
      "with its coarse steps paired as run --pair always makes them (even --steps)");
  bench_cmd->add_flag("--ib", bench.ib,
                      "time the immersed boundary's forcing (5 iterations) alone: two spheres "
                      "of points, 0.25 and 0.75 of the cube's side across, in ms per forcing");

  int status = 0;
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    status = rank == 0 ? app.exit(e) : (e.get_exit_code() == 0 ? 0 : 2);
    if (status != 0) status = 2;
    MPI_Finalize();
    return status;
  }

  try {
    if (*run_cmd) {
      run.pair = no_pair ? winglbm::PairMode::never : winglbm::pair_mode_named(pair);
      status = winglbm::run_command(run, MPI_COMM_WORLD);
    }
    if (*check_cmd) status = winglbm::check_command(check, MPI_COMM_WORLD);
    if (*bench_cmd) status = winglbm::bench_command(bench, MPI_COMM_WORLD);
  } catch (const std::exception& e) {
    // An error on one rank only: the others may be waiting in a collective, so abort all.
    std::fprintf(stderr, "winglbm: rank %d: fatal error: %s\n", rank, e.what());
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
  MPI_Finalize();
  return status;
}
