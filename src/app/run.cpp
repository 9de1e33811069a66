// `winglbm run`: reads top to bottom like the run itself.
//   1. What the run is: the input (or the checkpoint it continues), resolved and checked on
//      every rank before anything is allocated.
//   2. How it is resolved: the grid, the wings and their immersed boundary, the initial flow.
//   3. The time loop: a progress line every few seconds, the force history as it goes, field
//      files and checkpoints at their cadence, and a clean stop on SIGTERM or SIGUSR1.
//   4. What it writes at the end: a last checkpoint, summary.json with the per-period means.
// While it runs, output.dir/run.lock names the process (a second run there is refused).
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>
#include <utility>

#include "winglbm/analysis/coefficients.hpp"
#include "winglbm/analysis/flight_stats.hpp"
#include "winglbm/app/commands.hpp"
#include "winglbm/app/health.hpp"
#include "winglbm/app/pair_choice.hpp"
#include "winglbm/app/plan.hpp"
#include "winglbm/app/run_profile.hpp"
#include "winglbm/app/simulation.hpp"
#include "winglbm/app/step_history.hpp"
#include "winglbm/io/checkpoint.hpp"
#include "winglbm/io/descriptions.hpp"
#include "winglbm/io/field_file.hpp"
#include "winglbm/io/json.hpp"
#include "winglbm/io/progress.hpp"
#include "winglbm/io/restart_check.hpp"
#include "winglbm/io/run_lock.hpp"
#include "winglbm/io/time_series.hpp"

namespace winglbm {

namespace fs = std::filesystem;

namespace {

volatile std::sig_atomic_t stop_requested = 0;
extern "C" void request_stop(int) { stop_requested = 1; }

// Taylor-Green vortex of wavelength equal to the box, amplitude U_ref (model "none").
d3q15::Moments taylor_green(const RunPlan& plan, int x, int y, int z) {
  const double u0 = plan.derived.U_ref;
  const double kx = 2 * M_PI / plan.domain_nodes[0], ky = 2 * M_PI / plan.domain_nodes[1],
               kz = 2 * M_PI / plan.domain_nodes[2];
  return {1.0 / 3 + u0 * u0 / 16 * (std::cos(2 * kx * x) + std::cos(2 * ky * y)) *
                        (std::cos(2 * kz * z) + 2),
          u0 * std::sin(kx * x) * std::cos(ky * y) * std::cos(kz * z),
          -u0 * std::cos(kx * x) * std::sin(ky * y) * std::cos(kz * z), 0.0};
}

// Test hook: WINGLBM_TEST_POISON="STEP:nan" makes one population of one fine node of the
// last rank non-finite at STEP; "STEP:fast" sets that node's x velocity to 0.3 (local Mach
// 0.52) at every step from STEP on. The divergence tests know so where and when it starts.
template <class T>
void poison_for_test(Simulation<T>& sim, long long before, long long step) {
  static const char* hook = std::getenv("WINGLBM_TEST_POISON");
  long long at = 0;
  char kind[8] = {};
  if (!hook || std::sscanf(hook, "%lld:%7s", &at, kind) != 2) return;
  const bool fast = std::strcmp(kind, "fast") == 0;
  if (!(fast ? step >= at : before < at && at <= step)) return;
  Level<T>& level = *sim.checkpoint_levels().back().level;
  const Decomposition& dec = level.decomposition();
  if (dec.rank != dec.size - 1 || dec.box.empty()) return;
  const Index3 n = level.populations().interior();
  const int x = n[0] / 2, y = n[1] / 2, z = n[2] / 2;
  if (!fast) {
    level.population(0, x, y, z) = std::numeric_limits<T>::quiet_NaN();
    return;
  }
  for (int i = 0; i < d3q15::Q; ++i)
    if (d3q15::cx[i] == 1 && d3q15::cy[i] == 0 && d3q15::cz[i] == 0)
      level.population(i, x, y, z) += T(0.3 - level.moments_at(x, y, z).ux);
}

struct RunState {
  long long start_step = 0;
  double seconds = 0, mlups = 0;
  double energy_start = 0, energy_end = 0;
  bool interrupted = false;
  bool diverged = false;
  long long diverged_step = -1;   // the step at which non-finite values were found
  std::string stopped;            // why the run stopped early (the fine block at a wall), if it did
  long long paired_advances = 0;  // advances whose coarse step shared a pass with the next's
  // How the pairs were chosen (app/pair_choice.hpp): the mode, its trials, the last trial's
  // seconds per unit of two advances (slowest rank) paired and one at a time.
  std::string pair_mode = "never";
  int pair_trials = 0;
  double pair_trial_paired = 0, pair_trial_single = 0;
};

// Free flight's per-stroke values next to the means: the flight statistics of the period
// with the same number, in physical units for air and L = 18.1 mm.
struct FlightColumns {
  const std::vector<FlightPeriod>* periods = nullptr;
  double weight_mN = 0;
  double U_ref = 0;  // lattice velocity scale
  double L = 0;      // fine cells

