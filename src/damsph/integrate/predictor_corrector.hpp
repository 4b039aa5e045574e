// Predictor-corrector integrator (Monaghan 1989, J. Comput. Phys. 82, 1;
// as in SPHysics). With F the rates and phi in {x, v, rho}:
//   predict   phi^{n+1/2} = phi^n + dt/2 F^n
//   correct   phi^{n+1/2} = phi^n + dt/2 F^{n+1/2},  phi^{n+1} = 2 phi^{n+1/2} - phi^n
// i.e. phi^{n+1} = phi^n + dt F^{n+1/2}: second order, two force evaluations
// per step. Positions move with the XSPH-corrected velocity. Only fluid
// particles move; dynamic boundary particles evolve their density, floored
// at rho_floor so that walls never pull on the fluid (as DualSPHysics does).
#pragma once

#include <algorithm>

#include "damsph/core/particles.hpp"

namespace damsph {

class PredictorCorrector {
 public:
  static constexpr const char* name = "predictor_corrector";
  static constexpr int evaluations_per_step = 2;

  explicit PredictorCorrector(Real rho_floor) : rho_floor_(rho_floor) {}

  template <int Dim>
  void save_state(Particles<Dim>& P) const {
    const std::size_t n = P.size();
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      for (int d = 0; d < Dim; ++d) {
        P.x0[d][i] = P.x[d][i];
        P.v0[d][i] = P.v[d][i];
      }
      P.rho0[i] = P.rho[i];
    }
  }

  // phi = phi^n + factor * dt * F, with F the rates now in P.
  template <int Dim>
  void advance_from_saved(Particles<Dim>& P, Real dt) const {
    const std::size_t n = P.size();
    const auto fluid = static_cast<std::uint8_t>(Kind::Fluid);
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      const Real rho = P.rho0[i] + dt * P.drho[i];
      if (P.kind[i] == fluid) {
        for (int d = 0; d < Dim; ++d) {
          // x uses the velocity of the state the rates were evaluated at.
          P.x[d][i] = P.x0[d][i] + dt * (P.v[d][i] + P.xsph[d][i]);
          P.v[d][i] = P.v0[d][i] + dt * P.acc[d][i];
        }
        P.rho[i] = rho;
      } else {
        P.rho[i] = std::max(rho, rho_floor_);
      }
    }
  }

  // One step; `rates()` refreshes the rates at the current state (it may
  // reorder the particles; every field moves together).
  template <int Dim, class Rates>
  void step(Particles<Dim>& P, Real dt, Rates&& rates) const {
    save_state(P);
    advance_from_saved(P, 0.5 * dt);  // predictor with F^n (already in P)
    rates();                          // F^{n+1/2}
    advance_from_saved(P, dt);        // corrector
  }

 private:
  Real rho_floor_;
};

}  // namespace damsph
