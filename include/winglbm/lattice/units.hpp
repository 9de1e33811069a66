// Lattice units of a grid level. Every level keeps c = dx/dt = 1 with dx = dt = its spacing
// in fine cells, so one fluid has one viscosity nu (fine units) and, by eq. (A.7),
// tau = 1/2 + 3 nu dt / dx^2, a relaxation time of its own on each level.
#pragma once

namespace winglbm {

// tau of the finest level (dx = dt = 1) for the kinematic viscosity nu: eq. (A.7).
inline double tau_fine_of_viscosity(double nu) { return 0.5 + 3.0 * nu; }

// tau of the level `spacing` fine cells apart (1: the fine level itself, 2: the coarse
// level of a two-level grid) with the same viscosity as tau_fine: eq. (A.7) with
// dx = dt = spacing.
inline double tau_at_level(double tau_fine, int spacing) {
  return spacing == 1 ? tau_fine : 0.5 + (tau_fine - 0.5) / spacing;
}

}  // namespace winglbm
