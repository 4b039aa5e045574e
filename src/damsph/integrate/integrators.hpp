// Time integrators. Each consumes the rates in the particle store (acc,
// drho, xsph) and knows nothing about kernels. `rates()` re-sorts the
// particles and refreshes the rates at the current state.
//
// Traits the step pipeline reads:
//   fresh_rates   the step needs rates at the state it starts from (else the
//                 rates of the previous step's last evaluation are used)
//   keeps_history the saved-state fields (x_n, v_n, rho_n) carry information
//                 from one step to the next, so every sort must keep them
//   saves_positions the step keeps x_n (Particles::enable_step_positions);
//                 the others leave it unallocated
//   evaluations_per_step  force evaluations per step (for throughput figures)
// Only fluid particles move. Dynamic boundary particles evolve their
// density, floored at rho_floor so that walls never pull on the fluid.
//
//   Predictor-corrector  Monaghan (1989), J. Comput. Phys. 82, 1:
//     phi^{n+1/2} = phi^n + dt/2 F^n;  phi^{n+1} = phi^n + dt F^{n+1/2}.
//   Symplectic (position Verlet, as in DualSPHysics; Leimkuhler et al. 1996):
//     x^{n+1/2} = x^n + dt/2 v^n,  v^{n+1/2} = v^n + dt/2 F^{n-1/2} (for
//     velocity-dependent terms), rho^{n+1/2} = rho^n + dt/2 D^{n-1/2};
//     F^{n+1/2} there; v^{n+1} = v^n + dt F^{n+1/2}, x^{n+1} = x^{n+1/2} +
//     dt/2 v^{n+1}, rho^{n+1} = rho^n (2 + e)/(2 - e), e = dt D^{n+1/2}/rho^{n+1/2}.
//   Verlet (Verlet 1967; Monaghan 1989 form, as in SPHysics):
//     v^{n+1} = v^{n-1} + 2 dt F^n, rho likewise, x^{n+1} = x^n + dt V^n +
//     dt^2/2 F^n; every M steps an Euler step phi^{n+1} = phi^n + dt F^n
//     decouples the two interleaved sequences.
//   Beeman (Beeman 1976, J. Comput. Phys. 20, 130):
//     x^{n+1} = x^n + dt V^n + dt^2/6 (4 F^n - F^{n-1}),
//     v* = v^n + dt/2 (3 F^n - F^{n-1}) (predicted, for the evaluation),
//     v^{n+1} = v^n + dt/12 (5 F^{n+1} + 8 F^n - F^{n-1}), rho likewise.
#pragma once

#include <algorithm>
#include <cstdint>
#include <variant>

#include "damsph/core/particles.hpp"

namespace damsph {

namespace detail {
// Over the store's thread ranges, as the rate pass: each thread updates the
// particles whose rates it wrote.
template <int Dim, class F>
void for_each_particle(const Particles<Dim>& P, F&& f) {
  for_each_in_ranges(P.threads, P.size(), f);
}

// Stores a particle's new density, walls floored at rho_floor; true for a
// fluid particle (which then moves).
template <int Dim>
bool store_density(Particles<Dim>& P, std::size_t i, Real rho, Real rho_floor) {
  const bool fluid = P.is_fluid(i);
  P.rho[i] = fluid ? rho : std::max(rho, rho_floor);
  return fluid;
}
}  // namespace detail

class PredictorCorrector {
 public:
  static constexpr const char* name = "predictor_corrector";
  static constexpr bool fresh_rates = true, keeps_history = false, saves_positions = true;
  static constexpr int evaluations_per_step = 2;
  explicit PredictorCorrector(Real rho_floor) : rho_floor_(rho_floor) {}
  // Step-to-step memory beyond the particle fields (checkpoints): none.
  std::int64_t memory() const { return 0; }
  void restore(std::int64_t) {}

  template <int Dim, class Rates>
  void step(Particles<Dim>& P, Real dt, Rates&& rates) {
    P.enable_step_positions();  // no-op once the store has them (Simulation registers them up front)
    save(P);
    advance(P, 0.5 * dt);  // predictor with F^n
    rates();               // F^{n+1/2}
    advance(P, dt);        // corrector
  }

 private:
  template <int Dim>
  static void save(Particles<Dim>& P) {
    detail::for_each_particle(P, [&](std::size_t i) {
      for (int d = 0; d < Dim; ++d) {
        P.x_n[d][i] = P.x[d][i];
        P.v_n[d][i] = P.v[d][i];
      }
      P.rho_n[i] = P.rho[i];
    });
  }
  // phi = phi^n + dt F; x uses the velocity of the state the rates were taken at.
  template <int Dim>
  void advance(Particles<Dim>& P, Real dt) const {
    detail::for_each_particle(P, [&](std::size_t i) {
      const Real rho = P.rho_n[i] + dt * P.drho[i];
      if (!detail::store_density(P, i, rho, rho_floor_)) return;
      for (int d = 0; d < Dim; ++d) {
        P.x[d][i] = P.x_n[d][i] + dt * P.drift(d, i);
        P.v[d][i] = P.v_n[d][i] + dt * P.acc[d][i];
      }
    });
  }
  Real rho_floor_;
};

class Symplectic {
 public:
  static constexpr const char* name = "symplectic";
  static constexpr bool fresh_rates = false, keeps_history = false, saves_positions = false;
  static constexpr int evaluations_per_step = 1;
  explicit Symplectic(Real rho_floor) : rho_floor_(rho_floor) {}
  std::int64_t memory() const { return 0; }
  void restore(std::int64_t) {}

