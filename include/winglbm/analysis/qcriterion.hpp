// The Q-criterion of the paper's eq. (13): Q = -(du_i/dx_j)(du_j/dx_i) = ||Omega||^2 - ||S||^2,
// twice the common definition 1/2 (||Omega||^2 - ||S||^2); the paper's isosurfaces are drawn
// at Q = 15 (U_ref / L)^2 in this convention. Gradients by second-order central differences,
// one-sided second-order differences at the edges of the data (domain walls, fine-block
// faces).
#pragma once

#include <array>

#include "winglbm/grid/field.hpp"

namespace winglbm {

inline constexpr const char* kQConvention =
    "Q = -(du_i/dx_j)(du_j/dx_i) = ||Omega||^2 - ||S||^2 (paper eq. 13; twice the common "
    "1/2(||Omega||^2 - ||S||^2)); second-order central differences";

// ghosts[axis][side]: whether the ghost layer beyond that face of u's box holds the
// neighbour's values (FaceExchange::neighbours() after FaceExchange::exchange(u)); where it
// does not, the differences are one-sided.
using FaceGhosts = std::array<std::array<bool, 2>, 3>;

// `u`: 3 components, owned values and the ghost layers named in `ghosts` set. Returns Q at
// the owned nodes (1 component) for node spacing `h`.
Field<double> q_criterion(const Field<double>& u, const FaceGhosts& ghosts, double h);
// The same values as float into out[0 .. owned nodes), x fastest (a field file's order).
void q_criterion(const Field<double>& u, const FaceGhosts& ghosts, double h, float* out);

}  // namespace winglbm
