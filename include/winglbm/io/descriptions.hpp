// What every dataset winglbm writes means: its `units` and `long_name` attributes, so that a
// file explains itself to h5py, xarray and ParaView. Units say whether a value is in lattice
// units (fine level: dx = dt = 1, rho = 1) or dimensionless.
#pragma once

#include <map>
#include <string>

#include "winglbm/io/config.hpp"

namespace winglbm {

struct Description {
  std::string units;
  std::string long_name;
};

// A time-series column (forces.h5, history.h5) by name. A column this table does not know yet
// gets units "unknown" and its own name as long_name, so a new column never breaks a run.
Description describe_column(const std::string& name);

// A dataset of a field file (u, p, Q, x, y, z, points, ...) by name, with the same fallback.
Description describe_field(const std::string& name);

// The code version compiled in: `git describe --always --dirty` at build time, or the project
// version with "(not a git checkout)" when the sources were not a git checkout.
const char* code_version();

// The root attributes that name a run in each of its files: case, model, code_version and
// config (the resolved input as TOML) as text; Re and the model's parameters (alpha_deg;
// alpha_m_deg, theta_m_deg, gamma_deg) as numbers.
std::map<std::string, std::string> run_text_attributes(const Config& config);
std::map<std::string, double> model_parameters(const Config& config);

}  // namespace winglbm
