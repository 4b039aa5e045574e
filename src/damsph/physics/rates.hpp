// The pair loop: every rate of weakly-compressible SPH in one neighbour pass.
//
// Written once as a template over (kernel, viscosity, density diffusion,
// neighbour search). It is
// a gather: each particle sums over its own neighbours in the fixed order of
// the neighbour search, so results are bit-identical for any thread count.
//
// Terms (Monaghan 1992; Monaghan 1994, J. Comput. Phys. 110, 399):
//   continuity  drho_a/dt = sum_b m_b v_ab . grad_a W_ab
//   momentum    dv_a/dt   = -sum_b m_b (P_a/rho_a^2 + P_b/rho_b^2) grad_a W_ab + visc + g
//   XSPH        dx_a/dt   = v_a + eps sum_b (m_b / rhobar_ab) v_ba W_ab   (fluid b only)
//   plus the viscosity term and the density-diffusion term (fluid b only).
// Dynamic boundary particles (Dalrymple & Knio 2001; Crespo et al. 2007)
// take part in continuity and push fluid through their pressure, but do not
// move: their own acceleration is zero. Repulsive surface particles
// (repulsive.hpp) only push: a fluid-wall pair adds the wall's repulsive
// acceleration and nothing else.
//
// Also returns the two time-step limits of Monaghan & Kos (1999):
//   dt_f = min_a sqrt(h / |f_a|),  dt_cv = min_a h / (c_a + max_b |h v_ab.r_ab / (r_ab^2 + eta^2)|).
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <vector>

#include "damsph/core/particles.hpp"
#include "damsph/nsearch/cell_list.hpp"
#include "damsph/physics/boundary.hpp"
#include "damsph/physics/eos.hpp"
#include "damsph/physics/kernel_correction.hpp"
#include "damsph/physics/pair.hpp"
#include "damsph/physics/repulsive.hpp"

