// Geometry and state shared by every term of one particle pair (a, b), computed
// once per pair in the loop of rates.hpp and handed to each term, and the
// pair functions the pair loop, the wall models (boundary/) and the wall
// reactions share.
#pragma once

#include <cstddef>

#include <cmath>

#include "damsph/core/particles.hpp"
#include "damsph/core/types.hpp"
#include "damsph/physics/eos.hpp"
#include "damsph/physics/kernel_correction.hpp"
#include "damsph/physics/tensile.hpp"

namespace damsph {

template <int Dim>
struct PairContext {
  std::size_t a, b;  // particle indices (for terms with per-particle data)
  Vec<Dim> dx;       // x_a - x_b, m
  Vec<Dim> vab;      // v_a - v_b, m/s
  Real r2;           // |dx|^2, m^2
  Real vdotr;        // vab . dx, m^2/s
  Vec<Dim> grad;     // grad_a W_ab, 1/m^(Dim+1) (kernel-gradient corrected when that is on)
  Real rho_a, rho_b;
  Real c_a, c_b;  // sound speeds, m/s
  Real mass_b;    // kg
  Real mu;        // h vab.dx / (r2 + eta^2), eta^2 = 0.01 h^2, m/s (set with the densities)
  // Reciprocals the terms share, one division each per pair (set with the
  // densities): 1/(r2 + eta^2), 1/rho_b and 1/(rho_a + rho_b).
  Real inv_r2_eta2, inv_rho_b, inv_rho_sum;
};

// What a fluid particle a brings to each of its pairs: index, velocity,
// density, P_a / rho_a^2, sound speed and its tensile-correction R_a (0 when off).
template <int Dim>
struct FluidSide {
  std::size_t i;
  Vec<Dim> v;
  Real rho, p_rho2, c;
  Real tensile = 0;
};

// The sums a fluid particle gathers over its neighbours.
template <int Dim>
struct FluidSums {
  Vec<Dim> acc{};
  Vec<Dim> xs{};
  Real drho = 0;
  Real de = 0;
  Real visc_max = 0;
};

// The evaluation's pair tools: kernel, viscosity, EOS, h, the kernel
// correction and the fluid pairs' tensile correction (each null without
// it; inv_w_dx = 1 / W(dx) for the latter).
template <int Dim, class Kernel, class Viscosity>
struct PairTools {
  const Kernel& kernel;
  const Viscosity& visc;
  const TaitEos& eos;
  Real h;
  const KernelCorrection<Dim>* kgc;
  const TensileCorrection* tensile;
  Real inv_w_dx;

