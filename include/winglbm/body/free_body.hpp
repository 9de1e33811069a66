// The body of the butterfly-like model in free flight (paper section 3.2; Suzuki, Minami &
// Inamuro 2015, eq. 3.5; DESIGN.md section 1): it translates only, never rotates, under the
// aerodynamic force and gravity,
//   M dV/dt = F_aero - M G e_y,   dX/dt = V,
// with F_aero the force on the whole model from the multi-direct forcing (eq. A.20, rod
// included; the wings are massless and pass their force to the body at the root).
//
// Time integration, once per fine step (dt = 1), explicit:
//   V^{n+1} = V^n + (3/2 F^n - 1/2 F^{n-1}) / M - G e_y     (Adams-Bashforth 2)
//   X^{n+1} = X^n + (V^n + V^{n+1}) / 2                      (trapezoidal)
// with an Euler step, F^n alone, when F^{n-1} is not known. A run starts with the history
// F^0 = 0 known (the fluid at rest has exerted no force yet), so AB2 runs from the second step
// on; its extrapolation terms then telescope, and the impulse the body receives equals the sum
// of the forces up to the last one (half of the latest force early): an impulsive start's
// spike is passed to the body whole (an Euler step on it would drop half of it). With F = 0
// this is exact for the parabola of free fall; for a smooth F it is second order in dt.
//
// Why explicit coupling is stable here: the fluid answers an acceleration a of the body with
// a force -m_a a, m_a the added mass. Fed back explicitly the velocity increments obey
// M d_{n+1} = -m_a (3/2 d_n - 1/2 d_{n-1}), whose roots stay inside the unit circle while
// m_a / M < 1/2 (Euler alone: m_a / M < 1). Two thin square plates of side L moving normal
// to themselves have at most m_a = 2 x 0.375 rho L^3 (potential flow; Brennen 1982, a
// rectangular plate of aspect ratio 1: 0.478 x pi/4 rho L^3), so explicit AB2 is stable for
// N_M = M / (rho L^3) > 1.5: `min_mass_number`. The paper's N_M are 2.27 and 3.36.
//
// The falling sphere (case.model = "sphere", app/plan.cpp) is the same integrator with a body
// that has volume. The multi-direct forcing's force F_IB acts on the fluid inside the sphere
// too, so the sphere's own equation is (Uhlmann 2005, J. Comput. Phys. 209:448)
//   rho_p V_p dV/dt = F_IB + rho_f d/dt (integral of u over V_p) + (rho_p - rho_f) V_p g,
// where the fluid carries no gravity (its hydrostatic pressure is absorbed in p) and the
// buoyancy is the rho_f V_p g in the last term. We take Uhlmann's rigid-body approximation of
// the internal fluid, integral of u over V_p = V_p V:
//   (rho_p - rho_f) V_p dV/dt = F_IB + (rho_p - rho_f) V_p g,
// that is M = (rho_p - rho_f) V_p and G = g above. Why this and not Kempe & Froehlich (2012,
// J. Comput. Phys. 231:3663), who integrate the internal fluid's momentum from the grid: the
// verification runs at density ratios of 1.5 and more, where Uhlmann reports the
// approximation stable (down to about 1.2) and its error small (the fluid inside a sphere in
// steady translation moves with it rigidly); it needs no volume-fraction sum over the cells
// inside the sphere on every rank, and it leaves this integrator as it is.
// Stability: the explicit feedback is the force of the fluid that one step's direct forcing
// accelerates, a shell about a cell thick, m_s ~ pi D^2 rho_f, not the added and internal
// mass (which pressure and viscosity bring along over the following steps); against
// M = (rho_p - rho_f) V_p that goes unstable for D = 8 at rho_p/rho_f = 1.5. So a virtual mass
// m_v is added to both sides, implicit on the left and one step late on the right (Schwarz,
// Kempe & Froehlich 2015, J. Comput. Phys. 281:591):
//   (M + m_v) (V^{n+1} - V^n) = F - M G e_y + m_v (V^n - V^{n-1}),
// which is the step above once the acceleration is steady (terminal velocity exactly) and
// lags a changing one by about m_v / M steps; the increments then obey
// (M + m_v) d_{n+1} = (m_v - m_s) d_n, stable for m_s < M + 2 m_v at any M > 0.
// sphere.density_ratio is still refused below Uhlmann's 1.2, where the rigid-body
// approximation of the internal fluid stops being accurate.
#pragma once

#include <array>

#include "winglbm/kinematics/pose.hpp"

namespace winglbm::body {

using kinematics::Vec3;

// N_M below which the explicit coupling above can go unstable (two square plates).
inline constexpr double min_mass_number = 1.5;

struct FreeBodyParams {
  double mass = 1;          // M = N_M rho L^3, lattice units (rho = 1)
  double gravity = 0;       // G = U_ref^2 / (Fr^2 L), lattice units (per fine step squared)
  double virtual_mass = 0;  // m_v of the stabilisation below; 0 for the wing-body model
};

// What the integrator needs besides X and V to continue exactly (checkpoints).
struct ForceHistory {
  Vec3 now = Vec3::Zero();   // F^n
  Vec3 prev = Vec3::Zero();  // F^{n-1}
  int known = 0;             // how many of them are set (0, 1, 2)
  Vec3 dv = Vec3::Zero();    // V^n - V^{n-1}, for the virtual mass
};

class FreeBody {
 public:
  FreeBody(const FreeBodyParams& params, const kinematics::BodyState& initial,
           const ForceHistory& history = {})
      : p_(params), state_(initial), history_(history) {}
  // The history of a body that starts with the fluid at rest: F^0 = 0 known.
  static ForceHistory at_rest() { return {Vec3::Zero(), Vec3::Zero(), 1, Vec3::Zero()}; }

  // The force on the body at the current time (after the state was used for it).
  void record_force(const Vec3& F) {
    history_.prev = history_.now;
    history_.now = F;
    history_.known = history_.known < 2 ? history_.known + 1 : 2;
  }
  // One fine step: X^n, V^n -> X^{n+1}, V^{n+1} with the recorded forces.
  void advance();

  const kinematics::BodyState& state() const { return state_; }
  const ForceHistory& history() const { return history_; }
  const FreeBodyParams& params() const { return p_; }
  void restore(const kinematics::BodyState& s, const ForceHistory& h) {
    state_ = s;
    history_ = h;
  }

 private:
  FreeBodyParams p_;
  kinematics::BodyState state_;
  ForceHistory history_;
};

}  // namespace winglbm::body
