// Which collision operator a run uses, and the relaxation time of every moment group on a
// level: the one source of these numbers for the collision (any.hpp) and for the change of
// lattice at the fine/coarse interface (refinement/rescale.hpp).
//
// The groups are those of the D3Q15 moment basis of d'Humieres, Ginzburg, Krafczyk, Lallemand
// & Luo (2002), Phil. Trans. R. Soc. A 360:437 (moments.hpp):
//   shear  the five traceless stress moments 3p_xx, p_ww, p_xy, p_yz, p_xz: tau, from nu (A.7)
//   bulk   the energy e (the trace of the stress): bulk viscosity zeta = (2/9)(tau_e - 1/2)
//   ghost  the energy square epsilon (even, no hydrodynamic meaning)
//   flux   the energy fluxes q_x, q_y, q_z (odd)
//   xyz    m_xyz (odd, no hydrodynamic meaning)
// BGK relaxes all at tau. TRT (Ginzburg 2005; Ginzburg, Verhaeghe & d'Humieres 2008) relaxes
// the even moments at tau+ = tau and the odd ones at tau- with (tau+ - 1/2)(tau- - 1/2) =
// Lambda; Lambda = 3/16 puts a half-way bounce-back wall exactly half-way between nodes for
// plane Poiseuille flow, independently of tau. MRT sets the bulk viscosity by a ratio to
// BGK's and relaxes the ghost and flux moments at fixed rates, d'Humieres et al.'s D3Q15
// values by default (s_epsilon = s_xyz = 1.2, s_q = 1.6): with TRT's odd rates instead
// (1/tau- -> 0 as tau -> 1/2) MRT blew up near tau = 1/2 where BGK did not (docs/stability-map.md).
// BGK_BULK is BGK with only the bulk viscosity raised: every moment at BGK's tau but the
// energy e, at MRT's tau_e. It damps sound (Gamma = k^2 (2 nu/3 + zeta/2), Dellar 2001)
// without touching the shear or the kinetic modes, so the incompressible flow is BGK's; it
// is the remedy for the acoustic noise of the force histories (docs/force-noise.md).
#pragma once

namespace winglbm {

enum class CollisionKind { bgk, trt, mrt, bgk_bulk };

struct CollisionSpec {
  CollisionKind kind = CollisionKind::bgk;  // BGK: the paper's (A.3)
  // TRT: Lambda = (tau+ - 1/2)(tau- - 1/2) of the odd moments.
  double trt_magic = 3.0 / 16;
  // MRT and BGK_BULK: zeta / zeta_BGK = (tau_e - 1/2) / (tau - 1/2), with zeta_BGK = 2 nu / 3 the
  // bulk viscosity BGK has; a ratio, not a rate, so that both levels have the same zeta.
  double bulk_viscosity_ratio = 10.0;
  // MRT: the relaxation rates of the ghost moments epsilon and m_xyz and of the energy fluxes
  // q, the same on both levels (kinetic modes; in (0, 2)).
  double ghost_rate = 1.2;
  double energy_flux_rate = 1.6;

  bool operator==(const CollisionSpec& o) const {
    return kind == o.kind && trt_magic == o.trt_magic &&
           bulk_viscosity_ratio == o.bulk_viscosity_ratio && ghost_rate == o.ghost_rate &&
           energy_flux_rate == o.energy_flux_rate;
  }
};

// Relaxation times (1 / rate) of the moment groups on a level whose shear tau is `tau`.
struct RelaxationTimes {
  double shear, bulk, ghost, flux, xyz;
};

inline RelaxationTimes relaxation_times(const CollisionSpec& c, double tau) {
  const double odd = 0.5 + c.trt_magic / (tau - 0.5);  // TRT's tau-
  switch (c.kind) {
    case CollisionKind::trt:
      return {tau, tau, tau, odd, odd};
    case CollisionKind::mrt:
      return {tau, 0.5 + c.bulk_viscosity_ratio * (tau - 0.5), 1.0 / c.ghost_rate,
              1.0 / c.energy_flux_rate, 1.0 / c.ghost_rate};
    case CollisionKind::bgk_bulk:
      return {tau, 0.5 + c.bulk_viscosity_ratio * (tau - 0.5), tau, tau, tau};
    case CollisionKind::bgk:
      break;
  }
  return {tau, tau, tau, tau, tau};
}

}  // namespace winglbm
