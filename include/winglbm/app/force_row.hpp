// One row of forces.h5 (DESIGN.md section 5): the force, power and slip of a fine step and,
// for a moving body (free flight, a prescribed translation), P_rel and the body state. Each
// column is named once, beside the value it holds (src/app/force_row.cpp).
#pragma once

#include <string>
#include <vector>

#include "winglbm/analysis/coefficients.hpp"
#include "winglbm/app/simulation.hpp"

namespace winglbm {

struct ForceSample {
  const StepSample& step;
  const Coefficients& coefficients;
  int period_steps = 1;
};

struct ForceColumn {
  const char* name;
  bool moving_only;  // written only when the body moves
  double (*value)(const ForceSample&);
};

// The columns in file order; `moving`: the body moves.
std::vector<std::string> force_columns(bool moving);
// The values of force_columns(moving), in the same order.
std::vector<double> force_row(const ForceSample& sample, bool moving);

}  // namespace winglbm