namespace damsph {

struct RateLimits {
  Real dt_force = std::numeric_limits<Real>::infinity();  // s
  Real dt_cv = std::numeric_limits<Real>::infinity();     // s
  // sum_a m_a de_a/dt: the rate of change of the fluid's thermal energy
  // (J/s, J/s/m in 2D). Summed in fixed blocks, so reproducible.
  Real thermal_rate = 0;
};

struct RateParams {
  Real gravity = 9.81;   // m/s^2 along -z
  Real xsph_eps = 0.5;
  Real h = 0;            // m
  WallTreatment walls = WallTreatment::Dynamic;
  RepulsiveWall repulsive;  // used when walls == Repulsive
};

// Particles per block of the parallel loop: each block is summed by one
// thread in index order, so block sums (thermal energy) are reproducible.
inline constexpr std::size_t rate_block = 256;

// The pair evaluator shared by compute_rates() and boundary_forces(), so the
// rates, the wall loads and the floating bodies come from the same code.
// Geometry of the pair (a, b) as a sees it: dx = x_a - x_b, r = |dx|, va = v_a.
template <bool UseKgc, int Dim, class Kernel>
DAMSPH_INLINE inline PairContext<Dim> pair_geometry(const Particles<Dim>& P, std::size_t a, std::size_t b,
                                                    const Vec<Dim>& va, const Vec<Dim>& dx, Real r2, Real r,
                                                    const Kernel& kernel, const KernelCorrection<Dim>* kgc) {
  PairContext<Dim> c;
  c.a = a;
  c.b = b;
  c.dx = dx;
  c.r2 = r2;
  const Real grad_f = kernel.grad_factor(r);
  c.vdotr = 0;
  for (int d = 0; d < Dim; ++d) {
    c.vab[d] = va[d] - P.v[d][b];
    c.vdotr += c.vab[d] * dx[d];
    c.grad[d] = grad_f * dx[d];
  }
  if constexpr (UseKgc) c.grad = kgc->apply(a, c.grad);
  return c;
}

// Densities, sound speeds, mass and mu of the pair (rho_a, c_a of a given).
template <int Dim>
DAMSPH_INLINE inline void pair_state(PairContext<Dim>& c, const Particles<Dim>& P, Real rho_a, Real c_a,
                                     const TaitEos& eos, Real h) {
  c.inv_r2_eta2 = 1 / (c.r2 + 0.01 * h * h);
  c.mu = h * c.vdotr * c.inv_r2_eta2;
  c.rho_a = rho_a;
  c.rho_b = P.rho[c.b];
  c.inv_rho_b = 1 / c.rho_b;
  c.inv_rho_sum = 1 / (rho_a + c.rho_b);
  c.c_a = c_a;
  c.c_b = eos.sound_speed(c.rho_b);
  c.mass_b = P.mass;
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

// Thermal energy (Monaghan 1992): de_a/dt = 1/2 sum_b m_b (P_a/rho_a^2 +
// P_b/rho_b^2 + Pi_ab) v_ab . grad_a W_ab, which for any pair force is
// -1/2 dv_a^(b) . v_ab; pairs with a (static) wall particle count in full,
// as the wall keeps no energy. Then kinetic + potential + thermal energy is
// conserved by the pair terms (XSPH and time stepping aside).
namespace detail {
// UseKgc is a compile-time switch so the plain loop carries no per-pair test.
template <bool UseKgc, int Dim, class Kernel, class Viscosity, class Diffusion, class Neighbors>
RateLimits compute_rates_impl(Particles<Dim>& P, const Neighbors& nb, const Kernel& kernel, const Viscosity& visc,
                              const Diffusion& diffusion, const TaitEos& eos, const RateParams& prm,
                              const KernelCorrection<Dim>* kgc) {
  const std::size_t n = P.size();
  const auto fluid = static_cast<std::uint8_t>(Kind::Fluid);

#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) P.p[i] = eos.pressure(P.rho[i]);

  PositionsView<Dim> X;
  for (int d = 0; d < Dim; ++d) X[d] = P.x[d];
  const std::span<const std::uint8_t> kind(P.kind);
  const Real m = P.mass;
  const Real h = prm.h;
  const bool use_xsph = prm.xsph_eps > 0;
  Real dtf = std::numeric_limits<Real>::infinity();
  Real dtcv = std::numeric_limits<Real>::infinity();
  const std::size_t blocks = (n + rate_block - 1) / rate_block;
  std::vector<Real> block_heat(blocks, 0);
  // Wall particles integrate continuity only as dynamic boundaries; mDBC
  // sets their density from the ghost nodes.
  const bool wall_continuity = prm.walls == WallTreatment::Dynamic;
  const bool repulsive = prm.walls == WallTreatment::Repulsive;

  // Dynamic blocks: wall particles are cheap and cluster in index ranges.
  // Each particle's sums do not depend on which thread computes them.
#pragma omp parallel for schedule(dynamic, 1) reduction(min : dtf, dtcv)
  for (std::size_t blk = 0; blk < blocks; ++blk) {
    Real heat = 0;
    const std::size_t end = std::min(n, (blk + 1) * rate_block);
    for (std::size_t i = blk * rate_block; i < end; ++i) {
      const bool fluid_a = P.kind[i] == fluid;
      const Vec<Dim> va = P.vel(i);
      const Real rho_a = P.rho[i];
      const Real pa = P.p[i] / (rho_a * rho_a);
      const Real c_a = eos.sound_speed(rho_a);
      Vec<Dim> acc{};
      Vec<Dim> xs{};
      Real drho = 0;
      Real de = 0;
      Real visc_max = 0;
      if (!fluid_a) {
        // A wall particle: continuity from its fluid neighbours only (the
        // search never visits wall-wall pairs), or nothing at all.
        if (wall_continuity)
          for_each_neighbor_by_kind<Dim>(
              nb, X, kind, i, false,
              [&](std::size_t j, const Vec<Dim>& dx, Real r2) DAMSPH_INLINE {
                const PairContext<Dim> c = pair_geometry<UseKgc>(P, i, j, va, dx, r2, std::sqrt(r2), kernel, kgc);
                drho += m * dot(c.vab, c.grad);
              },
              [](std::size_t, const Vec<Dim>&, Real) {});
        P.drho[i] = drho;
        for (int d = 0; d < Dim; ++d) P.acc[d][i] = P.xsph[d][i] = 0;
        continue;
      }

      // A fluid particle: fluid neighbours (continuity, diffusion,
      // momentum, XSPH), then wall neighbours (continuity and momentum, or
      // the repulsive force alone).
      auto fluid_pair = [&](std::size_t j, const Vec<Dim>& dx, Real r2) DAMSPH_INLINE {
        const Real r = std::sqrt(r2);
        PairContext<Dim> c = pair_geometry<UseKgc>(P, i, j, va, dx, r2, r, kernel, kgc);
        drho += m * dot(c.vab, c.grad);
        pair_state(c, P, rho_a, c_a, eos, h);
        if constexpr (Diffusion::active) drho += diffusion.drho(c);
        const Vec<Dim> da = momentum_pair(c, pa, P.p[j] * c.inv_rho_b * c.inv_rho_b, visc);
        acc += da;
        de -= 0.5 * dot(da, c.vab);
        visc_max = std::max(visc_max, std::abs(c.mu));
        if (use_xsph) {
          const Real w = 2 * m * c.inv_rho_sum * kernel.W(r);  // m / rhobar_ab W
          for (int d = 0; d < Dim; ++d) xs[d] -= w * c.vab[d];
        }
      };
      auto wall_pair = [&](std::size_t j, const Vec<Dim>& dx, Real r2) DAMSPH_INLINE {
        if (repulsive) {
          acc += prm.repulsive.accel<Dim>(P, j, dx, va - P.vel(j), P.x[vertical_axis<Dim>][i]);
          return;
        }
        PairContext<Dim> c = pair_geometry<UseKgc>(P, i, j, va, dx, r2, std::sqrt(r2), kernel, kgc);
        drho += m * dot(c.vab, c.grad);
        pair_state(c, P, rho_a, c_a, eos, h);
        const Vec<Dim> da = momentum_pair(c, pa, P.p[j] * c.inv_rho_b * c.inv_rho_b, visc);
        acc += da;
        de -= dot(da, c.vab);
        visc_max = std::max(visc_max, std::abs(c.mu));
      };
      for_each_neighbor_by_kind<Dim>(nb, X, kind, i, true, fluid_pair, wall_pair);

      P.drho[i] = drho;
      heat += m * de;
      acc[vertical_axis<Dim>] -= prm.gravity;
      for (int d = 0; d < Dim; ++d) {
        P.acc[d][i] = acc[d];
        P.xsph[d][i] = prm.xsph_eps * xs[d];
      }
      const Real f = norm(acc);
      if (f > 0) dtf = std::min(dtf, std::sqrt(h / f));
      dtcv = std::min(dtcv, h / (c_a + visc_max));
    }
    block_heat[blk] = heat;
  }
  Real heat = 0;
  for (const Real b : block_heat) heat += b;
  return {dtf, dtcv, heat};
}
}  // namespace detail

template <int Dim, class Kernel, class Viscosity, class Diffusion, class Neighbors>
RateLimits compute_rates(Particles<Dim>& P, const Neighbors& nb, const Kernel& kernel, const Viscosity& visc,
                         const Diffusion& diffusion, const TaitEos& eos, const RateParams& prm,
                         const KernelCorrection<Dim>* kgc = nullptr) {
  if (kgc) return detail::compute_rates_impl<true>(P, nb, kernel, visc, diffusion, eos, prm, kgc);
  return detail::compute_rates_impl<false>(P, nb, kernel, visc, diffusion, eos, prm, kgc);
}

}  // namespace damsph

namespace damsph {

namespace detail {
template <bool UseKgc, int Dim, class Kernel, class Viscosity, class Neighbors>
std::vector<Vec<Dim>> boundary_forces_impl(Particles<Dim>& P, const Neighbors& nb, const Kernel& kernel,
                                           const Viscosity& visc, const TaitEos& eos,
                                           const KernelCorrection<Dim>* kgc, std::span<const std::uint32_t> targets,
                                           const RepulsiveWall* repulsive) {
  const std::size_t n = P.size();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) P.p[i] = eos.pressure(P.rho[i]);
  std::vector<Vec<Dim>> force(targets.size());
  PositionsView<Dim> X;
  for (int d = 0; d < Dim; ++d) X[d] = P.x[d];
  const std::span<const std::uint8_t> kind(P.kind);
  const Real m = P.mass;
#pragma omp parallel for schedule(static)
  for (std::size_t t = 0; t < targets.size(); ++t) {
    const std::size_t b = targets[t];
    const Real rho_b = P.rho[b];
    const Real pb = P.p[b] / (rho_b * rho_b);
    Vec<Dim> f{};
    auto fluid_pair = [&](std::size_t a, const Vec<Dim>& dx_ba, Real r2) DAMSPH_INLINE {
      const Vec<Dim> dx = dx_ba * Real(-1);  // the pair as the fluid particle a sees it
      const Vec<Dim> va = P.vel(a);
      if (repulsive) {  // the reaction to the repulsive acceleration of a
        f -= repulsive->accel<Dim>(P, b, dx, va - P.vel(b), P.x[vertical_axis<Dim>][a]) * m;
        return;
      }
      PairContext<Dim> c = pair_geometry<UseKgc>(P, a, b, va, dx, r2, std::sqrt(r2), kernel, kgc);
      const Real rho_a = P.rho[a];
      pair_state(c, P, rho_a, eos.sound_speed(rho_a), eos, kernel.h());
      f -= momentum_pair(c, P.p[a] / (rho_a * rho_a), pb, visc) * m;  // reaction on b
    };
    for_each_neighbor_by_kind<Dim>(nb, X, kind, b, false, fluid_pair, [](std::size_t, const Vec<Dim>&, Real) {});
    force[t] = f;
  }
  return force;
}
}  // namespace detail

// Force the fluid exerts on each boundary particle targets[t] (N, or N/m in
// 2D), equal and opposite to the pressure and viscous terms the fluid
// receives from it in compute_rates() (with repulsive walls: -m_a times the
// repulsive acceleration of each fluid particle a), evaluated by the same
// pair functions. Pressures are refreshed from the current densities.
// Gather over each target's fluid neighbours, so the result does not depend
// on the thread count.
template <int Dim, class Kernel, class Viscosity, class Neighbors>
std::vector<Vec<Dim>> boundary_forces(Particles<Dim>& P, const Neighbors& nb, const Kernel& kernel,
                                      Viscosity& visc, const TaitEos& eos, std::span<const std::uint32_t> targets,
                                      const KernelCorrection<Dim>* kgc = nullptr,
                                      const RepulsiveWall* repulsive = nullptr) {
  visc.prepare(P, nb, kernel);
  if (kgc) return detail::boundary_forces_impl<true>(P, nb, kernel, visc, eos, kgc, targets, repulsive);
  return detail::boundary_forces_impl<false>(P, nb, kernel, visc, eos, kgc, targets, repulsive);
}

}  // namespace damsph
