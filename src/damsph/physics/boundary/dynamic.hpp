// Dynamic boundary particles (Dalrymple & Knio 2001; Crespo et al. 2007):
// layers of wall particles that integrate continuity from their fluid
// neighbours and push the fluid through their pressure, but do not move
// (their own acceleration is zero). The fluid-wall pair takes the same
// continuity, pressure and viscosity terms as a fluid-fluid pair, without
// XSPH and density diffusion; mDBC (mdbc.hpp) shares it.
#pragma once

#include <algorithm>
#include <cmath>

#include "damsph/core/particles.hpp"
#include "damsph/physics/boundary/sample.hpp"
#include "damsph/physics/pair.hpp"

namespace damsph {

struct DynamicWall {
  static constexpr bool wall_continuity = true;

  // No optional fields: the layers carry only the common state.
  template <int Dim>
  static void enable_fields(Particles<Dim>&) {}
  template <int Dim>
  static void set_up(Particles<Dim>&, std::size_t, const WallSample<Dim>&) {}

  // Fluid particle a (side a) with wall neighbour j, dx = x_a - x_j. A wall
  // particle keeps no energy, so the pair's work counts in full for a.
  // free_slip: mDBC's free-slip walls (momentum_wall_pair).
  template <bool UseKgc, int Dim, class Kernel, class Viscosity>
  DAMSPH_INLINE static void fluid_pair(const Particles<Dim>& P, const FluidSide<Dim>& a, std::size_t j,
                                       const Vec<Dim>& dx, Real r2, const PairTools<Dim, Kernel, Viscosity>& t,
                                       FluidSums<Dim>& s, bool free_slip = false) {
    PairContext<Dim> c = pair_geometry<UseKgc>(P, a.i, j, a.v, dx, r2, std::sqrt(r2), t.kernel, t.kgc);
    s.drho += P.mass * dot(c.vab, c.grad);
    pair_state(c, P, a.rho, a.c, t.eos, t.h);
    const Vec<Dim> da = momentum_wall_pair(c, a.p_rho2, P.p[j] * c.inv_rho_b * c.inv_rho_b, t.visc, P, free_slip, t.h);
    s.acc += da;
    s.de -= dot(da, c.vab);
    s.visc_max = std::max(s.visc_max, std::abs(c.mu));
  }

  // The force on wall particle b from fluid particle a (dx = x_a - x_b,
  // pb = P_b / rho_b^2): minus m times a's momentum term from b, by the same
  // pair functions.
  template <bool UseKgc, int Dim, class Kernel, class Viscosity>
  DAMSPH_INLINE static Vec<Dim> reaction(const Particles<Dim>& P, std::size_t a, std::size_t b, const Vec<Dim>& dx,
                                         Real r2, Real pb, const PairTools<Dim, Kernel, Viscosity>& t,
                                         bool free_slip = false) {
    PairContext<Dim> c = pair_geometry<UseKgc>(P, a, b, P.vel(a), dx, r2, std::sqrt(r2), t.kernel, t.kgc);
    const Real rho_a = P.rho[a];
    pair_state(c, P, rho_a, t.eos.sound_speed(rho_a), t.eos, t.h);
    return momentum_wall_pair(c, P.p[a] / (rho_a * rho_a), pb, t.visc, P, free_slip, t.h) * (-P.mass);
  }
};

}  // namespace damsph
