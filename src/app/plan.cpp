#include "winglbm/app/plan.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "winglbm/analysis/coefficients.hpp"
#include "winglbm/app/wing_body.hpp"
#include "winglbm/body/free_body.hpp"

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

// The box of the rank at Cartesian coordinates c (as Decomposition::box_of).
Box box_of(const LevelSpec& s, const Index3& c) {
  Box b;
  for (int a = 0; a < 3; ++a) {
    b.lo[a] = split_lo(s.nodes[a], s.rank_grid[a], c[a]);
    b.hi[a] = split_lo(s.nodes[a], s.rank_grid[a], c[a] + 1);
  }
  return b;
}

// MPI_Cart_create without reordering numbers ranks row-major (last coordinate fastest).
Index3 cart_coords(const Index3& dims, int rank) {
  return {rank / (dims[1] * dims[2]), (rank / dims[2]) % dims[1], rank % dims[2]};
}

// Along one axis, how many of [lo, hi) satisfy `keep`.
template <class Keep>
std::int64_t count_axis(int lo, int hi, Keep keep) {
  std::int64_t n = 0;
  for (int i = lo; i < hi; ++i) n += keep(i);
  return n;
}

// Fine interface nodes and restricted coarse nodes in the given boxes (interface memory).
std::int64_t interface_nodes_in(const BlockGeometry& g, const Box& fine) {
  const Index3 n = g.fine_nodes();
  std::int64_t inner = 1;
  for (int a = 0; a < 3; ++a)
    inner *= count_axis(fine.lo[a], fine.hi[a], [&](int q) {
      return !(g.faces[a][0] == FaceKind::interface && q == 0) &&
             !(g.faces[a][1] == FaceKind::interface && q == n[a] - 1);
    });
  return fine.cells() - inner;
}

// Restricted coarse nodes in the box, and (deep = true) those of them whose neighbours are all
// restricted too (or beyond a wall): both sets are tensor products of per-axis sets.
std::int64_t restricted_nodes_in(const BlockGeometry& g, const Box& coarse, bool deep = false) {
  const Index3 n = g.fine_nodes(), nc = g.coarse_nodes();
  std::int64_t r = 1;
  for (int a = 0; a < 3; ++a) {
    auto restricted = [&](int c) {
      if (g.periodic[a]) c = (c + nc[a]) % nc[a];
      if (c < 0 || c >= nc[a]) return deep;  // beyond a wall: no neighbour to stream to
      const int q = g.fine_index(a, 2 * c);
      return q >= 0 && !(g.faces[a][0] == FaceKind::interface && q == 0) &&
             !(g.faces[a][1] == FaceKind::interface && q == n[a] - 1);
    };
    r *= count_axis(coarse.lo[a], coarse.hi[a], [&](int c) {
      return restricted(c) && (!deep || (restricted(c - 1) && restricted(c + 1)));
    });
  }
  return r;
}

