// Lagrangian point sets of the wing-body models and the verification sphere, and their
// update from the kinematics.
#include "winglbm/ib/lagrangian_points.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include "winglbm/kinematics/rotations.hpp"

namespace winglbm::ib {

using kinematics::Vec3;

Eigen::Index LagrangianPoints::count(Part p) const {
  return static_cast<Eigen::Index>(std::count(part.begin(), part.end(), p));
}

void LagrangianPoints::update(const kinematics::Kinematics& kin, double t,
                              const kinematics::BodyState& body) {
  // One pose per part per call: the trigonometry is paid four times, not once per point.
  std::array<kinematics::Pose, kinematics::kPartCount> poses;
  std::array<bool, kinematics::kPartCount> present{};
  for (Part p : part) present[static_cast<int>(p)] = true;
  for (int p = 0; p < kinematics::kPartCount; ++p)
    if (present[p]) poses[p] = kin.pose(static_cast<Part>(p), t);

  X.resize(3, size());
  U.resize(3, size());
  for (Eigen::Index k = 0; k < size(); ++k) {
    const kinematics::Pose& pose = poses[static_cast<int>(part[k])];
    X.col(k) = pose.position(local.col(k), body);
    U.col(k) = pose.velocity(local.col(k), body);
  }
}

int points_per_side(double L, double dx) {
  if (!(L > 0.0) || !(dx > 0.0))
    throw std::invalid_argument("wing side L and spacing dx must be positive, got L = " +
                                std::to_string(L) + ", dx = " + std::to_string(dx));
  const long n = std::lround(L / dx);
  if (n < 1)
    throw std::invalid_argument("wing side L = " + std::to_string(L) +
                                " is under half a cell dx = " + std::to_string(dx));
  return static_cast<int>(n);
}

LagrangianPoints make_wing_body_points(double L, double dx, const Eigen::Vector3d& rod_axis,
                                       bool rod_points, double retraction) {
  const int n = points_per_side(L, dx);
  const double h = L / n;
  if (!(retraction >= 0.0) || !(retraction < L / 4))
    throw std::invalid_argument("wing retraction r = " + std::to_string(retraction) +
                                " must be in [0, L/4) for L = " + std::to_string(L));
  const double h_xi = (L - 2 * retraction) / n;  // chordwise, both free edges pulled in
  const double h_eta = (L - retraction) / n;     // spanwise, the tip pulled in
  const Eigen::Index per_wing = Eigen::Index(n) * n;
  const Eigen::Index total = 2 * per_wing + (rod_points ? n : 0);

  LagrangianPoints pts;
  pts.local.resize(3, total);
  pts.dV.resize(total);
  pts.part.resize(static_cast<std::size_t>(total));
  Eigen::Index k = 0;
  for (Part wing : {Part::wing0, Part::wing1}) {
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i, ++k) {
        pts.local.col(k) = Vec3(-0.5 * L + retraction + (i + 0.5) * h_xi, 0.0, (j + 0.5) * h_eta);
        pts.dV[k] = h_xi * h_eta * dx;  // (S/N) dx, section A.3
        pts.part[static_cast<std::size_t>(k)] = wing;
      }
    }
  }
  if (rod_points) {
    const Vec3 axis = rod_axis.normalized();
    for (int i = 0; i < n; ++i, ++k) {
      pts.local.col(k) = (-0.5 * L + (i + 0.5) * h) * axis;
      pts.dV[k] = h * dx * dx;
      pts.part[static_cast<std::size_t>(k)] = Part::rod;
    }
  }
  pts.X = Eigen::Matrix3Xd::Zero(3, total);
  pts.U = Eigen::Matrix3Xd::Zero(3, total);
  return pts;
}

LagrangianPoints make_wing_body_points(const kinematics::Kinematics& kin, double L, double dx,
                                       bool rod_points, double t, const kinematics::BodyState& body,
                                       double retraction) {
  LagrangianPoints pts = make_wing_body_points(L, dx, kin.rod_axis(), rod_points, retraction);
  pts.update(kin, t, body);
  return pts;
}

LagrangianPoints make_sphere_points(double diameter, double dx, double spacing) {
  if (!(diameter > 0.0) || !(dx > 0.0))
    throw std::invalid_argument("sphere diameter and dx must be positive, got D = " +
                                std::to_string(diameter) + ", dx = " + std::to_string(dx));
  const double h = spacing > 0.0 ? spacing : dx;
  const double area = kinematics::kPi * diameter * diameter;
  const Eigen::Index N = std::max<Eigen::Index>(4, std::lround(area / (h * h)));
  const double golden_angle = kinematics::kPi * (3.0 - std::sqrt(5.0));

  LagrangianPoints pts;
  pts.local.resize(3, N);
  pts.dV = Eigen::VectorXd::Constant(N, area / static_cast<double>(N) * dx);
  pts.part.assign(static_cast<std::size_t>(N), Part::sphere);
  for (Eigen::Index i = 0; i < N; ++i) {
    // Equal steps in z are equal steps in area on a sphere (Archimedes), so each point
    // stands for the same band area; the golden angle spreads them around the band.
    const double z = 1.0 - (2.0 * static_cast<double>(i) + 1.0) / static_cast<double>(N);
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double phi = golden_angle * static_cast<double>(i);
    pts.local.col(i) = 0.5 * diameter * Vec3(r * std::cos(phi), r * std::sin(phi), z);
  }
  pts.X = Eigen::Matrix3Xd::Zero(3, N);
  pts.U = Eigen::Matrix3Xd::Zero(3, N);
  return pts;
}

}  // namespace winglbm::ib
