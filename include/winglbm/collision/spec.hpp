// Which collision operator a run uses, and the relaxation time of every moment group on a
// level: the one source of these numbers for the collision (any.hpp) and for the change of
// lattice at the fine/coarse interface (refinement/rescale.hpp).
//
// The groups are those of the D3Q15 moment basis of d'Humieres, Ginzburg, Krafczyk, Lallemand
// & Luo (2002), Phil. Trans. R. Soc. A 360:437 (moments.hpp):
//   shear  the five traceless stress moments 3p_xx, p_ww, p_xy, p_yz, p_xz: tau, from nu (A.7)
//   bulk   the energy e (the trace of the stress): bulk viscosity zeta = (2/9)(tau_e - 1/2)
//   ghost  the energy square epsilon (even, no hydrodynamic meaning)
//   odd    the energy fluxes q_x, q_y, q_z and m_xyz (odd in c)
// BGK relaxes all at tau. TRT (Ginzburg 2005; Ginzburg, Verhaeghe & d'Humieres 2008) relaxes
// the even moments at tau+ = tau and the odd ones at tau- with (tau+ - 1/2)(tau- - 1/2) =
// Lambda; Lambda = 3/16 puts the bounce-back wall exactly half-way between nodes for plane
// Poiseuille flow, independently of tau. MRT keeps TRT's odd rates (so bounce-back walls sit
// where TRT's do) and sets the bulk and ghost rates apart.
#pragma once

namespace winglbm {

enum class CollisionKind { bgk, trt, mrt };

struct CollisionSpec {
  CollisionKind kind = CollisionKind::bgk;  // BGK: the paper's (A.3)
  // Lambda = (tau+ - 1/2)(tau- - 1/2) of the odd moments (TRT and MRT).
  double trt_magic = 3.0 / 16;
  // MRT: zeta / zeta_BGK = (tau_e - 1/2) / (tau - 1/2), with zeta_BGK = 2 nu / 3 the bulk
  // viscosity BGK has; a ratio, not a rate, so that both levels have the same zeta.
  double bulk_viscosity_ratio = 10.0;
  // MRT: the relaxation rate 1/tau_epsilon of the ghost moment epsilon, the same on both levels
  // (a kinetic mode: 1 sets it to its equilibrium every step).
  double ghost_rate = 1.0;

  bool operator==(const CollisionSpec& o) const {
    return kind == o.kind && trt_magic == o.trt_magic &&
           bulk_viscosity_ratio == o.bulk_viscosity_ratio && ghost_rate == o.ghost_rate;
  }
};

// Relaxation times (1 / rate) of the moment groups on a level whose shear tau is `tau`.
struct RelaxationTimes {
  double shear, bulk, ghost, odd;
};

inline RelaxationTimes relaxation_times(const CollisionSpec& c, double tau) {
  const double odd = 0.5 + c.trt_magic / (tau - 0.5);
  switch (c.kind) {
    case CollisionKind::trt:
      return {tau, tau, tau, odd};
    case CollisionKind::mrt:
      return {tau, 0.5 + c.bulk_viscosity_ratio * (tau - 0.5), 1.0 / c.ghost_rate, odd};
    case CollisionKind::bgk:
      break;
  }
  return {tau, tau, tau, tau};
}

}  // namespace winglbm