  // P_b / rho_b^2 as a fluid pair's momentum term takes it: with the
  // tensile correction's (R_a + R_b) (W_ab / W(dx))^n when that is on (r_a: R_a).
  DAMSPH_INLINE Real pressure_b(Real pb_rho2, Real r_a, Real r) const {
    return tensile ? pb_rho2 + tensile->term(r_a, pb_rho2, kernel.W(r), inv_w_dx) : pb_rho2;
  }
  // R_a of a fluid particle (0 without the correction).
  Real tensile_r(Real pa_rho2) const { return tensile ? tensile->r(pa_rho2) : 0; }
};

// The pair evaluator shared by compute_rates() and boundary_forces(), so the
// rates, the wall loads and the floating bodies come from the same code.
// Geometry of the pair (a, b) as a sees it: dx = x_a - x_b, r = |dx|, va = v_a.
// vb: v_b (the batched pair loop gathers it beforehand).
template <bool UseKgc, int Dim, class Kernel>
DAMSPH_INLINE inline PairContext<Dim> pair_geometry(std::size_t a, std::size_t b, const Vec<Dim>& va,
                                                    const Vec<Dim>& vb, const Vec<Dim>& dx, Real r2, Real r,
                                                    const Kernel& kernel, const KernelCorrection<Dim>* kgc) {
  PairContext<Dim> c;
  c.a = a;
  c.b = b;
  c.dx = dx;
  c.r2 = r2;
  const Real grad_f = kernel.grad_factor(r);
  c.vdotr = 0;
  for (int d = 0; d < Dim; ++d) {
    c.vab[d] = va[d] - vb[d];
    c.vdotr += c.vab[d] * dx[d];
    c.grad[d] = grad_f * dx[d];
  }
  if constexpr (UseKgc) c.grad = kgc->apply(a, c.grad);
  return c;
}

template <bool UseKgc, int Dim, class Kernel>
DAMSPH_INLINE inline PairContext<Dim> pair_geometry(const Particles<Dim>& P, std::size_t a, std::size_t b,
                                                    const Vec<Dim>& va, const Vec<Dim>& dx, Real r2, Real r,
                                                    const Kernel& kernel, const KernelCorrection<Dim>* kgc) {
  return pair_geometry<UseKgc>(a, b, va, P.vel(b), dx, r2, r, kernel, kgc);
}

// Densities, sound speeds, mass and mu of the pair, b's values given.
template <int Dim>
DAMSPH_INLINE inline void pair_state(PairContext<Dim>& c, Real rho_a, Real c_a, Real rho_b, Real c_b, Real mass_b,
                                     Real h) {
  c.inv_r2_eta2 = 1 / (c.r2 + 0.01 * h * h);
  c.mu = h * c.vdotr * c.inv_r2_eta2;
  c.rho_a = rho_a;
  c.rho_b = rho_b;
  c.inv_rho_b = 1 / c.rho_b;
  c.inv_rho_sum = 1 / (rho_a + c.rho_b);
  c.c_a = c_a;
  c.c_b = c_b;
  c.mass_b = mass_b;
}

// Densities, sound speeds, mass and mu of the pair (rho_a, c_a of a given).
template <int Dim>
DAMSPH_INLINE inline void pair_state(PairContext<Dim>& c, const Particles<Dim>& P, Real rho_a, Real c_a,
                                     const TaitEos& eos, Real h) {
  const Real rho_b = P.rho[c.b];
  pair_state(c, rho_a, c_a, rho_b, eos.sound_speed(rho_b), P.mass, h);
}

// Momentum pair term: dv_a/dt from b, pressure (pa = P_a/rho_a^2, pb =
// P_b/rho_b^2) and viscosity. Fluid-fluid and fluid-wall pairs alike.
template <int Dim, class Viscosity>
DAMSPH_INLINE inline Vec<Dim> momentum_pair(const PairContext<Dim>& c, Real pa, Real pb, const Viscosity& visc) {
  Vec<Dim> da;
  const Real s = -c.mass_b * (pa + pb);
  for (int d = 0; d < Dim; ++d) da[d] = s * c.grad[d];
  visc.accumulate(c, da);
  return da;
}

// The pair as a wall with unit normal n (into the fluid) sees it when the
// wall mirrors a's velocity (free slip): the relative velocity keeps its
// normal part only, doubled, v_ab' = 2 (v_ab . n) n.
template <int Dim>
DAMSPH_INLINE inline PairContext<Dim> mirrored_across(const PairContext<Dim>& c, const Vec<Dim>& n, Real h) {
  PairContext<Dim> m = c;
  const Real vn = 2 * dot(c.vab, n);
  for (int d = 0; d < Dim; ++d) m.vab[d] = vn * n[d];
  m.vdotr = dot(m.vab, c.dx);
  m.mu = h * m.vdotr * c.inv_r2_eta2;
  return m;
}

// The same for a fluid-wall pair. Where the wall model has a normal
// (mDBC's ghost direction), a viscosity that treats walls apart
// (accumulate_wall) gets the wall particle b's normal, and a free-slip wall
// gives the others the mirrored pair; otherwise the fluid-fluid form.
template <int Dim, class Viscosity>
DAMSPH_INLINE inline Vec<Dim> momentum_wall_pair(const PairContext<Dim>& c, Real pa, Real pb, const Viscosity& visc,
                                                 const Particles<Dim>& P, bool free_slip, Real h) {
  constexpr bool own_wall_form = requires(Vec<Dim> & a) { visc.accumulate_wall(c, a, a); };
  if (P.has_ghosts() && (own_wall_form || free_slip)) {
    Vec<Dim> n;
    Real g2 = 0;
    for (int d = 0; d < Dim; ++d) g2 += P.ghost[d][c.b] * P.ghost[d][c.b];
    const Real inv = g2 > 0 ? 1 / std::sqrt(g2) : 0;
    for (int d = 0; d < Dim; ++d) n[d] = P.ghost[d][c.b] * inv;
    if constexpr (own_wall_form) {
      Vec<Dim> da;
      const Real s = -c.mass_b * (pa + pb);
      for (int d = 0; d < Dim; ++d) da[d] = s * c.grad[d];
      visc.accumulate_wall(c, n, da);
      return da;
    } else {
      return momentum_pair(mirrored_across(c, n, h), pa, pb, visc);
    }
  }
  return momentum_pair(c, pa, pb, visc);
}

}  // namespace damsph