const char* face_name(FaceKind k) {
  return k == FaceKind::periodic ? "periodic" : k == FaceKind::wall ? "wall" : "interface";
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
    const auto& v = config.body.velocity;
    const bool moving = config.body.free || v[0] != 0 || v[1] != 0 || v[2] != 0;
    const int lag = moving && config.grid.follow_body ? 3 : 0;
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
  return make_two_level_spec(block, derived.tau_fine, config.flow.body_force, ranks, requested,
                             config.lattice.collision);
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
    const std::int64_t c = box_of(spec, cart_coords(spec.rank_grid, r)).cells();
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
    // The most loaded rank: both levels' boxes of that rank (they cover different regions),
    // two copies of the populations each, and the interface buffers: per fine interface node
    // three time levels of 15 doubles, up to 16 stencil entries and as many received coarse
    // nodes; per restricted coarse node one received fine node; per border node the 27
    // filter shares (partial sum and weight) of its stencil's ~12 fine nodes (offset and
    // share range each), its partial sum accumulated in double and sent and received, 16
    // values each (padded for SIMD).
    for (int r = 0; r < ranks; ++r) {
      const Box bc = box_of(t.coarse, cart_coords(t.coarse.rank_grid, r));
      const Box bf = box_of(t.fine, cart_coords(t.fine.rank_grid, r));
      const Index3 nc{bc.size(0), bc.size(1), bc.size(2)}, nf{bf.size(0), bf.size(1), bf.size(2)};
      const std::int64_t restricted = restricted_nodes_in(t.block, bc);
      const std::int64_t border = restricted - restricted_nodes_in(t.block, bc, true);
      const std::size_t interface =
          std::size_t(interface_nodes_in(t.block, bf)) * (3 * 15 * 8 + 16 * 16 + 16 * 15 * real) +
          std::size_t(restricted) * (15 * real + 8) * 2 +
          std::size_t(border) * (27 * 16 + 12 * 16 + 16 * 8 + 16 * real * 2);
      plan.bytes_per_rank = std::max(
          plan.bytes_per_rank, 2 * field_bytes(nc, real) + 2 * field_bytes(nf, real) + interface);
      plan.max_cells_per_rank = std::max(plan.max_cells_per_rank, bc.cells() + bf.cells());
    }
  } else {
    LevelSpec& level = plan.level;
    for (int a = 0; a < 3; ++a)
      level.periodic[a] = config.boundary.kind[a] == BoundaryKind::periodic;
    level.nodes = plan.domain_nodes;
    level.tau = plan.derived.tau_fine;
    level.collision = config.lattice.collision;
    level.body_force = config.flow.body_force;
    level.rank_grid = choose_rank_grid(ranks, level.nodes, config.parallel.ranks);
    plan.levels.push_back(summarise("fine", level, 1, {0, 0, 0}, ranks));
    plan.updates_per_fine_step = double(plan.levels[0].cells);
    Index3 largest{0, 0, 0};  // split_lo gives parts of floor or ceil(n / p) nodes
    for (int a = 0; a < 3; ++a)
      largest[a] = (level.nodes[a] + level.rank_grid[a] - 1) / level.rank_grid[a];
    plan.max_cells_per_rank = std::int64_t(largest[0]) * largest[1] * largest[2];
    plan.bytes_per_rank = 2 * field_bytes(largest, real);
  }
  for (const LevelPlan& l : plan.levels) plan.cells += l.cells;
  if (config.case_.model == Model::revolving || config.case_.model == Model::flapping)
    check_wings_fit(config, plan);
  if (config.body.free) plan.free_flight = plan_free_flight(config, plan);
  if (config.case_.model == Model::sphere) plan.free_flight = plan_falling_sphere(config, plan);
  return plan;
}

namespace {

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

}  // namespace

// The per-rank rate check's time estimates assume: lattice updates per second measured for a
// two-level run with wings on one core of a 2-core laptop (jobs/bench_local.sh gives the
// kernel alone).
constexpr double assumed_updates_per_rank_second = 15e6;

std::string describe(const RunPlan& p) {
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
  if (p.two_level)
    s << "updates     " << 2 * p.updates_per_fine_step
      << " lattice updates per coarse step (coarse nodes + 2 x fine nodes)\n";
  s << "ranks       " << p.ranks << ", most loaded rank " << p.max_cells_per_rank
    << " nodes of all levels\n"
    << "memory      " << double(p.bytes_per_rank) / (1 << 20) << " MiB per rank ("
    << double(p.bytes_per_rank) * p.ranks / (1 << 30) << " GiB in all), precision "
    << to_string(c.lattice.precision) << "\n";
  // Time: the whole run's lattice updates at the assumed per-rank rate.
  const double updates = p.updates_per_fine_step * double(d.total_steps);
  const double rate = assumed_updates_per_rank_second;
  s << "work        " << updates / 1e9 << " G lattice updates: about " << updates / rate / 3600.0
    << " core-hours, " << updates / rate / p.ranks / 3600.0 << " h on " << p.ranks << " ranks at "
    << rate / 1e6 << " MLUPS per rank\n"
    << "output dir  " << c.output.dir << "\n";
  for (const std::string& w : d.warnings) s << "warning     " << w << "\n";
  return s.str();
}

