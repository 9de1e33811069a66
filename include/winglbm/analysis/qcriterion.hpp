// The Q-criterion of the paper's eq. (13): Q = -(du_i/dx_j)(du_j/dx_i) = ||Omega||^2 - ||S||^2,
// twice the common definition 1/2 (||Omega||^2 - ||S||^2); the paper's isosurfaces are drawn
// at Q = 15 (U_ref / L)^2 in this convention. Gradients by second-order central differences,
// one-sided second-order differences at the edges of the data (domain walls, fine-block
// faces).
#pragma once

#include "winglbm/grid/field.hpp"
#include "winglbm/parallel/face_exchange.hpp"

namespace winglbm {

inline constexpr const char* kQConvention =
    "Q = -(du_i/dx_j)(du_j/dx_i) = ||Omega||^2 - ||S||^2 (paper eq. 13; twice the common "
    "1/2(||Omega||^2 - ||S||^2)); second-order central differences";

// `u`: 3 components, owned values set; its face ghosts are filled here (collective).
// Returns Q at the owned nodes (1 component) for node spacing `h`.
Field<double> q_criterion(Field<double>& u, const FaceExchange& faces, double h);

}  // namespace winglbm
