// `winglbm run`: reads top to bottom like the run itself. 1. what the run is (the input,
// resolved and checked on every rank before anything is allocated); 2. how it is resolved
// (the levels, their decomposition, the initial flow); 3. the time loop with its progress line;
// 4. what it writes (history.h5 as it goes, summary.json and config.toml).
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <sstream>

#include "winglbm/app/commands.hpp"
#include "winglbm/app/plan.hpp"
#include "winglbm/io/progress.hpp"
#include "winglbm/io/time_series.hpp"

namespace winglbm {

namespace {

volatile std::sig_atomic_t stop_requested = 0;
extern "C" void request_stop(int) { stop_requested = 1; }

// Taylor-Green vortex of wavelength equal to the box, amplitude U_ref (DESIGN: model "none").
d3q15::Moments taylor_green(const RunPlan& plan, int x, int y, int z) {
  const double u0 = plan.derived.U_ref;
  const double kx = 2 * M_PI / plan.domain_nodes[0], ky = 2 * M_PI / plan.domain_nodes[1],
               kz = 2 * M_PI / plan.domain_nodes[2];
  return {1.0 / 3 + u0 * u0 / 16 * (std::cos(2 * kx * x) + std::cos(2 * ky * y)) *
                        (std::cos(2 * kz * z) + 2),
          u0 * std::sin(kx * x) * std::cos(ky * y) * std::cos(kz * z),
          -u0 * std::cos(kx * x) * std::sin(ky * y) * std::cos(kz * z), 0.0};
}

std::string json_number(double v) {
  if (!std::isfinite(v)) return "null";
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

struct RunResult {
  std::int64_t steps_done = 0;
  double seconds = 0, mlups = 0;
  double energy_start = 0, energy_end = 0;
  bool interrupted = false;
};

void write_summary(const std::filesystem::path& dir, const RunPlan& plan, const RunResult& r) {
  const Config& c = plan.config;
  std::ofstream out(dir / "summary.json.tmp");
  out << "{\n  \"case\": \"" << c.case_.name << "\",\n  \"model\": \"" << to_string(c.case_.model)
      << "\",\n  \"Re\": " << json_number(c.flow.Re)
      << ",\n  \"U_ref\": " << json_number(plan.derived.U_ref)
      << ",\n  \"tau_fine\": " << json_number(plan.derived.tau_fine)
      << ",\n  \"steps\": " << r.steps_done
      << ",\n  \"t_over_T\": " << json_number(double(r.steps_done) / c.time.period_steps)
      << ",\n  \"interrupted\": " << (r.interrupted ? "true" : "false")
      << ",\n  \"ranks\": " << plan.ranks << ",\n  \"wall_seconds\": " << json_number(r.seconds)
      << ",\n  \"mlups\": " << json_number(r.mlups)
      << ",\n  \"kinetic_energy_start\": " << json_number(r.energy_start)
      << ",\n  \"kinetic_energy_end\": " << json_number(r.energy_end);
  if (c.flow.initial == InitialFlow::taylor_green && r.steps_done > 0 && r.energy_end > 0) {
    // Low-Re reference: energy decays as exp(-2 nu |k|^2 t), |k|^2 = kx^2 + ky^2 + kz^2.
    double k2 = 0;
    for (int a = 0; a < 3; ++a) k2 += std::pow(2 * M_PI / plan.domain_nodes[a], 2);
    const double measured = std::log(r.energy_start / r.energy_end) / double(r.steps_done);
    out << ",\n  \"energy_decay_rate\": " << json_number(measured)
        << ",\n  \"energy_decay_rate_viscous\": " << json_number(2 * plan.derived.nu * k2);
  }
  out << ",\n  \"periods\": []\n}\n";
  out.close();
  std::filesystem::rename(dir / "summary.json.tmp", dir / "summary.json");
}

// The grid the loop advances: one uniform level (grid.fine_L = 0) or the two-level grid.
template <class T>
struct Grid {
  std::unique_ptr<Level<T>> single;
  std::unique_ptr<TwoLevelGrid<T>> two;

  Grid(MPI_Comm world, const RunPlan& plan) {
    if (plan.two_level)
      two = std::make_unique<TwoLevelGrid<T>>(world, *plan.two_level);
    else
      single = std::make_unique<Level<T>>(world, plan.level);
  }
  // Fine steps done: a coarse step (two fine steps), or one step of the single level.
  int advance() {
    if (two) return two->step(), 2;
    return single->step(), 1;
  }
  void set_equilibrium(const std::function<d3q15::Moments(int, int, int)>& state) {
    two ? two->set_equilibrium(state) : single->set_equilibrium(state);
  }
  // Kinetic energy per unit volume (per fine cell), each point of the domain counted once.
  double kinetic_energy_density() const {
    if (two) {
      const Index3& w = two->block().domain_cells;
      return two->kinetic_energy() / (double(w[0]) * w[1] * w[2]);
    }
    const Index3& n = single->decomposition().global;
    return single->kinetic_energy() / (double(n[0]) * n[1] * n[2]);
  }
};

template <class T>
RunResult run_level(const RunPlan& plan, const std::filesystem::path& dir, MPI_Comm world,
                    int rank) {
  const Config& c = plan.config;
  // 2. How it is resolved.
  Grid<T> grid(world, plan);
  if (c.flow.initial == InitialFlow::taylor_green)
    grid.set_equilibrium([&](int x, int y, int z) { return taylor_green(plan, x, y, z); });
  else
    grid.set_equilibrium([](int, int, int) { return d3q15::Moments{1.0 / 3, 0, 0, 0}; });

  // Kinetic energy per node, made dimensionless by U_ref^2.
  const double energy_scale = 1.0 / (plan.derived.U_ref * plan.derived.U_ref);
  std::unique_ptr<TimeSeriesWriter> history;
  if (rank == 0)
    history = std::make_unique<TimeSeriesWriter>(
        (dir / "history.h5").string(),
        std::vector<std::string>{"step", "t_over_T", "kinetic_energy"},
        std::map<std::string, double>{{"Re", c.flow.Re},
                                      {"U_ref", plan.derived.U_ref},
                                      {"L_cells", double(c.grid.L_cells)},
                                      {"period_steps", double(c.time.period_steps)},
                                      {"tau_fine", plan.derived.tau_fine}});

  RunResult r;
  r.energy_start = grid.kinetic_energy_density() * energy_scale;
  double energy = r.energy_start;
  if (history) history->append({0.0, 0.0, energy});

  // 3. The time loop.
  Progress progress(plan.derived.total_steps, c.time.period_steps, plan.updates_per_fine_step,
                    c.output.progress_seconds, rank == 0);
  std::signal(SIGTERM, request_stop);
  std::signal(SIGUSR1, request_stop);
  std::int64_t step = 0;
  while (step < plan.derived.total_steps) {
    const int done = grid.advance();
    step += done;
    if (step / c.output.forces_every_steps != (step - done) / c.output.forces_every_steps) {
      energy = grid.kinetic_energy_density() * energy_scale;
      if (history) history->append({double(step), double(step) / c.time.period_steps, energy});
    }
    // Every rank must leave the loop at the same step: agree on a signal every 16 steps.
    if (step % 16 == 0) {
      int local = stop_requested, any = 0;
      MPI_Allreduce(&local, &any, 1, MPI_INT, MPI_MAX, world);
      if (any) {
        r.interrupted = true;
        break;
      }
    }
    if (progress.due()) {
      char extra[64];
      std::snprintf(extra, sizeof extra, "E/U^2 %.4e", energy);
      progress.report(step, extra);
      if (history) history->flush();
    }
  }
  r.steps_done = step;
  r.energy_end = grid.kinetic_energy_density() * energy_scale;
  r.seconds = progress.elapsed_seconds();
  r.mlups = progress.mean_mlups(step);
  if (history) history->flush();
  return r;
}

}  // namespace

int run_command(const RunOptions& options, MPI_Comm world) {
  int rank = 0, size = 1;
  MPI_Comm_rank(world, &rank);
  MPI_Comm_size(world, &size);

  // 1. What the run is.
  RunPlan plan;
  try {
    if (!options.restart.empty())
      throw ConfigError("--restart " + options.restart +
                        ": checkpoints are not available yet in this version");
    std::vector<std::string> overrides = options.overrides;
    if (!options.out_dir.empty()) overrides.push_back("output.dir=\"" + options.out_dir + "\"");
    plan = plan_run(load_config(options.config_path, overrides), size);
  } catch (const ConfigError& e) {
    if (rank == 0) std::fprintf(stderr, "winglbm: error: %s\n", e.what());
    return 2;
  }
  const std::filesystem::path dir = plan.config.output.dir;
  if (rank == 0) {
    std::filesystem::create_directories(dir);
    std::ofstream(dir / "config.toml") << to_toml(plan.config);
    std::printf("%s", describe(plan).c_str());
    std::fflush(stdout);
  }
  MPI_Barrier(world);

  const RunResult r = plan.config.lattice.precision == Precision::double_
                          ? run_level<double>(plan, dir, world, rank)
                          : run_level<float>(plan, dir, world, rank);

  // 4. What it writes.
  if (rank == 0) {
    write_summary(dir, plan, r);
    std::printf("%s after %lld steps (t/T = %.4f) in %s, %.1f MLUPS\n",
                r.interrupted ? "interrupted by a signal" : "finished",
                static_cast<long long>(r.steps_done),
                double(r.steps_done) / plan.config.time.period_steps,
                format_duration(r.seconds).c_str(), r.mlups);
    std::printf("output in %s: config.toml, history.h5, summary.json\n",
                std::filesystem::absolute(dir).c_str());
  }
  return 0;
}

}  // namespace winglbm