namespace {

std::string json_string(const std::string& v) {
  std::string out = "\"";
  for (const char ch : v) {
    const unsigned char u = static_cast<unsigned char>(ch);
    if (ch == '"' || ch == '\\') {
      out += '\\';
      out += ch;
    } else if (u < 0x20) {
      char code[8];
      std::snprintf(code, sizeof code, "\\u%04x", u);
      out += code;
    } else {
      out += ch;
    }
  }
  return out + "\"";
}

std::string json_index(const Index3& v) {
  return "[" + std::to_string(v[0]) + ", " + std::to_string(v[1]) + ", " + std::to_string(v[2]) +
         "]";
}

}  // namespace

std::string describe_json(const RunPlan& p) {
  const Config& c = p.config;
  const Derived& d = p.derived;
  const double updates = p.updates_per_fine_step * double(d.total_steps);
  const double rate = assumed_updates_per_rank_second;
  std::ostringstream s;
  s.precision(17);
  s << "{\n  \"case\": " << json_string(c.case_.name)
    << ",\n  \"model\": " << json_string(to_string(c.case_.model)) << ",\n  \"Re\": " << c.flow.Re
    << ",\n  \"U_ref\": " << d.U_ref << ",\n  \"nu\": " << d.nu << ",\n  \"mach\": " << d.mach
    << ",\n  \"tau_fine\": " << d.tau_fine << ",\n  \"tau_coarse\": " << d.tau_coarse
    << ",\n  \"collision\": " << json_string(to_string(c.lattice.collision.kind))
    << ",\n  \"trt_magic\": " << c.lattice.collision.trt_magic
    << ",\n  \"bulk_viscosity_ratio\": " << c.lattice.collision.bulk_viscosity_ratio
    << ",\n  \"ghost_rate\": " << c.lattice.collision.ghost_rate
    << ",\n  \"energy_flux_rate\": " << c.lattice.collision.energy_flux_rate
    << ",\n  \"period_steps\": " << c.time.period_steps << ",\n  \"periods\": " << c.time.periods
    << ",\n  \"total_steps\": " << d.total_steps
    << ",\n  \"two_level\": " << (p.two_level ? "true" : "false") << ",\n  \"levels\": [";
  for (std::size_t k = 0; k < p.levels.size(); ++k) {
    const LevelPlan& l = p.levels[k];
    s << (k ? ",\n" : "\n") << "    {\"name\": " << json_string(l.name)
      << ", \"nodes\": " << json_index(l.spec.nodes) << ", \"cells\": " << l.cells
      << ", \"spacing\": " << l.spacing << ", \"origin\": " << json_index(l.origin)
      << ", \"rank_grid\": " << json_index(l.spec.rank_grid)
      << ", \"min_nodes_per_rank\": " << l.min_cells_per_rank
      << ", \"max_nodes_per_rank\": " << l.max_cells_per_rank << "}";
  }
  s << "\n  ],\n  \"updates_per_fine_step\": " << p.updates_per_fine_step
    << ",\n  \"ranks\": " << p.ranks << ",\n  \"max_nodes_per_rank\": " << p.max_cells_per_rank
    << ",\n  \"bytes_per_rank\": " << p.bytes_per_rank
    << ",\n  \"mib_per_rank\": " << double(p.bytes_per_rank) / (1 << 20)
    << ",\n  \"precision\": " << json_string(to_string(c.lattice.precision))
    << ",\n  \"total_updates\": " << updates << ",\n  \"assumed_mlups_per_rank\": " << rate / 1e6
    << ",\n  \"core_hours\": " << updates / rate / 3600.0
    << ",\n  \"hours\": " << updates / rate / p.ranks / 3600.0
    << ",\n  \"output_dir\": " << json_string(c.output.dir) << ",\n  \"warnings\": [";
  for (std::size_t k = 0; k < d.warnings.size(); ++k)
    s << (k ? ", " : "") << json_string(d.warnings[k]);
  s << "]\n}\n";
  return s.str();
}

}  // namespace winglbm
