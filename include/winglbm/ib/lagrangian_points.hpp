// The Lagrangian points of the immersed boundary (DESIGN.md section 2; paper appendix A.3):
// where the no-slip condition is imposed, with the volume element Delta V each point spreads
// its force over (eq. (A.14)). A struct of arrays, so the grid code can hand X, U and the
// per-point sums to MPI as contiguous 3N doubles.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "winglbm/kinematics/pose.hpp"

namespace winglbm::ib {

using kinematics::Part;

struct LagrangianPoints {
  Eigen::Matrix3Xd X;      // positions, column k is point k (lattice units of the caller)
  Eigen::Matrix3Xd U;      // velocities per fine step, closed form (never differenced)
  Eigen::VectorXd dV;      // Delta V of eq. (A.14)
  std::vector<Part> part;  // the part each point belongs to
  // Part-frame coordinates, fixed in time: (xi, 0, eta) in the wing frame for wing points
  // (kinematics/pose.hpp), the offset from the body centre for rod and sphere points.
  Eigen::Matrix3Xd local;

  Eigen::Index size() const { return local.cols(); }
  Eigen::Index count(Part p) const;

  // Fills X and U at time t (fine steps; any real t, mid-step included) from the model's
  // closed-form poses and the body state (centre and translation velocity).
  void update(const kinematics::Kinematics& kin, double t, const kinematics::BodyState& body);
};

// Points per wing side, n = round(L / dx); throws std::invalid_argument below 1.
int points_per_side(double L, double dx);

// Two square wings of side L and the body rod of length L along `rod_axis`, through the
// body centre (DESIGN.md section 2). Order: wing 0, wing 1, then the rod.
// - Each wing: n x n points at the centres of an n x n partition of the square, h = L / n:
//   xi = -L/2 + (i + 1/2) h, eta = (j + 1/2) h, point i + n j of the wing; Delta V = h^2 dx,
//   the area per point S/N times dx.
// - The rod (unless rod_points is false): n points at -L/2 + (i + 1/2) h along the axis,
//   Delta V = h dx^2, which is dx^3 when L is a whole number of cells, as for the paper.
// - retraction r (cells, default 0: the paper's points): the wing's points partition the
//   square pulled in by r at its three free edges (leading, trailing edge and tip; the root,
//   at the rod, stays): xi in [-L/2 + r, L/2 - r], eta in [0, L - r], still n x n points,
//   Delta V = (L - 2r)(L - r) dx / n^2, the area per point of the square they cover. The
//   delta function's spreading makes an immersed body about 0.7 cell larger than its points
//   at these tau (the sphere validation, tests/verification/sphere_flows.hpp); r moves the
//   effective edge back toward the wing's.
// X and U are zero until update().
LagrangianPoints make_wing_body_points(double L, double dx, const Eigen::Vector3d& rod_axis,
                                       bool rod_points = true, double retraction = 0.0);

// Convenience: the rod axis of the given kinematics, and the points updated at time t.
LagrangianPoints make_wing_body_points(const kinematics::Kinematics& kin, double L, double dx,
                                       bool rod_points, double t, const kinematics::BodyState& body,
                                       double retraction = 0.0);

// A sphere of diameter D for the translating verification case: N = round(pi D^2 / h^2)
// points (h the target spacing, dx by default) on a golden-angle (Fibonacci) spiral, which
// spreads them with nearly equal area; Delta V = (pi D^2 / N) dx. The polar axis is z.
LagrangianPoints make_sphere_points(double diameter, double dx, double spacing = 0.0);

}  // namespace winglbm::ib
