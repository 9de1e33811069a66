#include "winglbm/app/plan.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "winglbm/analysis/coefficients.hpp"
#include "winglbm/app/wing_body.hpp"
#include "winglbm/body/free_body.hpp"
#include "winglbm/io/level_io.hpp"

namespace winglbm {

namespace {

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// The body moves (free, or at a prescribed velocity) and the fine block follows it.
bool block_follows_body(const Config& config) {
  const auto& v = config.body.velocity;
  const bool moving = config.body.free || v[0] != 0 || v[1] != 0 || v[2] != 0;
  return moving && config.grid.follow_body;
}

// The wings' delta supports over one period must stay inside the finest level, one node clear
// of an interface face (its layer is rebuilt from the coarse level) or a wall.
void check_wings_fit(const Config& config, const RunPlan& plan) {
  WingBody body(config);
  const auto bounds = body.support_bounds();
  Index3 lo{0, 0, 0}, hi = plan.domain_nodes;
  if (plan.two_level) {
    lo = plan.two_level->block.origin;
    const Index3 n = plan.two_level->block.fine_nodes();
    for (int a = 0; a < 3; ++a) hi[a] = lo[a] + n[a];
  }
  for (int a = 0; a < 3; ++a) {
    // A block following a moving body lags it by up to one coarse cell and a step's travel.
    const int lag = block_follows_body(config) ? 3 : 0;
    if (bounds[0][a] >= lo[a] + 1 + lag && bounds[1][a] <= hi[a] - 2 - lag) continue;
    const char* axis = "xyz" + a;
    std::ostringstream msg;
    msg << (plan.two_level ? "grid.fine_L = " + num(config.grid.fine_L)
                           : "grid.domain_L = " + num(config.grid.domain_L))
        << ": the wings' delta support spans " << axis[0] << " = [" << bounds[0][a] << ", "
        << bounds[1][a] << "] fine cells over a period, which leaves the "
        << (plan.two_level ? "fine block" : "domain") << " (nodes " << lo[a] + 1 << " .. "
        << hi[a] - 2 << " usable"
        << (lag ? ", 3 fewer on each side for a block that follows a moving body" : "")
        << "); enlarge it or move the body (grid.height_L)";
    throw ConfigError(msg.str());
  }
}

TwoLevelSpec plan_two_level(const Config& config, const Derived& derived, long long w_cells,
                            int ranks) {
  const int L = config.grid.L_cells;
  if (w_cells % 2)
    throw ConfigError("grid.domain_L = " + num(config.grid.domain_L) + ": with a fine block " +
                      "(grid.fine_L > 0) the domain, domain_L * L_cells = " +
                      std::to_string(w_cells) + " fine cells, must be even (whole coarse cells)" +
                      "; change grid.domain_L or grid.L_cells");
  const double d = config.grid.fine_L * L;
  const long long d_cells = std::llround(d);
  if (std::abs(d - double(d_cells)) > 1e-9 || d_cells % 2)
    throw ConfigError("grid.fine_L = " + num(config.grid.fine_L) + ": the fine block side " +
                      "fine_L * L_cells = " + num(d) + " must be an even whole number of fine " +
                      "cells, so that its faces lie on coarse nodes; change grid.fine_L or " +
                      "grid.L_cells");
  if (d_cells < 8)
    throw ConfigError("grid.fine_L = " + num(config.grid.fine_L) + ": the fine block would be " +
                      std::to_string(d_cells) + " fine cells wide; at least 8 (4 coarse cells)");
  std::array<bool, 3> periodic;
  for (int a = 0; a < 3; ++a) periodic[a] = config.boundary.kind[a] == BoundaryKind::periodic;
  const Index3 domain{int(w_cells), int(w_cells), int(w_cells)};
  const Index3 extent{int(d_cells), int(d_cells), int(d_cells)};
  // The body centre (W/2, H, W/2), DESIGN.md section 2; the block origin rounded to even.
  const std::array<double, 3> centre{w_cells / 2.0, config.grid.height_L * L, w_cells / 2.0};
  BlockGeometry block;
  try {
    block = place_block(domain, periodic, centred_origin(centre, extent), extent);
  } catch (const std::invalid_argument& e) {
    throw ConfigError("grid.fine_L = " + num(config.grid.fine_L) +
                      ", grid.height_L = " + num(config.grid.height_L) + ": " + e.what());
  }
  bool any_interface = false;
  for (const auto& f : block.faces)
    any_interface = any_interface || f[0] == FaceKind::interface || f[1] == FaceKind::interface;
  if (!any_interface)
    throw ConfigError("grid.fine_L = " + num(config.grid.fine_L) + ": the fine block covers " +
                      "the whole domain; use grid.fine_L = 0 for one uniform fine level");
  const Index3 requested{config.parallel.ranks[0], config.parallel.ranks[1],
                         config.parallel.ranks[2]};
  TwoLevelSpec spec = make_two_level_spec(block, derived.tau_fine, config.flow.body_force, ranks,
                                          requested, config.lattice.collision);
  spec.coarse.streaming = spec.fine.streaming = config.lattice.streaming;
  return spec;
}

LevelPlan summarise(const std::string& name, const LevelSpec& spec, int spacing,
                    const Index3& origin, int ranks) {
  LevelPlan p;
  p.name = name;
  p.spec = spec;
  p.spacing = spacing;
  p.origin = origin;
  p.cells = std::int64_t(spec.nodes[0]) * spec.nodes[1] * spec.nodes[2];
  p.min_cells_per_rank = p.cells;
  for (int r = 0; r < ranks; ++r) {
    const std::int64_t c =
        box_of(spec.nodes, spec.rank_grid, cart_coords(spec.rank_grid, r)).cells();
    p.min_cells_per_rank = std::min(p.min_cells_per_rank, c);
    p.max_cells_per_rank = std::max(p.max_cells_per_rank, c);
  }
  return p;
}

// Free flight: the body's parameters in lattice units and the room the block has to follow.
FreeFlightPlan plan_free_flight(const Config& c, const RunPlan& plan) {
  FreeFlightPlan f;
  const Dimensional air;
  const double L = c.grid.L_cells, U = plan.derived.U_ref;
  f.N_M = c.body.N_M;
  f.Fr_derived = c.body.Fr == 0;
  // Fr = U_ref / sqrt(G L) with U_ref = Re nu / L for air (paper section 6.3.3).
  f.Fr = f.Fr_derived ? air.U(c.flow.Re) / std::sqrt(air.G * air.L) : c.body.Fr;
  f.mass = f.N_M * L * L * L;
  f.gravity = c.body.gravity ? U * U / (f.Fr * f.Fr * L) : 0.0;
  f.release_step = std::llround(c.body.release_periods * c.time.period_steps);
  f.weight_mN = c.body.gravity ? f.N_M * air.rho * std::pow(air.L, 3) * air.G * 1e3 : 0.0;
  const double centre[3] = {plan.domain_nodes[0] / 2.0, c.grid.height_L * L,
                            plan.domain_nodes[2] / 2.0};
  for (int a = 0; a < 3; ++a) {
    if (c.boundary.kind[a] == BoundaryKind::periodic) {
      f.travel_lo[a] = f.travel_hi[a] = -1;
      continue;
    }
    const double w = plan.domain_nodes[a] - 1;  // cells between the walls
    if (plan.two_level) {
      // The block may come within one coarse cell of a wall (TwoLevelGrid::shift_block), and
      // it lags the body by up to one coarse cell.
      const BlockGeometry& b = plan.two_level->block;
      f.travel_lo[a] = std::max(0.0, double(b.origin[a]) - 2.0);
      f.travel_hi[a] = std::max(0.0, w - double(b.origin[a] + b.extent[a]) - 2.0);
    } else {
      f.travel_lo[a] = centre[a] - 2.0 * L;  // the wings reach about L from the centre
      f.travel_hi[a] = w - centre[a] - 2.0 * L;
    }
  }
  if (plan.two_level) {
    for (int a = 0; a < 3; ++a)
      for (int s = 0; s < 2; ++s)
        if (plan.two_level->block.faces[a][s] == FaceKind::wall)
          throw ConfigError("body.free = true: the fine block (grid.fine_L = " +
                            num(c.grid.fine_L) + ", grid.height_L = " + num(c.grid.height_L) +
                            ") reaches a wall along " + std::string(1, "xyz"[a]) +
                            "; a block that follows the body must start clear of the walls");
  }
  return f;
}

// The falling sphere (case.model = "sphere"): the rigid-body approximation of its internal
// fluid (body/free_body.hpp) integrates (rho_p - rho_f) V_p dV/dt = F_IB + (rho_p - rho_f) V_p g,
// the free body with M = (rho_p/rho_f - 1) V_p (rho_f = 1) and G = g.
FreeFlightPlan plan_falling_sphere(const Config& c, const RunPlan& plan) {
  const SphereSection& s = c.sphere;
  const double d = s.diameter_cells, pi = 3.14159265358979323846;
  FreeFlightPlan f;
  f.N_M = s.density_ratio;
  f.mass = (s.density_ratio - 1) * pi * d * d * d / 6;
  f.gravity = s.gravity_lattice;
  // The fluid one step's direct forcing accelerates is a shell about a cell thick (the
  // explicit coupling goes unstable for D = 8, rho_p/rho_f = 1.5 below m_v = pi D^2 / 2); twice
  // that keeps the step stable at any density ratio, since both scale with D^2.
  f.virtual_mass = 2 * pi * d * d;
  for (int a = 0; a < 3; ++a) {
    if (c.boundary.kind[a] == BoundaryKind::periodic) {
      f.travel_lo[a] = f.travel_hi[a] = -1;
      continue;
    }
    // The delta support, 2 cells beyond the points, stays off the wall nodes.
    const double reach = d / 2 - s.retraction_cells + 3;
    f.travel_lo[a] = std::max(0.0, s.start_D[a] * d - reach);
    f.travel_hi[a] = std::max(0.0, plan.domain_nodes[a] - 1 - s.start_D[a] * d - reach);
  }
  return f;
}

}  // namespace

RunPlan plan_run(const Config& config, int ranks) {
  RunPlan plan;
  plan.config = config;
  plan.ranks = ranks;
  plan.derived = derive(config);
  if (config.case_.model == Model::translating)
    throw ConfigError(
        "case.model = \"translating\": the translating sphere is a verification "
        "test (ctest -L validation, jobs/validate_sphere.sh), not a run of its own "
        "yet; use revolving, flapping or none");
  if (config.body.free && config.body.N_M < body::min_mass_number)
    throw ConfigError("body.N_M = " + num(config.body.N_M) + ": must be at least " +
                      num(body::min_mass_number) +
                      " in free flight (body.free = true); lighter bodies make the explicit "
                      "body-fluid coupling unstable (the wings' added mass, body/free_body.hpp)");
  const double w = config.grid.domain_L * config.grid.L_cells;
  const long long w_cells = std::llround(w);
  if (std::abs(w - double(w_cells)) > 1e-9)
    throw ConfigError("grid.domain_L = " + num(config.grid.domain_L) +
                      ": domain_L * L_cells = " + num(w) + " must be a whole number of cells");
  if (w_cells < 2 || w_cells > 100000)
    throw ConfigError("grid.domain_L = " + num(config.grid.domain_L) + ": the domain would be " +
                      std::to_string(w_cells) + " cells wide; allowed 2 .. 100000");
  for (int a = 0; a < 3; ++a) {
    // The sphere's box is sphere.box_D diameters per axis (checked whole in io/config.cpp).
    const int cells = config.case_.model == Model::sphere
                          ? int(std::lround(config.sphere.box_D[a] * config.sphere.diameter_cells))
                          : int(w_cells);
    // Walls lie on the outermost nodes, so a walled axis has one node more than cells.
    plan.domain_nodes[a] = cells + (config.boundary.kind[a] == BoundaryKind::periodic ? 0 : 1);
  }
  const std::size_t real =
      config.lattice.precision == Precision::double_ ? sizeof(double) : sizeof(float);

  if (config.grid.fine_L > 0) {
    const TwoLevelSpec& t =
        *(plan.two_level = plan_two_level(config, plan.derived, w_cells, ranks));
    plan.levels.push_back(summarise("coarse", t.coarse, 2, {0, 0, 0}, ranks));
    plan.levels.push_back(summarise("fine", t.fine, 1, t.block.origin, ranks));
    plan.updates_per_fine_step = (double(t.block.coarse_cells()) + 2.0 * t.block.fine_cells()) / 2;
    // The most loaded rank: both levels' boxes of that rank (they cover different regions).
    const bool shifts = block_follows_body(config);
    for (int r = 0; r < ranks; ++r) {
      const Box bc = box_of(t.coarse.nodes, t.coarse.rank_grid, cart_coords(t.coarse.rank_grid, r));
      const Box bf = box_of(t.fine.nodes, t.fine.rank_grid, cart_coords(t.fine.rank_grid, r));
      std::size_t bytes = real == sizeof(double) ? TwoLevelGrid<double>::bytes_for(t, bc, bf)
                                                 : TwoLevelGrid<float>::bytes_for(t, bc, bf);
      // In place, a block shift builds the moved fine level in a temporary array
      // (Level::replace_populations): one more fine array while it lasts.
      if (shifts && t.fine.streaming == Streaming::aa)
        bytes += real == sizeof(double) ? Level<double>::bytes_for(t.fine, bf)
                                        : Level<float>::bytes_for(t.fine, bf);
      plan.bytes_per_rank = std::max(plan.bytes_per_rank, bytes);
      plan.field_file_bytes_per_rank =
          std::max({plan.field_file_bytes_per_rank, level_fields_bytes(bc.extent()),
                    level_fields_bytes(bf.extent())});
      plan.max_cells_per_rank = std::max(plan.max_cells_per_rank, bc.cells() + bf.cells());
    }
  } else {
    LevelSpec& level = plan.level;
    for (int a = 0; a < 3; ++a)
      level.periodic[a] = config.boundary.kind[a] == BoundaryKind::periodic;
    level.nodes = plan.domain_nodes;
    level.tau = plan.derived.tau_fine;
    level.collision = config.lattice.collision;
    level.streaming = config.lattice.streaming;
    level.body_force = config.flow.body_force;
    level.rank_grid = choose_rank_grid(ranks, level.nodes, config.parallel.ranks);
    plan.levels.push_back(summarise("fine", level, 1, {0, 0, 0}, ranks));
    plan.updates_per_fine_step = double(plan.levels[0].cells);
    // The most loaded rank: split_lo gives parts of floor or ceil(n / p) nodes.
    Box largest;
    for (int a = 0; a < 3; ++a)
      largest.hi[a] = (level.nodes[a] + level.rank_grid[a] - 1) / level.rank_grid[a];
    plan.max_cells_per_rank = largest.cells();
    plan.bytes_per_rank = real == sizeof(double) ? Level<double>::bytes_for(level, largest)
                                                 : Level<float>::bytes_for(level, largest);
    plan.field_file_bytes_per_rank = level_fields_bytes(largest.extent());
  }
  for (const LevelPlan& l : plan.levels) plan.cells += l.cells;
  if (config.case_.model == Model::revolving || config.case_.model == Model::flapping)
    check_wings_fit(config, plan);
  if (config.body.free) plan.free_flight = plan_free_flight(config, plan);
  if (config.case_.model == Model::sphere) plan.free_flight = plan_falling_sphere(config, plan);
  const Model m = config.case_.model;
  if (m == Model::revolving || m == Model::flapping || m == Model::sphere)
    plan.ib_points = WingBody(config).at(0).size();  // for check's time estimate
  return plan;
}

}  // namespace winglbm
