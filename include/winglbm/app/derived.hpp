// Quantities derived from the input (DESIGN.md section 1), in fine-lattice units
// (dx = dt = 1, c = 1) unless the name says otherwise.
#pragma once

#include <string>
#include <vector>

#include "winglbm/io/config.hpp"

namespace winglbm {

struct Derived {
  double U_ref = 0.0;         // 2 pi L / T (revolving, none, translating) or 4 theta_m L / T
  double nu = 0.0;            // U_ref L / Re
  double tau_fine = 0.0;      // 1/2 + 3 nu                         (eq. A.7 with dx = 1)
  double tau_coarse = 0.0;    // 1/2 + (tau_fine - 1/2) / 2         (eq. A.7 with dx = 2)
  double mach = 0.0;          // U_ref * sqrt(3)
  long long total_steps = 0;  // round(periods * period_steps), fine steps
  // Whether the run writes field files: output.fields_every_periods > 0, or an output.fields_at
  // time whose step, round(t/T * period_steps), lies in 1 .. total_steps.
  bool writes_field_files = false;
  std::vector<std::string> warnings;  // e.g. Mach above 0.15
};

// Computes the derived quantities and refuses impossible ones: tau <= 0.5 (names flow.Re and
// time.period_steps) and Mach > 0.3 (names time.period_steps). Throws ConfigError.
Derived derive(const Config& config);

}  // namespace winglbm
