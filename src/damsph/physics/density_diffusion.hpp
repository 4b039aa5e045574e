// Density diffusion: a diffusive term in the continuity equation that damps
// the high-frequency pressure noise of weakly-compressible SPH. Applied
// between fluid particles only.
//
// delta-SPH, Molteni & Colagrossi (2009), Comput. Phys. Commun. 180, 861:
//   drho_a/dt += 2 delta h c0 sum_b (rho_b - rho_a) (x_b - x_a) . grad_a W_ab / (r_ab^2 + eta^2) m_b/rho_b
// Fourtakas et al. (2019), Comput. Fluids 190, 346: the same with the
// hydrostatic part of the density difference removed,
//   (rho_b - rho_a) -> (rho_b - rho_a) - (rho^H_b - rho^H_a),
//   rho^H_b - rho^H_a = rho0 ((1 + rho0 g (z_a - z_b) / B)^(1/gamma) - 1),
// so that still water is not driven away from hydrostatic equilibrium.
// delta (-) = 0.1 by default; h (m), c0 (m/s).
#pragma once

#include <cmath>

#include "damsph/physics/pair.hpp"

namespace damsph {

struct NoDiffusion {
  static constexpr const char* name = "none";
  static constexpr bool active = false;
  template <int Dim>
  Real drho(const PairContext<Dim>&) const {
    return 0;
  }
};

class MolteniColagrossi {
 public:
  static constexpr const char* name = "molteni_colagrossi";
  static constexpr bool active = true;
  MolteniColagrossi(Real delta, Real h, Real c0) : coef_(2 * delta * h * c0), eta2_(0.01 * h * h) {}

  template <int Dim>
  Real drho(const PairContext<Dim>& p) const {
    // (x_b - x_a) . grad_a W > 0
    return coef_ * (p.rho_b - p.rho_a) * (-dot(p.dx, p.grad)) / (p.r2 + eta2_) * p.mass_b / p.rho_b;
  }

 private:
  Real coef_, eta2_;
};

class Fourtakas {
 public:
  static constexpr const char* name = "fourtakas";
  static constexpr bool active = true;
  Fourtakas(Real delta, Real h, Real c0, Real rho0, Real gravity, Real tait_b, Real gamma)
      : coef_(2 * delta * h * c0), eta2_(0.01 * h * h), rho0_(rho0), k_(rho0 * gravity / tait_b),
        inv_gamma_(1 / gamma) {}

  template <int Dim>
  Real drho(const PairContext<Dim>& p) const {
    const Real dz = p.dx[Dim - 1];  // z_a - z_b
    const Real hydro = rho0_ * (std::pow(1 + k_ * dz, inv_gamma_) - 1);
    return coef_ * (p.rho_b - p.rho_a - hydro) * (-dot(p.dx, p.grad)) / (p.r2 + eta2_) * p.mass_b / p.rho_b;
  }

 private:
  Real coef_, eta2_, rho0_, k_, inv_gamma_;
};

}  // namespace damsph
