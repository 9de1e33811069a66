#include "winglbm/body/free_body.hpp"

namespace winglbm::body {

void FreeBody::advance() {
  Vec3 F = Vec3::Zero();                      // no force known: none applied
  if (history_.known == 1) F = history_.now;  // Euler
  if (history_.known == 2) F = 1.5 * history_.now - 0.5 * history_.prev;  // AB2
  const Vec3 v_old = state_.velocity;
  if (p_.virtual_mass > 0) {
    // (M + m_v) (V^{n+1} - V^n) = F - M G e_y + m_v (V^n - V^{n-1})
    Vec3 dv = F + p_.virtual_mass * history_.dv;
    dv.y() -= p_.mass * p_.gravity;
    history_.dv = dv / (p_.mass + p_.virtual_mass);
    state_.velocity += history_.dv;
  } else {
    state_.velocity += F / p_.mass;
    state_.velocity.y() -= p_.gravity;
    history_.dv = state_.velocity - v_old;
  }
  state_.centre += 0.5 * (v_old + state_.velocity);  // trapezoidal
}

}  // namespace winglbm::body
