// `winglbm check` and the start of a run: the plan as text for a reader and as JSON for
// scripts (jobs/slurm_sizing.py).
#include <sstream>
#include <string>
#include <vector>

#include "winglbm/app/plan.hpp"
#include "winglbm/io/json.hpp"

namespace winglbm {

std::string why_no_coarse_pairs(const RunPlan& p) {
  const Config& c = p.config;
  if (!p.two_level) return "one level";
  if (c.lattice.streaming != Streaming::aa) return "two-array streaming";
  if (c.case_.model == Model::none) return "the energy history reads the levels every step";
  for (const LevelPlan& l : p.levels) {
    if (l.name != "coarse") continue;
    const LevelSpec& v = l.spec;
    if (v.rank_grid[0] != 1)
      return "the coarse level's ranks split x (parallel.ranks = [1, py, pz] splits y and z only)";
    if (v.nodes[1] / v.rank_grid[1] < 4 || v.nodes[2] / v.rank_grid[2] < 4)
      return "fewer than 4 coarse rows or planes per rank";
  }
  return "";
}

bool block_follows_body(const RunPlan& p) {
  const auto& v = p.config.body.velocity;
  const bool moves = p.free_flight.has_value() || v[0] != 0 || v[1] != 0 || v[2] != 0;
  return p.two_level.has_value() && moves && p.config.grid.follow_body;
}

namespace {

const char* face_name(FaceKind k) {
  return k == FaceKind::periodic ? "periodic" : k == FaceKind::wall ? "wall" : "interface";
}

// The collision operator and the relaxation times of its moment groups on each level.
std::string describe_collision(const CollisionSpec& c, const Derived& d, bool two_level) {
  std::ostringstream s;
  s.precision(6);
  const RelaxationTimes f = relaxation_times(c, d.tau_fine), k = relaxation_times(c, d.tau_coarse);
  s << "collision   " << to_string(c.kind);
  if (c.kind == CollisionKind::bgk) return s.str() + " (the paper's, eq. A.3)\n";
  if (c.kind == CollisionKind::trt) {
    s << ", Lambda = " << c.trt_magic << ": tau- (odd moments) = " << f.flux;
    if (two_level) s << " fine, " << k.flux << " coarse";
  } else {
    s << ": bulk viscosity zeta = " << 2.0 / 9.0 * (f.bulk - 0.5) << " = " << c.bulk_viscosity_ratio
      << " x BGK's 2 nu / 3; tau_e = " << f.bulk;
    if (two_level) s << " fine, " << k.bulk << " coarse";
    if (c.kind == CollisionKind::bgk_bulk)
      s << "; every other moment at BGK's tau (the paper's shear)";
    else
      s << "; rates: ghost (epsilon, m_xyz) " << c.ghost_rate << ", energy flux (q) "
        << c.energy_flux_rate;
  }
  return s.str() + "\n";
}

// How far the body may travel along each axis, in units `unit` of `length` fine cells.
std::string travel(const FreeFlightPlan& f, double length, const char* unit) {
  std::ostringstream s;
  const char* axis = "xyz";
  for (int a = 0; a < 3; ++a) {
    s << (a ? "," : "") << " " << axis[a];
    if (f.travel_lo[a] < 0)
      s << " without limit (periodic)";
    else
      s << " -" << f.travel_lo[a] / length << " " << unit << " .. +" << f.travel_hi[a] / length
        << " " << unit;
  }
  return s.str();
}

// The run's wall time: its lattice updates over the ranks' rate, plus the immersed boundary's
// forcing of every fine step (a collective: the same wall time for every rank).
struct RunTime {
  double updates = 0, hours = 0, ib_hours = 0;
};

RunTime run_time(const RunPlan& p, const EstimateRate& r) {
  RunTime t;
  t.updates = p.updates_per_fine_step * double(p.derived.total_steps);
  t.ib_hours = r.ib_seconds_per_fine_step * double(p.derived.total_steps) / 3600.0;
  t.hours = t.updates / (r.updates_per_rank_second * p.ranks) / 3600.0 + t.ib_hours;
  return t;
}

bool writes_fields(const RunPlan& p) { return p.derived.writes_field_files; }

// The most a rank holds: the plan's memory, and a field file's buffers while one is written.
std::size_t peak_bytes_per_rank(const RunPlan& p) {
  return p.bytes_per_rank + (writes_fields(p) ? p.field_file_bytes_per_rank : 0);
}

}  // namespace

std::string describe(const RunPlan& p, const EstimateRate& r) {
  const Config& c = p.config;
  const Derived& d = p.derived;
  std::ostringstream s;
  s.precision(6);
  s << "case        " << c.case_.name << " (model " << to_string(c.case_.model) << ")\n"
    << "flow        " << (c.case_.model == Model::sphere ? "Ga" : "Re") << " = "
    << (c.case_.model == Model::sphere ? c.sphere.galileo : c.flow.Re) << ", U_ref = " << d.U_ref
    << " (lattice units)"
    << ", nu = " << d.nu << ", Mach = U_ref*sqrt(3) = " << d.mach << "\n"
    << "relaxation  tau_fine = " << d.tau_fine << ", tau_coarse = " << d.tau_coarse << "\n"
    << describe_collision(c.lattice.collision, d, p.two_level.has_value())
    << "time        T = " << c.time.period_steps << " steps, " << c.time.periods
    << " periods = " << d.total_steps << " steps";
  if (p.two_level) s << " (" << (d.total_steps + 1) / 2 << " coarse steps of 2 fine steps)";
  s << "\n";
  for (const LevelPlan& l : p.levels) {
    const LevelSpec& v = l.spec;
    s << "level       " << l.name << ": " << v.nodes[0] << " x " << v.nodes[1] << " x "
      << v.nodes[2] << " = " << l.cells << " nodes, spacing " << l.spacing;
    if (p.two_level && l.name == "fine")
      s << ", origin (" << l.origin[0] << ", " << l.origin[1] << ", " << l.origin[2] << ")";
    s << ", faces";
    const char* axis = "xyz";
    for (int a = 0; a < 3; ++a) {
      const FaceKind lo = v.face(a, 0), hi = v.face(a, 1);
      s << " " << axis[a] << " " << face_name(lo);
      if (hi != lo) s << "/" << face_name(hi);
    }
    s << "\n            split " << v.rank_grid[0] << " x " << v.rank_grid[1] << " x "
      << v.rank_grid[2] << " over " << p.ranks << " ranks, " << l.min_cells_per_rank << " .. "
      << l.max_cells_per_rank << " nodes per rank\n";
  }
  if (p.free_flight && c.case_.model == Model::sphere) {
    const FreeFlightPlan& f = *p.free_flight;
    const SphereSection& sp = c.sphere;
    s << "sphere      D = " << sp.diameter_cells << " cells (points at D - 2 x "
      << sp.retraction_cells << "), rho_p/rho_f = " << sp.density_ratio << ", Ga = " << sp.galileo
      << ", g = " << sp.gravity_lattice << ", U_g = sqrt((rho_p/rho_f - 1) g D) = " << d.U_ref
      << "\n            M - m_f = " << f.mass << " (rigid internal fluid), start (" << sp.start_D[0]
      << ", " << sp.start_D[1] << ", " << sp.start_D[2] << ") D; it may travel"
      << travel(f, sp.diameter_cells, "D") << " before its delta support reaches a wall\n";
  } else if (p.free_flight) {
    const FreeFlightPlan& f = *p.free_flight;
    const double L = c.grid.L_cells;
    s << "free flight N_M = " << f.N_M << ", Fr = " << f.Fr
      << (f.Fr_derived ? " (air, L = 18.1 mm, at this Re)" : "") << ": M = " << f.mass
      << ", G = " << f.gravity << " (lattice units), weight M G = " << f.weight_mN
      << " mN; released at step " << f.release_step << "\n            the body may travel"
      << travel(f, L, "L");
    s << (p.two_level ? " before the fine block reaches a wall\n"
                      : " before the wings reach a wall\n");
  }
  if (p.two_level) {
    s << "updates     " << 2 * p.updates_per_fine_step
      << " lattice updates per coarse step (coarse nodes + 2 x fine nodes)\n";
    const std::string no = why_no_coarse_pairs(p);
    s << "pairs       "
      << (no.empty() ? "the coarse level two steps per pass over memory away from the block, "
                       "where nothing reads it between them and where that is the faster (run "
                       "--pair auto, the default; always; never)\n"
                     : "none, one coarse step per pass: " + no + "\n");
  }
  s << "ranks       " << p.ranks << ", most loaded rank " << p.max_cells_per_rank
    << " nodes of all levels\n"
    << "memory      " << double(p.bytes_per_rank) / (1 << 20) << " MiB per rank ("
    << double(p.bytes_per_rank) * p.ranks / (1 << 30) << " GiB in all), precision "
    << to_string(c.lattice.precision) << ", streaming " << to_string(c.lattice.streaming)
    << (c.lattice.streaming == Streaming::aa ? " (one population array)\n"
                                             : " (two population arrays)\n");
  s << "            + " << double(p.field_file_bytes_per_rank) / (1 << 20)
    << " MiB per rank while a field file is written (u, p, Q of the largest level's box)"
    << (writes_fields(p) ? "\n"
                         : ": none in this run (output.fields_every_periods = 0, no "
                           "output.fields_at within it)\n");
  // Time: the whole run's lattice updates (all levels, every fine step) at the per-rank rate,
  // and the immersed boundary's forcing of every fine step.
  const RunTime t = run_time(p, r);
  s << "work        " << t.updates / 1e9 << " G lattice updates: about " << t.hours * p.ranks
    << " core-hours, " << t.hours << " h on " << p.ranks << " ranks at "
    << r.updates_per_rank_second / 1e6 << " MLUPS per rank";
  if (t.ib_hours > 0) s << " (" << t.ib_hours << " h of it the immersed boundary)";
  s << "\nrate        " << r.source << "\n";
  if (!r.ib_source.empty()) s << "ib time     " << r.ib_source << "\n";
  s << "output dir  " << c.output.dir << "\n";
  for (const std::string& w : d.warnings) s << "warning     " << w << "\n";
  return s.str();
}

std::string describe_json(const RunPlan& p, const EstimateRate& r) {
  const Config& c = p.config;
  const Derived& d = p.derived;
  const RunTime t = run_time(p, r);
  using json::number, json::numbers, json::quote;
  std::vector<std::string> levels;
  for (const LevelPlan& l : p.levels) {
    std::vector<std::string> faces;  // per axis, [low, high] (jobs/scaling_model.py's halo)
    for (int a = 0; a < 3; ++a)
      faces.push_back(json::inline_array(
          {quote(face_name(l.spec.face(a, 0))), quote(face_name(l.spec.face(a, 1)))}));
    levels.push_back(json::Object()
                         .add("name", quote(l.name))
                         .add("nodes", numbers(l.spec.nodes))
                         .add("faces", json::inline_array(faces))
                         .add("cells", number(l.cells))
                         .add("spacing", number(l.spacing))
                         .add("origin", numbers(l.origin))
                         .add("rank_grid", numbers(l.spec.rank_grid))
                         .add("min_nodes_per_rank", number(l.min_cells_per_rank))
                         .add("max_nodes_per_rank", number(l.max_cells_per_rank))
                         .inline_text());
  }
  std::vector<std::string> warnings;
  for (const std::string& w : d.warnings) warnings.push_back(quote(w));
  const CollisionSpec& k = c.lattice.collision;
  return json::Object()
             .add("case", quote(c.case_.name))
             .add("model", quote(to_string(c.case_.model)))
             .add("Re", number(c.flow.Re))
             .add("U_ref", number(d.U_ref))
             .add("nu", number(d.nu))
             .add("mach", number(d.mach))
             .add("tau_fine", number(d.tau_fine))
             .add("tau_coarse", number(d.tau_coarse))
             .add("collision", quote(to_string(k.kind)))
             .add("trt_magic", number(k.trt_magic))
             .add("bulk_viscosity_ratio", number(k.bulk_viscosity_ratio))
             .add("ghost_rate", number(k.ghost_rate))
             .add("energy_flux_rate", number(k.energy_flux_rate))
             .add("period_steps", number(c.time.period_steps))
             .add("periods", number(c.time.periods))
             .add("total_steps", number(d.total_steps))
             .add("two_level", json::boolean(p.two_level.has_value()))
             .add("levels", json::block_array(levels, 1))
             .add("updates_per_fine_step", number(p.updates_per_fine_step))
             .add("ranks", number(p.ranks))
             .add("coarse_pairs", json::boolean(why_no_coarse_pairs(p).empty()))
             .add("max_nodes_per_rank", number(p.max_cells_per_rank))
             .add("bytes_per_rank", number(p.bytes_per_rank))
             .add("mib_per_rank", number(double(p.bytes_per_rank) / (1 << 20)))
             .add("field_file_bytes_per_rank", number(p.field_file_bytes_per_rank))
             .add("peak_mib_per_rank", number(double(peak_bytes_per_rank(p)) / (1 << 20)))
             .add("precision", quote(to_string(c.lattice.precision)))
             .add("total_updates", number(t.updates))
             .add("assumed_mlups_per_rank", number(r.updates_per_rank_second / 1e6))
             .add("rate_calibrated", json::boolean(r.calibrated))
             .add("rate_source", quote(r.source))
             .add("L_cells", number(c.grid.L_cells))
             .add("ib_iterations", number(c.ib.iterations))
             .add("ib_points", number(p.ib_points))
             .add("ib_seconds_per_fine_step", number(r.ib_seconds_per_fine_step))
             .add("ib_source", quote(r.ib_source))
             .add("ib_core_hours", number(t.ib_hours * p.ranks))
             .add("core_hours", number(t.hours * p.ranks))
             .add("hours", number(t.hours))
             .add("output_dir", quote(c.output.dir))
             .add("warnings", json::inline_array(warnings))
             .block_text(0) +
         "\n";
}

}  // namespace winglbm