  template <int Dim, class Rates>
  void step(Particles<Dim>& P, Real dt, Rates&& rates) {
    const Real h = 0.5 * dt;
    detail::for_each_particle(P, [&](std::size_t i) {
      P.rho_n[i] = P.rho[i];
      const Real rho = P.rho[i] + h * P.drho[i];
      if (!detail::store_density(P, i, rho, rho_floor_)) return;
      for (int d = 0; d < Dim; ++d) {
        P.v_n[d][i] = P.v[d][i];
        P.x[d][i] += h * P.drift(d, i);
        P.v[d][i] += h * P.acc[d][i];
      }
    });
    rates();  // F^{n+1/2}
    detail::for_each_particle(P, [&](std::size_t i) {
      const Real e = dt * P.drho[i] / P.rho[i];
      const Real rho = P.rho_n[i] * (2 + e) / (2 - e);
      if (!detail::store_density(P, i, rho, rho_floor_)) return;
      for (int d = 0; d < Dim; ++d) {
        P.v[d][i] = P.v_n[d][i] + dt * P.acc[d][i];
        P.x[d][i] += h * P.drift(d, i);
      }
    });
  }

 private:
  Real rho_floor_;
};

class Verlet {
 public:
  static constexpr const char* name = "verlet";
  static constexpr bool fresh_rates = true, keeps_history = true, saves_positions = false;
  static constexpr int evaluations_per_step = 1;
  Verlet(Real rho_floor, int euler_every) : rho_floor_(rho_floor), euler_every_(std::max(1, euler_every)) {}
  std::int64_t memory() const { return count_; }  // steps taken: where the Euler steps fall
  void restore(std::int64_t m) { count_ = m; }

  template <int Dim, class Rates>
  void step(Particles<Dim>& P, Real dt, Rates&&) {
    // v_n/rho_n hold phi^{n-1}; the first step (and every M-th) is an Euler step.
    const bool euler = count_++ % euler_every_ == 0;
    const Real k = euler ? dt : 2 * dt;
    detail::for_each_particle(P, [&](std::size_t i) {
      const Real base_rho = euler ? P.rho[i] : P.rho_n[i];
      P.rho_n[i] = P.rho[i];
      const Real rho = base_rho + k * P.drho[i];
      if (!detail::store_density(P, i, rho, rho_floor_)) return;
      for (int d = 0; d < Dim; ++d) {
        const Real v_n = P.v[d][i];
        const Real base_v = euler ? v_n : P.v_n[d][i];
        P.x[d][i] += dt * P.drift(d, i) + 0.5 * dt * dt * P.acc[d][i];
        P.v[d][i] = base_v + k * P.acc[d][i];
        P.v_n[d][i] = v_n;
      }
    });
  }

 private:
  Real rho_floor_;
  int euler_every_;
  long count_ = 0;
};

class Beeman {
 public:
  static constexpr const char* name = "beeman";
  static constexpr bool fresh_rates = false, keeps_history = true, saves_positions = false;
  static constexpr int evaluations_per_step = 1;
  explicit Beeman(Real rho_floor) : rho_floor_(rho_floor) {}
  std::int64_t memory() const { return started_ ? 1 : 0; }
  void restore(std::int64_t m) { started_ = m != 0; }

  // Needs F^{n-1} and F^n beside the rates: Particles::enable_history().
  template <int Dim, class Rates>
  void step(Particles<Dim>& P, Real dt, Rates&& rates) {
    const bool first = !started_;
    started_ = true;
    detail::for_each_particle(P, [&](std::size_t i) {
      // acc/drho hold F^n; *_prev hold F^{n-1} (F^n on the first step).
      if (first) {
        for (int d = 0; d < Dim; ++d) P.acc_prev[d][i] = P.acc[d][i];
        P.drho_prev[i] = P.drho[i];
      }
      for (int d = 0; d < Dim; ++d) P.acc_n[d][i] = P.acc[d][i];
      P.drho_n[i] = P.drho[i];
      P.rho_n[i] = P.rho[i];
      const Real rho = P.rho[i] + 0.5 * dt * (3 * P.drho[i] - P.drho_prev[i]);
      if (!detail::store_density(P, i, rho, rho_floor_)) return;
      for (int d = 0; d < Dim; ++d) {
        const Real fn = P.acc[d][i], fp = P.acc_prev[d][i];
        P.v_n[d][i] = P.v[d][i];
        P.x[d][i] += dt * P.drift(d, i) + dt * dt / 6 * (4 * fn - fp);
        P.v[d][i] += 0.5 * dt * (3 * fn - fp);
      }
    });
    rates();  // F^{n+1} at the predicted state
    detail::for_each_particle(P, [&](std::size_t i) {
      const Real rho = P.rho_n[i] + dt / 12 * (5 * P.drho[i] + 8 * P.drho_n[i] - P.drho_prev[i]);
      P.drho_prev[i] = P.drho_n[i];
      if (detail::store_density(P, i, rho, rho_floor_))
        for (int d = 0; d < Dim; ++d)
          P.v[d][i] = P.v_n[d][i] + dt / 12 * (5 * P.acc[d][i] + 8 * P.acc_n[d][i] - P.acc_prev[d][i]);
      for (int d = 0; d < Dim; ++d) P.acc_prev[d][i] = P.acc_n[d][i];
    });
  }

 private:
  Real rho_floor_;
  bool started_ = false;
};

using IntegratorOption = std::variant<PredictorCorrector, Symplectic, Verlet, Beeman>;

}  // namespace damsph
