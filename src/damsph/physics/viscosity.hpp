// Viscosity terms. Each adds its share of dv_a/dt for one pair.
//
// Artificial viscosity (Monaghan 1992, Annu. Rev. Astron. Astrophys. 30, 543):
//   Pi_ab = -alpha cbar_ab mu_ab / rhobar_ab  if v_ab . r_ab < 0, else 0,
//   mu_ab = h v_ab . r_ab / (r_ab^2 + eta^2),  eta^2 = 0.01 h^2,
//   dv_a/dt += -m_b Pi_ab grad_a W_ab.
// alpha is dimensionless (0.01-0.1 for water); h in m.
#pragma once

#include "damsph/physics/pair.hpp"

namespace damsph {

class ArtificialViscosity {
 public:
  static constexpr const char* name = "artificial";
  ArtificialViscosity(Real alpha, Real h) : alpha_(alpha), h_(h), eta2_(0.01 * h * h) {}

  Real alpha() const { return alpha_; }

  template <int Dim>
  void accumulate(const PairContext<Dim>& p, Vec<Dim>& acc) const {
    if (p.vdotr >= 0) return;
    const Real mu = h_ * p.vdotr / (p.r2 + eta2_);
    const Real pi_ab = -alpha_ * 0.5 * (p.c_a + p.c_b) * mu / (0.5 * (p.rho_a + p.rho_b));
    const Real s = -p.mass_b * pi_ab * p.grad_f;
    for (int d = 0; d < Dim; ++d) acc[d] += s * p.dx[d];
  }

 private:
  Real alpha_, h_, eta2_;
};

}  // namespace damsph
