// Monaghan's (2000) artificial pressure against the tensile instability
// (J. Comput. Phys. 159, 290; Gray, Monaghan & Swift 2001, CMAME 190, 6641):
// a short-range repulsion between fluid particles, added to the pressure
// factor of the momentum pair term,
//   P_a/rho_a^2 + P_b/rho_b^2  ->  P_a/rho_a^2 + P_b/rho_b^2 + (R_a + R_b) (W_ab / W(dx))^n,
//   R_a = eps |P_a| / rho_a^2 where P_a < 0,  eps_pos P_a / rho_a^2 where P_a > 0.
// Under tension the bare pair force attracts close particles, which then
// clump; R keeps them apart. At r = dx on a lattice every pair gets the same
// weight, so a uniform state feels nothing; eps_pos = 0 (the default) leaves
// compressed water as it was. Fluid-fluid pairs only: with the fluid-wall
// pairs too, the 3D wet-bed dam break lost bed particles into the floor
// sooner (docs/validation-3d.md).
#pragma once

#include "damsph/core/types.hpp"

namespace damsph {

struct TensileCorrection {
  Real eps = 0;      // for P < 0 (Monaghan: 0.2); with eps_pos 0: off
  Real eps_pos = 0;  // for P > 0 (Gray et al.: 0.01)
  int exponent = 4;  // n
  Real dx = 0;       // particle spacing, m: W(dx) is the lattice's pair weight

  bool active() const { return eps > 0 || eps_pos > 0; }
  // R_a from p_rho2 = P_a / rho_a^2.
  Real r(Real p_rho2) const { return p_rho2 < 0 ? -eps * p_rho2 : eps_pos * p_rho2; }
  // (R_a + R_b) (W_ab / W(dx))^n, given R_a, P_b / rho_b^2, W_ab and 1 / W(dx).
  Real term(Real r_a, Real pb_rho2, Real w, Real inv_w_dx) const {
    const Real f = w * inv_w_dx;
    Real fn = 1;
    for (int k = 0; k < exponent; ++k) fn *= f;
    return (r_a + r(pb_rho2)) * fn;
  }
};

}  // namespace damsph
