#include "winglbm/body/free_body.hpp"

namespace winglbm::body {

void FreeBody::advance() {
  Vec3 F = Vec3::Zero();  // no force known: none applied
  if (history_.known == 1) F = history_.now;                              // Euler
  if (history_.known == 2) F = 1.5 * history_.now - 0.5 * history_.prev;  // AB2
  const Vec3 v_old = state_.velocity;
  state_.velocity += F / p_.mass;
  state_.velocity.y() -= p_.gravity;
  state_.centre += 0.5 * (v_old + state_.velocity);  // trapezoidal
}

}  // namespace winglbm::body
