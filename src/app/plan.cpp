#include "winglbm/app/plan.hpp"

#include <cmath>
#include <sstream>

namespace winglbm {

namespace {

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

std::size_t field_bytes(const Index3& n, std::size_t real_size) {
  const std::size_t per_line = 64 / real_size;
  const std::size_t row = (std::size_t(n[0]) + 2 + per_line - 1) / per_line * per_line;
  return row * (n[1] + 2) * (n[2] + 2) * d3q15::Q * real_size;
}

}  // namespace

RunPlan plan_run(const Config& config, int ranks) {
  RunPlan plan;
  plan.config = config;
  plan.ranks = ranks;
  plan.derived = derive(config);
  if (config.case_.model != Model::none)
    throw ConfigError(std::string("case.model = \"") + to_string(config.case_.model) +
                      "\": this version of winglbm runs only model \"none\" (a flow without "
                      "wings); the wing models are not available yet");
  if (config.grid.fine_L > 0)
    throw ConfigError("grid.fine_L = " + num(config.grid.fine_L) +
                      ": the fine block is not available yet in this version; set "
                      "grid.fine_L = 0 for one uniform level at the fine spacing");
  const double w = config.grid.domain_L * config.grid.L_cells;
  const long long w_cells = std::llround(w);
  if (std::abs(w - double(w_cells)) > 1e-9)
    throw ConfigError("grid.domain_L = " + num(config.grid.domain_L) +
                      ": domain_L * L_cells = " + num(w) + " must be a whole number of cells");
  if (w_cells < 2 || w_cells > 100000)
    throw ConfigError("grid.domain_L = " + num(config.grid.domain_L) + ": the domain would be " +
                      std::to_string(w_cells) + " cells wide; allowed 2 .. 100000");
  LevelSpec& level = plan.level;
  for (int a = 0; a < 3; ++a) {
    level.periodic[a] = config.boundary.kind[a] == BoundaryKind::periodic;
    // Walls lie on the outermost nodes, so a walled axis has one node more than cells.
    level.nodes[a] = int(w_cells) + (level.periodic[a] ? 0 : 1);
  }
  level.tau = plan.derived.tau_fine;
  level.body_force = config.flow.body_force;
  level.rank_grid = choose_rank_grid(ranks, level.nodes, config.parallel.ranks);
  plan.cells = std::int64_t(level.nodes[0]) * level.nodes[1] * level.nodes[2];
  Index3 largest{0, 0, 0};  // split_lo gives parts of floor or ceil(n / p) nodes
  for (int a = 0; a < 3; ++a)
    largest[a] = (level.nodes[a] + level.rank_grid[a] - 1) / level.rank_grid[a];
  plan.max_cells_per_rank = std::int64_t(largest[0]) * largest[1] * largest[2];
  const std::size_t real =
      config.lattice.precision == Precision::double_ ? sizeof(double) : sizeof(float);
  plan.bytes_per_rank = 2 * field_bytes(largest, real);
  return plan;
}

std::string describe(const RunPlan& p) {
  const Config& c = p.config;
  const Derived& d = p.derived;
  std::ostringstream s;
  s.precision(6);
  s << "case        " << c.case_.name << " (model " << to_string(c.case_.model) << ")\n"
    << "flow        Re = " << c.flow.Re << ", U_ref = " << d.U_ref << " (lattice units)"
    << ", nu = " << d.nu << ", Mach = U_ref*sqrt(3) = " << d.mach << "\n"
    << "relaxation  tau_fine = " << d.tau_fine << ", tau_coarse = " << d.tau_coarse << "\n"
    << "time        T = " << c.time.period_steps << " steps, " << c.time.periods
    << " periods = " << d.total_steps << " steps\n"
    << "level       " << p.level.nodes[0] << " x " << p.level.nodes[1] << " x " << p.level.nodes[2]
    << " = " << p.cells << " nodes, spacing 1 (fine), boundaries x "
    << (p.level.periodic[0] ? "periodic" : "wall") << ", y "
    << (p.level.periodic[1] ? "periodic" : "wall") << ", z "
    << (p.level.periodic[2] ? "periodic" : "wall") << "\n"
    << "ranks       " << p.ranks << " as " << p.level.rank_grid[0] << " x " << p.level.rank_grid[1]
    << " x " << p.level.rank_grid[2] << ", largest box " << p.max_cells_per_rank << " nodes\n"
    << "memory      " << double(p.bytes_per_rank) / (1 << 20) << " MiB per rank ("
    << double(p.bytes_per_rank) * p.ranks / (1 << 30) << " GiB in all), precision "
    << to_string(c.lattice.precision) << "\n";
  for (const std::string& w : d.warnings) s << "warning     " << w << "\n";
  return s.str();
}

}  // namespace winglbm
