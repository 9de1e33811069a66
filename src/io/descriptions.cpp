#include "winglbm/io/descriptions.hpp"

#include <map>

#include "winglbm_version.hpp"

namespace winglbm {

namespace {

const std::string kDimensionless = "1 (dimensionless)";
const std::string kLength = "lattice: fine cells (dx = 1)";
const std::string kVelocity = "lattice: dx/dt (fine level)";
const std::string kForce = "lattice: rho dx^4/dt^2 (rho = 1, fine dx = dt = 1)";
const std::string kPower = "lattice: rho dx^5/dt^3 (rho = 1, fine dx = dt = 1)";

// Every dataset name winglbm writes: the time-series columns (forces.h5, history.h5) and the
// field files' datasets share none.
const std::map<std::string, Description>& datasets() {
  static const std::map<std::string, Description> table{
      {"step", {"fine time steps", "fine-level time step"}},
      {"t_over_T", {kDimensionless, "time over the period T"}},
      {"Fx", {kForce, "fluid force on the body, x (eq. A.20)"}},
      {"Fy", {kForce, "fluid force on the body, y (eq. A.20)"}},
      {"Fz", {kForce, "fluid force on the body, z: lift (eq. A.20)"}},
      {"P", {kPower, "aerodynamic power (eq. A.21)"}},
      {"P_rel", {kPower, "aerodynamic power relative to the body"}},
      {"CL", {kDimensionless, "lift coefficient C_L (eq. 10)"}},
      {"CT", {kDimensionless, "thrust coefficient C_T (eq. 10)"}},
      {"CP", {kDimensionless, "power coefficient C_P (eq. 11)"}},
      {"rms_slip", {kVelocity, "rms slip velocity over the immersed-boundary points"}},
      {"kinetic_energy", {kDimensionless, "mean kinetic energy density over U_ref^2"}},
      {"body_x", {kLength, "body centre x"}},
      {"body_y", {kLength, "body centre y"}},
      {"body_z", {kLength, "body centre z"}},
      {"body_vx", {kVelocity, "body velocity x"}},
      {"body_vy", {kVelocity, "body velocity y"}},
      {"body_vz", {kVelocity, "body velocity z"}},
      {"u", {kVelocity, "flow velocity (x, y, z components; units of the lattice speed c)"}},
      {"p", {"lattice: rho dx^2/dt^2 (rho = 1, fine dx = dt = 1)", "pressure (eq. A.5)"}},
      {"Q", {"lattice: fine dt^-2", "Q criterion (eq. 13)"}},
      {"x", {kLength, "node x in the domain"}},
      {"y", {kLength, "node y in the domain"}},
      {"z", {kLength, "node z in the domain"}},
      {"xc", {kLength, "cell-centre x in the domain"}},
      {"yc", {kLength, "cell-centre y in the domain"}},
      {"zc", {kLength, "cell-centre z in the domain"}},
      {"component", {kDimensionless, "vector component: 0 x, 1 y, 2 z"}},
      {"vtkGhostType",
       {kDimensionless, "VTK ghost flag per cell: 32 hidden (under the fine block), 0 shown"}},
      {"points", {kLength, "immersed-boundary point positions (x, y, z)"}},
      {"point", {kDimensionless, "immersed-boundary point index"}},
      {"points_part",
       {kDimensionless, "body part of a point: 0 wing 1, 1 wing 2, 2 body, 3 sphere"}},
  };
  return table;
}

Description lookup(const std::string& name) {
  const auto it = datasets().find(name);
  return it != datasets().end() ? it->second : Description{"unknown", name};
}

}  // namespace

Description describe_column(const std::string& name) { return lookup(name); }

Description describe_field(const std::string& name) { return lookup(name); }

const char* code_version() { return WINGLBM_CODE_VERSION; }

std::map<std::string, std::string> run_text_attributes(const Config& c) {
  return {{"case", c.case_.name},
          {"model", to_string(c.case_.model)},
          {"code_version", code_version()},
          {"config", to_toml(c)}};
}

std::map<std::string, double> model_parameters(const Config& c) {
  std::map<std::string, double> p{{"Re", c.flow.Re}};
  if (c.case_.model == Model::revolving) p["alpha_deg"] = c.revolving.alpha_deg;
  if (c.case_.model == Model::flapping) {
    p["alpha_m_deg"] = c.flapping.alpha_m_deg;
    p["theta_m_deg"] = c.flapping.theta_m_deg;
    p["gamma_deg"] = c.flapping.gamma_deg;
  }
  return p;
}

}  // namespace winglbm
