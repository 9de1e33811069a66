#include "winglbm/app/wing_body.hpp"

#include <algorithm>
#include <limits>

#include "winglbm/kinematics/from_config.hpp"

namespace winglbm {

WingBody::WingBody(const Config& c)
    : kinematics_(kinematics::make_wing_kinematics(c)),
      L_(c.grid.L_cells),
      period_(c.time.period_steps) {
  if (c.case_.model == Model::sphere) {
    // The points on the sphere of diameter D - 2 r, which the delta's spreading makes
    // hydrodynamically the sphere of diameter D (tests/verification/sphere_flows.hpp).
    const SphereSection& s = c.sphere;
    const double d = s.diameter_cells;
    body_.centre = kinematics::Vec3(s.start_D[0], s.start_D[1], s.start_D[2]) * d;
    points_ = ib::make_sphere_points(d - 2 * s.retraction_cells, 1.0);
    points_.update(*kinematics_, 0.0, body_);
    return;
  }
  const double w = c.grid.domain_L * c.grid.L_cells;
  body_.centre = kinematics::Vec3(w / 2, c.grid.height_L * c.grid.L_cells, w / 2);
  points_ = ib::make_wing_body_points(*kinematics_, L_, 1.0, c.ib.body_points, 0.0, body_,
                                      c.ib.retraction_cells);
}

const ib::LagrangianPoints& WingBody::at(double t) {
  points_.update(*kinematics_, t, body_);
  return points_;
}

const ib::LagrangianPoints& WingBody::in_level(double t, const std::array<int, 3>& origin) {
  at(t);
  shifted_ = points_;
  for (int a = 0; a < 3; ++a) shifted_.X.row(a).array() -= double(origin[a]);
  return shifted_;
}

std::vector<int> WingBody::parts() const {
  std::vector<int> p;
  for (auto part : points_.part) p.push_back(int(part));
  return p;
}

std::array<std::array<double, 3>, 2> WingBody::support_bounds(int samples) {
  std::array<std::array<double, 3>, 2> b;
  b[0].fill(std::numeric_limits<double>::max());
  b[1].fill(std::numeric_limits<double>::lowest());
  for (int s = 0; s < samples; ++s) {
    const ib::LagrangianPoints& p = at(period_ * s / samples);
    for (int a = 0; a < 3; ++a) {
      // The 4-point delta reaches 2 nodes to either side of a point.
      b[0][a] = std::min(b[0][a], p.X.row(a).minCoeff() - 2.0);
      b[1][a] = std::max(b[1][a], p.X.row(a).maxCoeff() + 2.0);
    }
  }
  return b;
}

}  // namespace winglbm
