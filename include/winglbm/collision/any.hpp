// The collision operator of a level, chosen once per run from its CollisionSpec (spec.hpp).
// A level holds one of these and hands the concrete operator to the sweep, so each operator
// has its own instance of the fused kernel (lbm/stream_collide.hpp) and BGK's stays as it
// was. A further operator is one more alternative here and in make_collision.
#pragma once

#include <variant>

#include "winglbm/collision/bgk.hpp"
#include "winglbm/collision/mrt.hpp"
#include "winglbm/collision/spec.hpp"
#include "winglbm/collision/trt.hpp"

namespace winglbm {

template <class T>
using AnyCollision = std::variant<BGK<T>, TRT<T>, MRT<T>>;

// The operator for a level of shear relaxation time `tau`.
template <class T>
AnyCollision<T> make_collision(const CollisionSpec& c, double tau) {
  const RelaxationTimes t = relaxation_times(c, tau);
  switch (c.kind) {
    case CollisionKind::trt:
      return TRT<T>(t.shear, t.flux);
    case CollisionKind::mrt:
    case CollisionKind::bgk_bulk:  // MRT's kernel with BGK's rates but the bulk one
      return MRT<T>(t);
    case CollisionKind::bgk:
      break;
  }
  return BGK<T>(tau);
}

}  // namespace winglbm
