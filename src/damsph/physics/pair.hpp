// Geometry and state shared by every term of one particle pair (a, b), computed
// once per pair in the loop of rates.hpp and handed to each term.
#pragma once

#include <cstddef>

#include "damsph/core/types.hpp"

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
  Real c_a, c_b;     // sound speeds, m/s
  Real mass_b;       // kg
  Real mu;           // h vab.dx / (r2 + eta^2), eta^2 = 0.01 h^2, m/s (set with the densities)
  // Reciprocals the terms share, one division each per pair (set with the
  // densities): 1/(r2 + eta^2), 1/rho_b and 1/(rho_a + rho_b).
  Real inv_r2_eta2, inv_rho_b, inv_rho_sum;
};

}  // namespace damsph
