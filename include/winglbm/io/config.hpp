// The resolved input of a run: every key of DESIGN.md section 5 with its default, after the
// TOML file and the --set overrides have been merged and checked. Nothing here allocates
// field memory, so every rank can parse and validate before the solver exists.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "winglbm/collision/spec.hpp"
#include "winglbm/common/error.hpp"
#include "winglbm/lbm/streaming.hpp"

namespace winglbm {

enum class Model { revolving, flapping, translating, sphere, none };
enum class BoundaryKind { periodic, wall };
enum class Precision { double_, float_ };
enum class InitialFlow { rest, taylor_green };

struct CaseSection {
  std::string name = "winglbm";
  Model model = Model::revolving;
};

struct FlowSection {
  double Re = 100.0;
  InitialFlow initial = InitialFlow::rest;
  // Uniform body force in fine-lattice units (acceleration per fine step), used by
  // verification cases such as plane Poiseuille flow; zero for the paper's cases.
  std::array<double, 3> body_force{0.0, 0.0, 0.0};
};

struct GridSection {
  int L_cells = 20;         // wing side L in fine cells
  double domain_L = 12.0;   // W / L
  double fine_L = 3.0;      // D / L (0: no fine block, one uniform level)
  double height_L = 6.0;    // H / L, body-centre height above the bottom wall
  bool follow_body = true;  // a moving body takes the fine block with it
};

struct TimeSection {
  int period_steps = 1000;  // T in fine steps
  double periods = 1.0;     // how long to run, in periods (a float)
};

struct RevolvingSection {
  double alpha_deg = 45.0;  // alpha_r
};

struct FlappingSection {
  double alpha_m_deg = 90.0;
  double theta_m_deg = 45.0;
  double gamma_deg = 90.0;
};

// Free flight (paper section 3.2): the body translates under the aerodynamic force and
// gravity. N_M = M / (rho L^3); Fr = U_ref / sqrt(G L), 0 for the value of air and a wing of
// L = 18.1 mm at this Re (paper section 6.3.3); the body is held until release_periods.
struct BodySection {
  bool free = false;
  double N_M = 10.0;
  bool gravity = true;
  double Fr = 0.0;
  double release_periods = 0.0;
  // A body that is not free may translate at this constant velocity (units of U_ref): forward
  // flight at a prescribed speed, and the test of a block that follows a moving body.
  std::array<double, 3> velocity{0.0, 0.0, 0.0};
};

// A rigid sphere falling freely under gravity (case.model = "sphere"), the verification of
// free flight against the standard drag curve (body/free_body.hpp has its equation). Lengths in
// units of the diameter D; the viscosity follows from the Galileo number
//   Ga = U_g D / nu,   U_g = sqrt((rho_p / rho_f - 1) g D),
// and g in lattice units, which sets the velocity scale U_g (and so the Mach number).
struct SphereSection {
  double diameter_cells = 12.0;                  // D, fine cells (the hydrodynamic diameter)
  double density_ratio = 2.0;                    // rho_p / rho_f
  double retraction_cells = 0.0;                 // the points lie on the sphere of diameter D - 2 r
  double galileo = 30.0;                         // Ga
  double gravity_lattice = 1e-4;                 // g, fine cells per fine step squared, along -y
  std::array<double, 3> box_D{6.0, 12.0, 6.0};   // the domain's cells per axis over D
  std::array<double, 3> start_D{3.0, 9.0, 3.0};  // the centre at t = 0, from node 0, over D
};

struct IbSection {
  int iterations = 5;
  bool body_points = true;
  // Cells the wing's free edges (leading, trailing, tip) are pulled in: the points partition
  // the smaller square (ib/lagrangian_points.hpp); 0, the paper's, by default.
  double retraction_cells = 0.0;
};

struct OutputSection {
  std::string dir = "output";
  int forces_every_steps = 1;
  double fields_every_periods = 1.0;
  std::vector<double> fields_at;   // extra field files at these t/T
  int checkpoint_every_steps = 0;  // 0: only at the end of the run
  int keep_checkpoints = 2;
  double progress_seconds = 5.0;
};

struct ParallelSection {
  std::array<int, 3> ranks{0, 0, 0};  // 0 in a component: chosen by MPI_Dims_create
};

// Domain faces: x periodic and y, z walls is the paper's domain (DESIGN.md section 2);
// verification cases change them.
struct BoundarySection {
  std::array<BoundaryKind, 3> kind{BoundaryKind::periodic, BoundaryKind::wall, BoundaryKind::wall};
};

// collision: "bgk" (the paper's), "trt", "mrt" or "bgk_bulk" (BGK with a raised bulk viscosity),
// with the parameters of collision/spec.hpp
// (trt_magic, bulk_viscosity_ratio, ghost_rate, energy_flux_rate); keys the chosen operator
// does not use are kept but have no effect.
struct LatticeSection {
  Precision precision = Precision::double_;
  CollisionSpec collision;
  Streaming streaming = Streaming::aa;  // one population array in place; "two_array": two
};

struct Config {
  CaseSection case_;
  FlowSection flow;
  GridSection grid;
  TimeSection time;
  RevolvingSection revolving;
  FlappingSection flapping;
  BodySection body;
  SphereSection sphere;
  IbSection ib;
  OutputSection output;
  ParallelSection parallel;
  BoundarySection boundary;
  LatticeSection lattice;
};

// Parses TOML text (`source_name` is used in messages), applies the overrides
// ("section.key=value", value in TOML syntax, strings may be unquoted) in order, and checks
// every key: unknown section or key, wrong type, value out of range. Throws ConfigError.
Config parse_config(const std::string& toml_text, const std::string& source_name,
                    const std::vector<std::string>& overrides = {});

// Reads the file and calls parse_config; a missing or unreadable file is a ConfigError.
Config load_config(const std::string& path, const std::vector<std::string>& overrides = {});

// The resolved configuration written back as TOML (every key, defaults included), for the
// run directory and for checkpoints. parse_config(to_toml(c)) == c.
std::string to_toml(const Config& config);

const char* to_string(Model m);
const char* to_string(BoundaryKind b);
const char* to_string(Precision p);
const char* to_string(InitialFlow f);
const char* to_string(CollisionKind k);
const char* to_string(Streaming s);

}  // namespace winglbm