  const FlightPeriod* of(int period) const {
    if (!periods) return nullptr;
    for (const FlightPeriod& f : *periods)
      if (f.period == period) return &f;
    return nullptr;
  }
};

void write_summary(const fs::path& dir, const RunPlan& plan, long long step,
                   const std::vector<PeriodMean>& periods, const RunState& r,
                   const RunProfile& profile, const FlightColumns& flight = {}) {
  const Config& c = plan.config;
  const Dimensional air;
  using json::number, json::quote;
  json::Object o;
  o.add("case", quote(c.case_.name))
      .add("model", quote(to_string(c.case_.model)))
      .add("Re", number(c.flow.Re))
      .add("U_ref", number(plan.derived.U_ref))
      .add("L_cells", number(c.grid.L_cells))
      .add("period_steps", number(c.time.period_steps))
      .add("tau_fine", number(plan.derived.tau_fine))
      .add("tau_coarse", number(plan.derived.tau_coarse))
      .add("air_rho", number(air.rho))
      .add("air_nu", number(air.nu))
      .add("wing_L_m", number(air.L))
      .add("gravity_G", number(air.G))
      .add("steps", number(step))
      .add("t_over_T", number(double(step) / c.time.period_steps))
      .add("interrupted", json::boolean(r.interrupted))
      .add("diverged", json::boolean(r.diverged));
  if (r.diverged) o.add("diverged_at_step", number(r.diverged_step));
  o.add("stopped", r.stopped.empty() ? "null" : quote(r.stopped))
      .add("ranks", number(plan.ranks))
      .add("wall_seconds", number(r.seconds))
      .add("mlups", number(r.mlups))
      .add("coarse_steps_paired", number(2 * r.paired_advances))
      .add("pair_mode", quote(r.pair_mode))
      .add("pair_trials", number(r.pair_trials))
      .add("pair_trial_seconds_paired", number(r.pair_trial_paired))
      .add("pair_trial_seconds_single", number(r.pair_trial_single));
  if (c.case_.model == Model::none) {
    o.add("kinetic_energy_start", number(r.energy_start))
        .add("kinetic_energy_end", number(r.energy_end));
    if (c.flow.initial == InitialFlow::taylor_green && step > r.start_step && r.energy_end > 0) {
      // Low-Re reference: energy decays as exp(-2 nu |k|^2 t), |k|^2 = kx^2 + ky^2 + kz^2.
      double k2 = 0;
      for (int a = 0; a < 3; ++a) k2 += std::pow(2 * M_PI / plan.domain_nodes[a], 2);
      const double measured = std::log(r.energy_start / r.energy_end) / double(step - r.start_step);
      o.add("energy_decay_rate", number(measured))
          .add("energy_decay_rate_viscous", number(2 * plan.derived.nu * k2));
    }
  }
  std::vector<std::string> rows;
  for (const PeriodMean& p : periods) {
    const double lift = air.lift_N(p.CL, c.flow.Re), power = air.power_W(p.CP, c.flow.Re);
    json::Object m;
    m.add("period", number(p.period))
        .add("CL", number(p.CL))
        .add("CP", number(p.CP))
        .add("CT", number(p.CT))
        .add("CPL", number(p.CPL()))
        .add("F_L_mN", number(lift * 1e3))
        .add("P_mW", number(power * 1e3))
        .add("PL_N_per_W", number(power != 0 ? lift / power : 0.0));
    if (const FlightPeriod* f = flight.of(p.period)) {
      // Lattice forces to mN: F_L / (rho U^2 L^2) is the same number in both unit systems.
      const double to_mN =
          air.lift_N(1.0, c.flow.Re) * 1e3 / (flight.U_ref * flight.U_ref * flight.L * flight.L);
      const auto& v = f->mean_velocity;
      m.add("body_velocity_over_U_ref",
            json::numbers(std::array<double, 3>{v[0] / flight.U_ref, v[1] / flight.U_ref,
                                                v[2] / flight.U_ref}))
          .add("climb_over_L", number(f->climb / flight.L))
          .add("F_L_max_mN", number(f->max_lift * to_mN))
          .add("F_L_max_t_over_T", number(f->max_lift_t_over_T))
          .add("weight_mN", number(flight.weight_mN));
    }
    rows.push_back(m.inline_text());
  }
  o.add("periods", json::block_array(rows, 1));
  o.add("profile", profile.json());  // so far, at a checkpoint before the end
  std::ofstream(dir / "summary.json.tmp") << o.block_text(0) << "\n";
  fs::rename(dir / "summary.json.tmp", dir / "summary.json");
}

void print_periods(const RunPlan& plan, const std::vector<PeriodMean>& periods,
                   const FlightColumns& flight = {}) {
  if (periods.empty()) return;
  const Dimensional air;
  const double re = plan.config.flow.Re;
  std::printf("period      CL         CP         CT        CPL     F_L[mN]     P[mW]  PL[N/W]\n");
  for (const PeriodMean& p : periods) {
    const double lift = air.lift_N(p.CL, re), power = air.power_W(p.CP, re);
    std::printf("%6d %10.4f %10.4f %10.4f %10.4f %10.4g %10.4g %8.3f\n", p.period, p.CL, p.CP, p.CT,
                p.CPL(), lift * 1e3, power * 1e3, power != 0 ? lift / power : 0.0);
  }
  if (!flight.periods || flight.periods->empty()) return;
  const double to_mN =
      air.lift_N(1.0, re) * 1e3 / (flight.U_ref * flight.U_ref * flight.L * flight.L);
  std::printf("period  Vx/U_ref  Vy/U_ref  climb/L  F_Lmax[mN]  at t/T  weight[mN]\n");
  for (const FlightPeriod& f : *flight.periods)
    std::printf("%6d %9.4f %9.4f %8.4f %11.4g %7.3f %11.4g\n", f.period,
                f.mean_velocity[0] / flight.U_ref, f.mean_velocity[1] / flight.U_ref,
                f.climb / flight.L, f.max_lift * to_mN, f.max_lift_t_over_T, flight.weight_mN);
}

std::map<std::string, double> with_model_parameters(std::map<std::string, double> a,
                                                    const Config& c) {
  a.merge(model_parameters(c));
  return a;
}

template <class T>
int run_with(const RunPlan& input_plan, const std::optional<std::string>& restart, MPI_Comm world,
             int rank, bool print_profile, PairMode pair_mode) {
  const bool pair = pair_mode != PairMode::never;
  const Config& c = input_plan.config;
  const fs::path dir = c.output.dir;

  // 2. How it is resolved. A restart places the fine block where the checkpoint had it (a
  //    free-flying body moves it).
  std::optional<CheckpointState> cp;
  if (restart) cp = read_checkpoint_state(*restart, world);
  RunPlan plan = input_plan;
  if (cp && plan.two_level && plan.two_level->block.origin != Index3{cp->block_origin}) {
    BlockGeometry& b = plan.two_level->block;
    b = place_block(b.domain_cells, b.periodic, Index3{cp->block_origin}, b.extent);
  }
  Simulation<T> sim(world, plan);
  RunProfile profile(plan.two_level.has_value());  // where the time goes (app/run_profile.hpp)
  sim.set_profile(&profile);
  const bool free_flight = sim.free_body() != nullptr;
  PeriodAverager averager(c.time.period_steps);
  FlightAverager flight(c.time.period_steps, sim.has_wings() ? sim.body()->state().centre.y() : 0);
  FlightColumns flight_columns;
  if (free_flight)
    flight_columns = {&flight.periods(), plan.free_flight->weight_mN, plan.derived.U_ref,
                      double(c.grid.L_cells)};
  RunState state;
  if (restart) {
    read_checkpoint_levels<T>(*restart, world, sim.checkpoint_levels());
    sim.restore_interface();
    sim.set_step(cp->step);
    averager.restore(cp->periods, cp->open_period);
    if (free_flight) {
      kinematics::BodyState b;
      b.centre = Eigen::Vector3d(cp->body_centre.data());
      b.velocity = Eigen::Vector3d(cp->body_velocity.data());
      body::ForceHistory h;
      h.now = Eigen::Vector3d(cp->body_forces.data());
      h.prev = Eigen::Vector3d(cp->body_forces.data() + 3);
      h.known = cp->body_forces_known;
      h.dv = Eigen::Vector3d(cp->body_velocity_change.data());
      sim.restore_body(b, h);
      flight.restore(cp->flight);
    }
    state.start_step = cp->step;
    if (rank == 0) std::printf("restarted from %s at step %lld\n", restart->c_str(), cp->step);
  } else if (c.flow.initial == InitialFlow::taylor_green) {
    sim.set_equilibrium([&](int x, int y, int z) { return taylor_green(plan, x, y, z); });
  } else {
    sim.set_equilibrium([](int, int, int) { return d3q15::Moments{1.0 / 3, 0, 0, 0}; });
  }

  const double energy_scale = 1.0 / (plan.derived.U_ref * plan.derived.U_ref);
  // The physical constants behind the dimensional values, so that readers need no copy.
  const Dimensional air;
  state.energy_start = sim.kinetic_energy_density() * energy_scale;
  const std::unique_ptr<StepHistory<T>> history =
      sim.has_wings()
          ? make_force_history<T>(plan, sim.body_moves(), averager, free_flight ? &flight : nullptr)
          : make_energy_history<T>(plan, state.energy_start);
  const std::map<std::string, double> attributes{{"Re", c.flow.Re},
                                                 {"U_ref", plan.derived.U_ref},
                                                 {"L_cells", double(c.grid.L_cells)},
                                                 {"period_steps", double(c.time.period_steps)},
                                                 {"tau_fine", plan.derived.tau_fine},
                                                 {"tau_coarse", plan.derived.tau_coarse},
                                                 {"air_rho", air.rho},
                                                 {"air_nu", air.nu},
                                                 {"wing_L_m", air.L},
                                                 {"gravity_G", air.G}};
  const std::string series_path = (dir / history->file_name()).string();
  const std::vector<std::string> columns = history->columns();
  std::unique_ptr<TimeSeriesWriter> series;
  if (rank == 0) {
    if (restart && fs::exists(series_path))
      series = std::make_unique<TimeSeriesWriter>(
          TimeSeriesWriter::reopen(series_path, columns, double(state.start_step)));
    else
      series = std::make_unique<TimeSeriesWriter>(
          series_path, columns, with_model_parameters(attributes, c), run_text_attributes(c));
  }
  if (rank == 0 && restart) write_temporal_xdmf(dir.string(), state.start_step);
  if (!restart) history->start(series.get());

  auto write_fields = [&](long long step) {
    const double begin = MPI_Wtime();
    fs::create_directories(dir / "fields");
    FieldFileInfo info;
    info.step = step;
    info.t_over_T = double(step) / c.time.period_steps;
    info.U_ref = plan.derived.U_ref;
    info.L_cells = c.grid.L_cells;
    if (sim.has_wings()) {
      info.points = sim.body()->at(double(step)).X;
      info.points_part = sim.body()->parts();
    }
    info.text_attributes = run_text_attributes(c);
    info.number_attributes = with_model_parameters(attributes, c);
    char name[64];
    std::snprintf(name, sizeof name, "fields_%08lld.h5", step);
    const double t0 = MPI_Wtime();
    write_field_file<T>((dir / "fields" / name).string(), world, sim.levels(), info);
    const double written = MPI_Wtime() - t0;
    if (rank == 0) {
      write_temporal_xdmf(dir.string(), step);  // fields.xmf: every snapshot so far
      profile.add_field_file(double(fs::file_size(dir / "fields" / name)), written);
    }
    profile.add(RunProfile::fields, MPI_Wtime() - begin);
  };
  CheckpointWriter checkpoints;
  std::string last_checkpoint;  // and the step it holds: the end writes none if this is it
  long long last_checkpoint_step = -1;
  auto checkpoint = [&](long long step) {
    if (step == last_checkpoint_step) return last_checkpoint;
    const double begin = MPI_Wtime();
    CheckpointState cp;
    cp.step = step;
    cp.config_toml = to_toml(c);
    cp.periods = averager.periods();
    cp.open_period = averager.open_sums();
    const auto o = sim.block_origin();
    cp.block_origin = {o[0], o[1], o[2]};
    if (body::FreeBody* b = sim.free_body()) {
      const kinematics::BodyState& s = b->state();
      const body::ForceHistory& h = b->history();
      for (int a = 0; a < 3; ++a) {
        cp.body_centre[a] = s.centre[a];
        cp.body_velocity[a] = s.velocity[a];
        cp.body_forces[a] = h.now[a];
        cp.body_forces[3 + a] = h.prev[a];
        cp.body_velocity_change[a] = h.dv[a];
      }
      cp.body_forces_known = h.known;
      cp.flight = flight.save();
    }
    history->complete(sim, series.get());
    if (series) series->flush();
    const CheckpointWriter::Written w = checkpoints.write<T>(
        dir.string(), world, sim.checkpoint_levels(), cp, c.output.keep_checkpoints);
    if (rank == 0) {
      std::printf("checkpoint  %s: %.1f MiB in %.2f s (to disk in the background)\n",
                  w.path.c_str(), w.bytes / (1 << 20), w.seconds);
      profile.add_checkpoint(w.bytes, w.seconds);
      profile.set_checkpoint_commits(checkpoints.commits(), checkpoints.commit_seconds());
      write_summary(dir, plan, step, averager.periods(), state, profile, flight_columns);
    }
    const std::string& path = w.path;
    last_checkpoint = path;
    last_checkpoint_step = step;
    profile.add(RunProfile::checkpoint, MPI_Wtime() - begin);
    return path;
  };

  // The flow's health: a non-finite population stops the run, saying where; a local Mach
  // number above 0.3 is warned of once.
  bool mach_warned = false;
  auto judge = [&](const FlowHealth& h, long long step) {
    if (!mach_warned && h.finite && h.max_mach() > 0.3) {
      mach_warned = true;
      if (rank == 0)
        std::printf(
            "winglbm: warning: local Mach number %.3f > 0.3 at step %lld (%s): "
            "compressibility errors grow and a blow-up often follows; lower U_ref "
            "(a longer time.period_steps) or refine\n",
            h.max_mach(), step, to_string(h.fastest).c_str());
    }
    if (!h.finite && rank == 0)
      std::fprintf(stderr,
                   "winglbm: error: the run diverged: a non-finite population at step %lld (%s)"
                   "%s\n",
                   step, to_string(h.first_non_finite).c_str(),
                   history->force_finite() ? "" : ", and a non-finite force");
    else if (!history->force_finite() && rank == 0)
      std::fprintf(stderr, "winglbm: error: the run diverged: a non-finite force at step %lld\n",
                   step);
    return h.finite && history->force_finite();
  };
  // As a pass of its own over the populations: before anything is written, and at the end.
  auto flow_is_sound = [&](long long step) {
    return judge(flow_health<T>(sim.levels_as_swept(), world), step);
  };
  // At a progress line the check is taken by the next advance's sweeps as they read each row
  // (no pass of its own; the same answer) and judged after that advance: the state of step
  // `swept_step`. (Should the block shift at the start of that advance, the coarse nodes the
  // check leaves out are one coarse cell off for it; they hold valid values either way.)
  long long swept_step = -1;

  // 3. The time loop.
  profile.start();  // before progress's clock: the profile holds the run's wall_seconds
  Progress progress(state.start_step, plan.derived.total_steps, c.time.period_steps,
                    plan.updates_per_fine_step, c.output.progress_seconds, rank == 0);
  std::signal(SIGTERM, request_stop);
  std::signal(SIGUSR1, request_stop);
  const long long fields_every =
      c.output.fields_every_periods > 0
          ? std::max<long long>(1,
                                std::llround(c.output.fields_every_periods * c.time.period_steps))
          : 0;
  // What is due after the advance from fine step `from` to `to`.
  auto fields_due_between = [&](long long from, long long to) {
    bool due = fields_every > 0 && to / fields_every != from / fields_every;
    for (double t : c.output.fields_at) {  // explicit times, at the first step reaching them
      const long long at = std::llround(t * c.time.period_steps);
      due = due || (from < at && at <= to);
    }
    return due;
  };
  auto checkpoint_due_between = [&](long long from, long long to) {
    const int every = c.output.checkpoint_every_steps;
    return every > 0 && to / every != from / every;
  };
  // Two advances in one pass over the coarse level where the block does not reach
  // (SolverGrid::pair_next_two_steps, bitwise the same): only where nothing between them reads
  // the coarse level. Between them the loop records the forces and nothing else; what turns up
  // there unasked (a signal, a non-finite force, a progress line) waits one advance.
  // Whether a unit of two advances pairs: always, never, or (auto) whichever is faster here,
  // measured in turn (PairChoice). A unit one at a time is the two advances from its start.
  // Units begin only where a pair could (the coarse level canonical): an advance outside a
  // unit (after a progress line's health check, say) leaves the next one to start it.
  const bool may_pair = pair && why_no_coarse_pairs(plan).empty() && !history->reads_levels() &&
                        !std::getenv("WINGLBM_TEST_POISON");
  PairChoice choice(world, pair_mode);
  long long unit_start = -1;  // the step at which the open unit began
  while (sim.step() < plan.derived.total_steps) {
    const long long before = sim.step();
    if (may_pair && !sim.mid_pair()) {
      const long long between = before + sim.fine_steps_per_advance();
      // The second advance of a unit one at a time: nothing to decide.
      const bool in_unit = unit_start >= 0 && before == unit_start + sim.fine_steps_per_advance();
      if (!in_unit) {
        if (choice.unit_open()) choice.end(MPI_Wtime());  // its two advances done
        const bool can_start = sim.can_pair_next() && between < plan.derived.total_steps &&
                               swept_step < 0 && !sim.block_may_shift_soon() &&
                               !fields_due_between(before, between) &&
                               !checkpoint_due_between(before, between);
        unit_start = can_start ? before : -1;
        if (can_start && choice.begin(MPI_Wtime())) sim.pair_next_two_advances();
      }
    }
    try {
      sim.advance();
    } catch (const BlockAtWall& e) {  // raised before the step: the state is whole
      state.stopped = e.what();
      if (rank == 0) std::fprintf(stderr, "winglbm: %s\n", e.what());
      break;
    } catch (const BodyDiverged& e) {
      state.diverged = true;
      state.diverged_step = sim.step();
      if (rank == 0) std::fprintf(stderr, "winglbm: %s\n", e.what());
      break;
    }
    const long long step = sim.step();
    profile.timed(RunProfile::history, [&] { history->record(sim, before, series.get()); });
    if (sim.mid_pair()) {
      ++state.paired_advances;
      continue;
    }
    const bool fields_due = fields_due_between(before, step);
    const bool checkpoint_due = checkpoint_due_between(before, step);
    poison_for_test(sim, before, step);
    // Every rank leaves the loop at the same step: agree on signals, on a non-finite force or
    // energy, and on whether rank 0's progress line is due.
    int local[3] = {stop_requested, history->finite() && std::isfinite(state.energy_start) ? 0 : 1,
                    progress.due() ? 1 : 0};
    int any[3] = {0, 0, 0};
    MPI_Allreduce(local, any, 3, MPI_INT, MPI_MAX, world);
    // The whole flow is checked at every progress line and before anything is written, so
    // a blow-up stops the run within one progress interval and no file holds its state: a
    // progress line's check rides on the next advance's sweeps, any other is a pass now.
    const bool last_step = step >= plan.derived.total_steps;
    const long long measured = std::exchange(swept_step, -1);
    const bool swept_unsound = measured >= 0 && !profile.timed(RunProfile::health, [&] {
      return judge(agreed_health<T>(sim.levels_as_swept(), sim.swept_health(), world), measured);
    });
    if (swept_unsound)
      any[1] = 1;
    else if (any[0] || any[1] || fields_due || checkpoint_due || last_step)
      any[1] = !profile.timed(RunProfile::health, [&] { return flow_is_sound(step); }) || any[1];
    else if (any[2]) {
      sim.measure_health_in_next_advance(health_covers(sim.levels_as_swept()));
      swept_step = step;
    }
    if (any[1]) {
      state.diverged = true;
      state.diverged_step = swept_unsound ? measured : step;
      break;
    }
    if (fields_due) write_fields(step);
    if (checkpoint_due) checkpoint(step);
    // a unit with other work inside is no measure of its mode
    if (fields_due || checkpoint_due || measured >= 0 || any[0] || last_step) choice.discard();
    if (any[0]) {
      state.interrupted = true;
      break;
    }
    if (any[2]) {
      profile.timed(RunProfile::history, [&] {
        progress.report(step, history->progress());
        if (series) series->flush();
      });
    }
  }
  const long long step = sim.step();
  // (A free flight that blew up between the two advances of a pair: the coarse level is
  // half-stepped, and the energy is not taken.)
  state.energy_end = sim.mid_pair() ? std::numeric_limits<double>::quiet_NaN()
                                    : sim.kinetic_energy_density() * energy_scale;
  state.seconds = progress.elapsed_seconds();
  state.pair_mode = may_pair ? pair_mode_name(pair_mode) : "never";
  state.pair_trials = choice.trials();
  state.pair_trial_paired = choice.last_paired_seconds();
  state.pair_trial_single = choice.last_single_seconds();
  state.mlups = progress.mean_mlups(step - state.start_step);

  // 4. What it writes at the end.
  history->complete(sim, series.get());
  if (series) series->flush();
  if (!state.diverged) checkpoint(step);
  profile.timed(RunProfile::checkpoint, [&] { checkpoints.wait(world); });  // on disk before
                                                                            // the run says done
  profile.set_checkpoint_commits(checkpoints.commits(), checkpoints.commit_seconds());
  profile.stop();
  profile.gather_ranks(world);
  if (rank == 0) {
    write_summary(dir, plan, step, averager.periods(), state, profile, flight_columns);
    print_periods(plan, averager.periods(), flight_columns);
    if (sim.body_moves() && plan.two_level) {
      const BlockShiftLog& log = sim.block_shifts();
      std::printf(
          "fine block  followed the body: %lld shifts, %.3f s in all (%.2f %% of the run, "
          "%.1f ms per shift), %lld nodes filled from the coarse level on rank 0%s\n",
          log.shifts, log.seconds, 100 * log.seconds / std::max(state.seconds, 1e-9),
          log.shifts ? 1e3 * log.seconds / log.shifts : 0.0, log.filled_nodes,
          log.delayed ? (", " + std::to_string(log.delayed) +
                         " of them one coarse step late (due within a pair)")
                            .c_str()
                      : "");
    }
    if (plan.two_level) {
      const long long coarse_steps = (step - state.start_step) / 2;
      std::string how = pair ? "" : " (--pair never)";
      if (state.pair_trials > 0) {
        char text[160];
        std::snprintf(text, sizeof text,
                      " (--pair auto: %d trials, the last %.1f ms per advance paired, %.1f one "
                      "at a time)",
                      state.pair_trials, 1e3 * state.pair_trial_paired / 2,
                      1e3 * state.pair_trial_single / 2);  // a unit is two advances
        how = text;
      }
      std::printf(
          "coarse level %lld of %lld coarse steps two per pass over memory away from the block%s\n",
          2 * state.paired_advances, coarse_steps, how.c_str());
    }
    std::printf("%s after %lld steps (t/T = %.4f) in %s, %.1f MLUPS\n",
                state.diverged ? "DIVERGED (non-finite values; the checkpoints are of steps before)"
                : !state.stopped.empty()
                    ? "STOPPED (the body reached the edge), checkpoint written,"
                : state.interrupted ? "interrupted by a signal, checkpoint written,"
                                    : "finished",
                step, double(step) / c.time.period_steps, format_duration(state.seconds).c_str(),
                state.mlups);
    if (print_profile) std::printf("%s", profile.table().c_str());
    std::printf("output in %s: config.toml, %s, summary.json%s%s\n", fs::absolute(dir).c_str(),
                fs::path(series_path).filename().c_str(),
                plan.derived.writes_field_files ? ", fields/" : "",
                last_checkpoint.empty() ? "" : ", checkpoints/");
  }
  return state.diverged || !state.stopped.empty() ? 1 : 0;
}

}  // namespace

int run_command(const RunOptions& options, MPI_Comm world) {
  int rank = 0, size = 1;
  MPI_Comm_rank(world, &rank);
  MPI_Comm_size(world, &size);

  // 1. What the run is.
  RunPlan plan;
  std::optional<std::string> restart;
  try {
    std::vector<std::string> overrides = options.overrides;
    if (!options.out_dir.empty()) overrides.push_back("output.dir=\"" + options.out_dir + "\"");
    const Config config = load_config(options.config_path, overrides);
    if (!options.restart.empty()) {
      if (options.restart == "latest") {
        restart = latest_checkpoint(config.output.dir);
        if (!restart)
          throw ConfigError("--restart latest: no complete checkpoint in " + config.output.dir +
                            "/checkpoints");
      } else {
        restart = options.restart;
      }
      CheckpointState cp;
      try {
        cp = read_checkpoint_state(*restart, world);
      } catch (const std::exception& e) {
        throw ConfigError("--restart " + *restart + ": not a readable winglbm checkpoint (" +
                          e.what() + ")");
      }
      try {
        check_restart_compatible(parse_config(cp.config_toml, *restart), config);
      } catch (const ConfigError& e) {
        throw ConfigError("--restart " + *restart + ": " + e.what());
      }
    }
    plan = plan_run(config, size);
  } catch (const ConfigError& e) {
    if (rank == 0) std::fprintf(stderr, "winglbm: error: %s\n", e.what());
    return 2;
  }
  const fs::path dir = plan.config.output.dir;
  // The output folder's lock (io/run_lock.hpp), held by rank 0 until the run ends; a folder
  // another live run writes to is refused before anything in it is touched.
  std::optional<RunLock> lock;
  int refused = 0;
  if (rank == 0) {
    try {
      fs::create_directories(dir);
      std::string note;
      lock.emplace(dir, note);
      if (!note.empty()) std::printf("winglbm: note: %s\n", note.c_str());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "winglbm: error: %s\n", e.what());
      refused = 1;
    }
  }
  MPI_Bcast(&refused, 1, MPI_INT, 0, world);
  if (refused) return 2;
  if (rank == 0) {
    std::ofstream(dir / "config.toml") << to_toml(plan.config);
    std::printf("%s", describe(plan, estimate_rate_or_assumed(plan)).c_str());
    std::fflush(stdout);
  }
  MPI_Barrier(world);
  return plan.config.lattice.precision == Precision::double_
             ? run_with<double>(plan, restart, world, rank, options.profile, options.pair)
             : run_with<float>(plan, restart, world, rank, options.profile, options.pair);
}

}  // namespace winglbm
