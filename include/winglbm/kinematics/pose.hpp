// The common shape of every prescribed body motion (DESIGN.md section 2): a body centre that
// translates (fixed, constant velocity, or integrated in free flight) and wings whose points
// move rigidly relative to it. Every position and velocity is closed form in t, so any real
// time, mid-step included, is exact and a restart reproduces it bit for bit.
#pragma once

#include <Eigen/Core>
#include <cstdint>

namespace winglbm::kinematics {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

// Which part of the model a Lagrangian point belongs to.
enum class Part : std::uint8_t { wing0 = 0, wing1 = 1, rod = 2, sphere = 3 };
inline constexpr int kPartCount = 4;

inline bool is_wing(Part p) { return p == Part::wing0 || p == Part::wing1; }
const char* to_string(Part p);

// Body centre and its velocity, in lattice units. Fixed bodies keep velocity zero; free
// flight (DESIGN.md section 1) supplies the integrated state, a translating body its
// closed-form one.
struct BodyState {
  Vec3 centre = Vec3::Zero();
  Vec3 velocity = Vec3::Zero();
};

// A part's placement relative to the body centre: a point with part-frame coordinates p is
// at centre + A p and moves with velocity + A_dot p. A is a rotation, or a reflection for a
// mirrored wing; A_dot is its analytic time derivative (per fine step).
struct Pose {
  Mat3 A = Mat3::Identity();
  Mat3 A_dot = Mat3::Zero();

  Vec3 position(const Vec3& p, const BodyState& body) const { return body.centre + A * p; }
  Vec3 velocity(const Vec3& p, const BodyState& body) const { return body.velocity + A_dot * p; }
};

// Wing frame (both models): a wing point is p = (xi, 0, eta), chord coordinate
// xi in [-L/2, L/2] with the leading edge at xi = +L/2, span coordinate eta in [0, L] from the
// root edge. The frame is embedded so that with every angle zero the wing-frame axes are the
// world axes: xi along +x (forward), the wing normal along +y, eta along +z (the right wing).
class Kinematics {
 public:
  virtual ~Kinematics() = default;

  // The rod and the sphere move with the body centre only: the body translates and never
  // rotates (DESIGN.md section 1), so their pose is the identity.
  Pose pose(Part part, double t) const {
    if (part == Part::wing0) return wing_pose(0, t);
    if (part == Part::wing1) return wing_pose(1, t);
    return Pose{};
  }

  // Pose of wing k (0 or 1) at time t in fine steps. Throws std::out_of_range for other k,
  // std::logic_error for a model without wings.
  virtual Pose wing_pose(int wing, double t) const = 0;

  // Unit vector along the body rod, world axes.
  virtual Vec3 rod_axis() const = 0;

  virtual bool has_wings() const { return true; }
};

}  // namespace winglbm::kinematics
