// Row moments: each node's mass and |u|^2 (lane_moments, row_lanes.hpp) of the state at the
// start of a step, computed by the in-place sweep from the populations it has just loaded to
// relax them, and handed out row by row, so that the row diagnostics (row_energy.hpp,
// row_health.hpp) of that state need no loads of their own. Reading each row from memory just
// before the kernel, as they did, took the loads' time out of the kernel's overlap and made
// a step with the kinetic energy or a health check much slower than one without
// (docs/design/kernel.md). Rows the sweep does not relax by plain lines (a row tap's, or the
// node-by-node form) have their moments read from memory before they are relaxed; the numbers
// are the same bits either way.
#pragma once

#include <functional>
#include <vector>

namespace winglbm {

struct RowMoments {
  // Filled by the sweep: node x of the row at [x + 1] (its lines start at the ghost node x = -1).
  std::vector<double> mass, u2;
  // Called after the sweep has relaxed row (y, z), node x's numbers at mass[x], u2[x].
  std::function<void(int y, int z, const double* mass, const double* u2)> done;
};

}  // namespace winglbm
