// Modified dynamic boundary, mDBC (English et al. 2022, Comput. Part. Mech.
// 9, 911): each wall particle b has a ghost node x_g = x_b + g_b, its mirror
// through the wall face. The fluid density and its gradient at x_g come
// from a first-order corrected interpolation over the fluid neighbours f
// (V_f = m/rho_f, W and grad W taken at x_g - x_f):
//   [ sum V W        sum V (x_f - x_g)^T W       ] [rho_g     ]   [ sum m W      ]
//   [ sum V grad W   sum V grad W (x_f - x_g)^T  ] [grad rho_g] = [ sum m grad W ]
// and rho_b = rho_g + (x_b - x_g) . grad rho_g, floored at rho0. Where the
// fluid covers less than half of the kernel at the ghost (sum V W < 0.5:
// thin films, the wave front) it falls back to Shepard, rho_g = sum m W /
// sum V W, and below 0.1 (a dry wall) to rho0. With the smooth transition
// (an option) Shepard's value passes into the extrapolation over a ramp of
// the coverage above 0.5 instead of at a step, so that a wall particle's
// density does not jump when the coverage crosses 0.5 (a one-sample spike
// of up to p* = 18 at a wall sensor in a dam break). The ramp ends at 0.6,
// below the coverage of a submerged wall with Wendland at h = 1.3 dx (0.62
// at a 2D corner or a 3D edge, 0.78 on a face; 0.49 at a 3D corner, Shepard
// in both rules); in still water only the wall particles at the water line
// read differently. It is not the default: in the same dam break it doubled
// the raw peak at the sensor 3 mm above the floor at four of five spacings
// (docs/impact-loads.md, "The mDBC coverage step"). Wall particles do not
// integrate continuity. Their velocity is the wall's (no-slip), or for the
// viscous terms the fluid's mirrored across the wall (free slip).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>

#include "damsph/core/particles.hpp"
#include "damsph/core/small_matrix.hpp"
#include "damsph/nsearch/cell_list.hpp"
#include "damsph/physics/boundary/dynamic.hpp"
#include "damsph/physics/boundary/sample.hpp"

namespace damsph {

// How the ghost density passes from Shepard's value to the extrapolation.
struct GhostRule {
  Real rho0 = 1000;     // the density floor, kg/m^3
  bool smooth = false;  // a ramp instead of a step at the corrected threshold
  // Coverage thresholds: rho0 below `dry`, Shepard above, the extrapolation
  // above `corrected`; with `smooth` the extrapolation's weight rises from 0
  // to 1 over the `ramp` above `corrected`. (Why `dry` has no ramp:
  // docs/case-file.md, "Modified dynamic boundary".)
  static constexpr Real dry = 0.1, corrected = 0.5, ramp = 0.1;
};

// 0 at s <= 0, 1 at s >= 1, smooth (C1) between.
inline Real smooth_ramp(Real s) {
  s = std::clamp(s, Real(0), Real(1));
  return s * s * (3 - 2 * s);
}

// Wall particle b's density from its ghost node (the formula above), at
// x_g - reach g_b: reach 1 is the particle itself (the pair loop's value),
// 1/2 the wall face between a first-layer particle and its ghost (the
// sensors, output/sensors.hpp). The integrators carry a wall particle's
// stored density from the step's start, so between steps only this
// evaluation gives the ghost value the pair loop used.
template <int Dim, class Kernel, class Neighbors>
Real mdbc_density(const Particles<Dim>& P, const Neighbors& nb, const Kernel& kernel, const GhostRule& rule,
                  const PositionsView<Dim>& X, std::size_t b, Real reach = 1) {
  const Real rho0 = rule.rho0;
  const std::span<const std::uint8_t> kind(P.kind);
  const Real m = P.mass;
  constexpr int N = Dim + 1;
  Vec<Dim> xg, g;
  for (int d = 0; d < Dim; ++d) {
    g[d] = P.ghost[d][b];
    xg[d] = P.x[d][b] + g[d];
  }
  std::array<std::array<Real, N>, N> A{};
  std::array<Real, N> rhs{};
  auto fluid_node = [&](std::size_t f, const Vec<Dim>& d_gf, Real r2) DAMSPH_INLINE {
    const Real r = std::sqrt(r2);
    const Real w = kernel.W(r), gf = kernel.grad_factor(r);
    const Real V = m / P.rho[f];
    std::array<Real, N> row{};  // [W, grad W] at x_g - x_f
    row[0] = w;
    for (int d = 0; d < Dim; ++d) row[d + 1] = gf * d_gf[d];
    for (int i = 0; i < N; ++i) {
      A[i][0] += V * row[i];
      for (int j = 0; j < Dim; ++j) A[i][j + 1] += V * row[i] * (-d_gf[j]);  // x_f - x_g
      rhs[i] += m * row[i];
    }
  };
  for_each_near_by_kind<Dim>(nb, X, kind, xg, no_skip, false, fluid_node, [](std::size_t, const Vec<Dim>&, Real) {});
  // A[0][0] = sum V W is the kernel's fluid coverage at the ghost (1 when
  // full): the gradient is trusted only where at least half is covered.
  const Real cov = A[0][0];
  std::array<Real, N> sol{};
  auto corrected = [&] {
    Real r = sol[0];
    for (int d = 0; d < Dim; ++d) r -= reach * g[d] * sol[d + 1];  // x_b - x_g = -g
    return r;
  };
  // The extrapolation's weight: 0 up to the threshold, 1 above it (step) or
  // past the ramp (smooth); outside the ramp the values are the step's, bit
  // for bit.
  const Real trust = !(cov > GhostRule::corrected) ? Real(0)
                     : rule.smooth                 ? smooth_ramp((cov - GhostRule::corrected) / GhostRule::ramp)
                                                   : Real(1);
  Real rho = cov > GhostRule::dry ? rhs[0] / cov : rho0;  // Shepard, or a dry wall
  if (trust > 0 && solve_small<N>(A, rhs, sol, 1e-3)) rho = trust < 1 ? rho + trust * (corrected() - rho) : corrected();
  return std::max(rho, rho0);
}

template <int Dim, class Kernel, class Neighbors>
void mdbc_update(Particles<Dim>& P, const Neighbors& nb, const Kernel& kernel, const GhostRule& rule) {
  require_kinds(nb);
  const std::size_t n = P.size();
  const PositionsView<Dim> X = P.positions();
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t b = 0; b < n; ++b) {
    if (P.is_fluid(b)) continue;
    P.rho[b] = mdbc_density<Dim>(P, nb, kernel, rule, X, b);
  }
}

// The wall model: ghost offsets at set-up, the ghost densities before each
// evaluation, and the dynamic boundary's fluid-wall pair and reaction.
struct MdbcWall {
  static constexpr bool wall_continuity = false;
  GhostRule ghost;         // the density floor and the coverage transition
  bool free_slip = false;  // viscosity sees the mirrored velocity (physics/pair.hpp)

  template <int Dim>
  static void enable_fields(Particles<Dim>& P) {
    P.enable_ghosts();
  }
  template <int Dim>
  static void set_up(Particles<Dim>& P, std::size_t i, const WallSample<Dim>& s) {
    for (int d = 0; d < Dim; ++d) P.ghost[d][i] = s.ghost[d];
  }
  template <int Dim, class Kernel, class Neighbors>
  void prepare(Particles<Dim>& P, const Neighbors& nb, const Kernel& kernel) const {
    mdbc_update<Dim>(P, nb, kernel, ghost);
  }
};

}  // namespace damsph
