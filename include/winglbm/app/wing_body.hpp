// The moving body of a run: the wings' kinematics (revolving or flapping), their Lagrangian
// points, and the body centre (fixed at (W/2, H, W/2) for now; free flight moves it).
// Positions are domain positions in fine cells; `in_level` shifts them to a level's nodes.
#pragma once

#include <memory>

#include "winglbm/ib/lagrangian_points.hpp"
#include "winglbm/io/config.hpp"
#include "winglbm/kinematics/pose.hpp"

namespace winglbm {

class WingBody {
 public:
  explicit WingBody(const Config& config);
  // Points and their velocities at time t (fine steps; mid-step times allowed).
  const ib::LagrangianPoints& at(double t);
  // The same points in the node coordinates of a level whose node 0 is at domain position
  // `origin` (spacing 1).
  const ib::LagrangianPoints& in_level(double t, const std::array<int, 3>& origin);
  const kinematics::BodyState& state() const { return body_; }
  void set_state(const kinematics::BodyState& s) { body_ = s; }
  std::vector<int> parts() const;  // per point: 0, 1 wings, 2 rod
  // The box [lo, hi] (domain positions) that the points' delta supports cover during one
  // period, sampled at `samples` times: for the input check against the fine block.
  std::array<std::array<double, 3>, 2> support_bounds(int samples = 64);

 private:
  std::unique_ptr<kinematics::Kinematics> kinematics_;
  kinematics::BodyState body_;
  double L_;
  double period_;
  ib::LagrangianPoints points_, shifted_;
};

}  // namespace winglbm
