// Lattice parameters from Re, L and T (DESIGN.md section 1, the paper's Table 1), and the
// refusal of runs the lattice Boltzmann method cannot do: tau at 1/2 (no viscosity left) and
// Mach numbers where the incompressible model breaks down.
#include "winglbm/app/derived.hpp"

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "winglbm/lattice/units.hpp"

namespace winglbm {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kMachLimit = 0.3;
constexpr double kMachWarning = 0.15;
// llround is undefined beyond long long; no run is anywhere near this many steps.
constexpr double kMaxSteps = 9.0e18;

std::string fmt(double x, int digits = 6) {
  std::ostringstream out;
  out.precision(digits);
  out << x;
  return out.str();
}

// U_ref = speed_factor * L / T: the wing-tip speed omega L of the revolving wing (also the
// scale of the translating and empty cases), or the mean flapping tip speed 4 theta_m L / T.
double speed_factor(const Config& c) {
  if (c.case_.model == Model::flapping) return 4.0 * c.flapping.theta_m_deg * kPi / 180.0;
  return 2.0 * kPi;
}

// The smallest period T in fine steps whose Mach number is at most `mach`.
long long min_period_steps(const Config& c, double mach) {
  return static_cast<long long>(
      std::ceil(speed_factor(c) * c.grid.L_cells * std::sqrt(3.0) / mach));
}

std::string join_lines(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& l : lines) out += (out.empty() ? "" : "\n") + l;
  return out;
}

}  // namespace

Derived derive(const Config& config) {
  const double L = config.grid.L_cells;
  const double T = config.time.period_steps;
  Derived d;
  d.U_ref = speed_factor(config) * L / T;
  d.nu = d.U_ref * L / config.flow.Re;
  if (config.case_.model == Model::sphere) {
    // The falling sphere's scale is the gravitational velocity U_g = sqrt((rho_p/rho_f - 1) g D)
    // and its Reynolds number the Galileo number Ga = U_g D / nu.
    const SphereSection& s = config.sphere;
    d.U_ref = std::sqrt((s.density_ratio - 1) * s.gravity_lattice * s.diameter_cells);
    d.nu = d.U_ref * s.diameter_cells / s.galileo;
  }
  d.tau_fine = tau_fine_of_viscosity(d.nu);
  d.tau_coarse = tau_at_level(d.tau_fine, 2);
  d.mach = d.U_ref * std::sqrt(3.0);  // c_s = 1/sqrt(3)
  const std::string T_with_L =
      config.case_.model == Model::sphere
          ? "sphere.galileo = " + fmt(config.sphere.galileo) +
                " with sphere.gravity_lattice = " + fmt(config.sphere.gravity_lattice) +
                ", sphere.density_ratio = " + fmt(config.sphere.density_ratio) +
                " and sphere.diameter_cells = " + fmt(config.sphere.diameter_cells)
          : "time.period_steps = " + std::to_string(config.time.period_steps) +
                " with grid.L_cells = " + std::to_string(config.grid.L_cells) + " (" +
                to_string(config.case_.model) + ")";

  std::vector<std::string> errors;
  // Written as !(a > b) so that a NaN from a hand-built Config is refused too.
  const bool sphere = config.case_.model == Model::sphere;
  if (sphere && !(d.tau_fine > 0.5 + 1e-12)) {
    errors.push_back(T_with_L + " give tau_fine = " + fmt(d.tau_fine, 12) +
                     ", which must be above 0.5: raise sphere.gravity_lattice or lower "
                     "sphere.galileo");
  } else if (sphere && !(d.mach <= kMachLimit)) {
    errors.push_back(T_with_L + " give U_g = " + fmt(d.U_ref, 4) + " and Mach number " +
                     fmt(d.mach, 4) +
                     ", above the limit 0.3 of the incompressible model: lower "
                     "sphere.gravity_lattice");
  } else if (sphere) {
    if (d.mach > kMachWarning)
      d.warnings.push_back(T_with_L + " give Mach number " + fmt(d.mach, 4) +
                           ", above 0.15: lower sphere.gravity_lattice");
  } else if (!(d.tau_fine > 0.5 + 1e-12)) {
    errors.push_back("flow.Re = " + fmt(config.flow.Re) + " and " + T_with_L +
                     " give tau_fine = " + fmt(d.tau_fine, 12) +
                     ", which must be above 0.5 (no viscosity left): lower flow.Re or "
                     "time.period_steps, or raise grid.L_cells");
  }
  if (!(d.mach <= kMachLimit)) {
    errors.push_back(
        T_with_L + " gives U_ref = " + fmt(d.U_ref, 4) + " and Mach number " + fmt(d.mach, 4) +
        ", above the limit 0.3 of the incompressible model: increase "
        "time.period_steps to at least " +
        std::to_string(min_period_steps(config, kMachLimit)) + " (or lower grid.L_cells)");
  } else if (d.mach > kMachWarning) {
    d.warnings.push_back(T_with_L + " gives Mach number " + fmt(d.mach, 4) +
                         ", above 0.15: compressibility errors grow as Mach^2; "
                         "time.period_steps >= " +
                         std::to_string(min_period_steps(config, kMachWarning)) +
                         " keeps it below 0.15");
  }

  const double steps = config.time.periods * T;
  const std::string periods_with_T =
      "time.periods = " + fmt(config.time.periods) +
      " with time.period_steps = " + std::to_string(config.time.period_steps);
  if (!(steps >= 0.5)) {
    errors.push_back(periods_with_T + " gives " + fmt(steps) +
                     " fine steps, less than one: time.periods must be at least " + fmt(0.5 / T));
  } else if (steps > kMaxSteps) {
    errors.push_back(periods_with_T + " gives " + fmt(steps) + " fine steps, more than " +
                     fmt(kMaxSteps) + ": lower time.periods");
  } else {
    d.total_steps = std::llround(steps);
  }
  d.writes_field_files = config.output.fields_every_periods > 0;
  for (double t : config.output.fields_at) {
    const long long at = std::llround(t * T);
    d.writes_field_files = d.writes_field_files || (at > 0 && at <= d.total_steps);
  }

  if (!errors.empty()) throw ConfigError(join_lines(errors));
  return d;
}

}  // namespace winglbm
