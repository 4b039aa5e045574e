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
//   optionally Monaghan's tensile correction in the momentum term (fluid b only, tensile.hpp)
//   plus the viscosity term and the density-diffusion term (fluid b only).
// A fluid-wall pair is the wall model's term (boundary/walls.hpp): the
// continuity, pressure and viscosity terms for dynamic boundaries and mDBC,
// the repulsive acceleration alone for repulsive walls.
//
// Also returns the two time-step limits of Monaghan & Kos (1999):
//   dt_f = min_a sqrt(h / |f_a|),  dt_cv = min_a h / (c_a + max_b |h v_ab.r_ab / (r_ab^2 + eta^2)|).
#pragma once

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <stdexcept>
#include <vector>

#include "damsph/core/exact_sum.hpp"
#include "damsph/core/particles.hpp"
#include "damsph/nsearch/cell_list.hpp"
#include "damsph/nsearch/near_batch.hpp"
#include "damsph/physics/boundary/walls.hpp"
#include "damsph/physics/density_diffusion.hpp"
#include "damsph/physics/eos.hpp"
#include "damsph/physics/kernel_correction.hpp"
#include "damsph/physics/pair.hpp"
#include "damsph/physics/tensile.hpp"

namespace damsph {

struct RateLimits {
  Real dt_force = std::numeric_limits<Real>::infinity();  // s
  Real dt_cv = std::numeric_limits<Real>::infinity();     // s
  // sum_a m_a de_a/dt: the rate of change of the fluid's thermal energy
  // (J/s, J/s/m in 2D). Summed exactly (ExactSum), so reproducible.
  Real thermal_rate = 0;
};

// The blocks of rate_block particles one evaluation computes, [lo, hi)
// (default all; the others keep their rates, for a caller that gathers them
// from elsewhere); the particles it leaves out (`skip`, when not empty:
// another rank's, held as neighbours only); and where it adds the exact
// heat of the particles it computed (when not null: a caller that sums it
// over ranks).
struct RateBlocks {
  std::size_t lo = 0;
  std::size_t hi = std::numeric_limits<std::size_t>::max();
  std::span<const std::uint8_t> skip;
  ExactSum* heat = nullptr;
};

struct RateParams {
  Real gravity = 9.81;  // m/s^2 along -z
  Real xsph_eps = 0.5;
  Real h = 0;                 // m
  TensileCorrection tensile;  // fluid-fluid pairs (off unless the case asks)
  WallModel walls;
  RateBlocks blocks;
};

// Particles per block of the parallel loop: each block is summed by one
// thread in index order, so block sums (thermal energy) are reproducible.
inline constexpr std::size_t rate_block = ThreadRanges::block;

// Thermal energy (Monaghan 1992): de_a/dt = 1/2 sum_b m_b (P_a/rho_a^2 +
// P_b/rho_b^2 + Pi_ab) v_ab . grad_a W_ab, which for any pair force is
// -1/2 dv_a^(b) . v_ab; pairs with a (static) wall particle count in full,
// as the wall keeps no energy. Then kinetic + potential + thermal energy is
// conserved by the pair terms (XSPH and time stepping aside).
namespace detail {
// The fluid neighbours of one particle, gathered from the blocks of the
// distance test (in visiting order) for the batched pair maths.
template <int Dim>
struct FluidBatch {
  // Pairs per step of the vector loops (one AVX-512 vector of doubles).
  static constexpr std::uint32_t lanes = 8;
  // The batch is evaluated when one more block might not fit.
  static constexpr std::uint32_t cap = 64;
  static constexpr std::uint32_t full = cap - NearBatch<Dim>::block;
  std::uint32_t n = 0;
  alignas(64) std::uint32_t j[cap];
  alignas(64) Real r2[cap];
  alignas(64) Real dx[Dim][cap];
};

// One evaluation of the rates. UseKgc is a compile-time switch so the plain
// loop carries no per-pair test.
template <bool UseKgc, int Dim, class Kernel, class Viscosity, class Diffusion, class Neighbors>
struct RatePass {
  Particles<Dim>& P;
  const Neighbors& nb;
  const Kernel& kernel;
  const Viscosity& visc;
  const Diffusion& diffusion;
  const TaitEos& eos;
  const RateParams& prm;
  const KernelCorrection<Dim>* kgc;
  PositionsView<Dim> X;
  std::span<const std::uint8_t> kind;
  Real m, h;
  PairTools<Dim, Kernel, Viscosity> tools;
  SimdTarget simd;

  RatePass(Particles<Dim>& P_, const Neighbors& nb_, const Kernel& kernel_, const Viscosity& visc_,
           const Diffusion& diffusion_, const TaitEos& eos_, const RateParams& prm_, const KernelCorrection<Dim>* kgc_)
      : P(P_),
        nb(nb_),
        kernel(kernel_),
        visc(visc_),
        diffusion(diffusion_),
        eos(eos_),
        prm(prm_),
        kgc(kgc_),
        X(P_.positions()),
        kind(P_.kind),
        m(P_.mass),
        h(prm_.h),
        tools{kernel_,
              visc_,
              eos_,
              prm_.h,
              kgc_,
              prm_.tensile.active() ? &prm_.tensile : nullptr,
              prm_.tensile.active() ? 1 / kernel_.W(prm_.tensile.dx) : 0},
        simd(simd_target()) {}

  // A wall particle: continuity from its fluid neighbours only (the search
  // never visits wall-wall pairs) as dynamic boundaries; mDBC sets its
  // density from the ghost node, so nothing at all.
  DAMSPH_INLINE void wall(std::size_t i) const {
    Real drho = 0;
    if (prm.walls.wall_continuity()) {
      const Vec<Dim> va = P.vel(i);
      for_each_neighbor_batched<Dim>(
          nb, X, kind, i, false,
          [&](std::size_t j, const Vec<Dim>& dx, Real r2) DAMSPH_INLINE {
            const PairContext<Dim> c = pair_geometry<UseKgc>(P, i, j, va, dx, r2, std::sqrt(r2), kernel, kgc);
            drho += m * dot(c.vab, c.grad);
          },
          [](std::size_t, const Vec<Dim>&, Real) {});
    }
    P.drho[i] = drho;
    for (int d = 0; d < Dim; ++d) P.acc[d][i] = 0;
    if (P.has_xsph())
      for (int d = 0; d < Dim; ++d) P.xsph[d][i] = 0;
  }

  // The fluid-fluid pairs of one batch: every per-pair quantity over the
  // batch in fixed-trip loops the compiler vectorises (no calls, no
  // branches), each pair's share kept in arrays, then added to the sums
  // pair by pair in the batch's order, as the one-pair-at-a-time loop adds
  // them, so the sums are the same bits. The batch is padded to whole
  // vectors with copies of its first pair (computed, never added).
  DAMSPH_INLINE void fluid_batch_body(const FluidSide<Dim>& a, FluidBatch<Dim>& B, FluidSums<Dim>& s) const {
    using Batch = FluidBatch<Dim>;
    constexpr std::uint32_t L = Batch::lanes;
    const std::uint32_t n = B.n;
    const std::uint32_t np = (n + L - 1) / L * L;
    for (std::uint32_t k = n; k < np; ++k) {
      B.j[k] = B.j[0];
      B.r2[k] = B.r2[0];
      for (int d = 0; d < Dim; ++d) B.dx[d][k] = B.dx[d][0];
    }
    alignas(64) Real vb[Dim][Batch::cap];
    alignas(64) Real rho_b[Batch::cap];
    alignas(64) Real p_b[Batch::cap];
    alignas(64) Real c_b[Batch::cap];
    alignas(64) Real aux[Batch::cap];
    for (std::uint32_t k = 0; k < np; ++k) {
      const std::uint32_t j = B.j[k];
      for (int d = 0; d < Dim; ++d) vb[d][k] = P.v[d][j];
      rho_b[k] = P.rho[j];
      p_b[k] = P.p[j];
    }
    eos.sound_speeds(rho_b, c_b, np);
    if constexpr (HasBatchAux<Diffusion>) diffusion.batch_aux(B.dx[Dim - 1], aux, np);
    // The tensile correction's share of each pair's pressure factor (when on).
    const bool tensile = tools.tensile != nullptr;
    alignas(64) Real tens[Batch::cap];
    if (tensile)
      for (std::uint32_t k = 0; k < np; ++k) {
        const Real inv = 1 / rho_b[k];
        tens[k] = tools.tensile->term(a.tensile, p_b[k] * inv * inv, kernel.W(std::sqrt(B.r2[k])), tools.inv_w_dx);
      }
    alignas(64) Real cont[Batch::cap];
    alignas(64) Real diff[Batch::cap];
    alignas(64) Real de[Batch::cap];
    alignas(64) Real mu[Batch::cap];
    alignas(64) Real da[Dim][Batch::cap];
    for (std::uint32_t k0 = 0; k0 < np; k0 += L) {
      for (std::uint32_t l = 0; l < L; ++l) {
        const std::uint32_t k = k0 + l;
        Vec<Dim> dx, v;
        for (int d = 0; d < Dim; ++d) {
          dx[d] = B.dx[d][k];
          v[d] = vb[d][k];
        }
        const Real r = std::sqrt(B.r2[k]);
        PairContext<Dim> c = pair_geometry<UseKgc>(a.i, B.j[k], a.v, v, dx, B.r2[k], r, kernel, kgc);
        cont[k] = m * dot(c.vab, c.grad);
        pair_state(c, a.rho, a.c, rho_b[k], c_b[k], m, h);
        if constexpr (HasBatchAux<Diffusion>)
          diff[k] = diffusion.drho(c, aux[k]);
        else
          diff[k] = diffusion.drho(c);
        const Real pb = p_b[k] * c.inv_rho_b * c.inv_rho_b;
        const Vec<Dim> dak = momentum_pair(c, a.p_rho2, tensile ? pb + tens[k] : pb, visc);
        for (int d = 0; d < Dim; ++d) da[d][k] = dak[d];
        de[k] = 0.5 * dot(dak, c.vab);
        mu[k] = std::abs(c.mu);
      }
    }
    for (std::uint32_t k = 0; k < n; ++k) {
      s.drho += cont[k];
      if constexpr (Diffusion::active) s.drho += diff[k];
      for (int d = 0; d < Dim; ++d) s.acc[d] += da[d][k];
      s.de -= de[k];
      s.visc_max = std::max(s.visc_max, mu[k]);
    }
    if (prm.xsph_eps > 0) {
      alignas(64) Real xs[Dim][Batch::cap];
      for (std::uint32_t k = 0; k < np; ++k) {
        const Real w = 2 * m * (1 / (a.rho + rho_b[k])) * kernel.W(std::sqrt(B.r2[k]));  // m / rhobar_ab W
        for (int d = 0; d < Dim; ++d) xs[d][k] = w * (a.v[d] - vb[d][k]);
      }
      for (std::uint32_t k = 0; k < n; ++k)
        for (int d = 0; d < Dim; ++d) s.xs[d] -= xs[d][k];
    }
    B.n = 0;
  }

  // fluid_batch_body() built for each instruction set, chosen once per run
  // (simd_target()). Every target does the same IEEE operations in the same
  // order (no FMA contraction: with the clones the library is built with
  // -ffp-contract=off), so the rates are the same bits on every CPU.
  void fluid_batch_baseline(const FluidSide<Dim>& a, FluidBatch<Dim>& B, FluidSums<Dim>& s) const {
    fluid_batch_body(a, B, s);
  }
#if DAMSPH_SIMD_CLONES
  __attribute__((target("avx2"))) void fluid_batch_avx2(const FluidSide<Dim>& a, FluidBatch<Dim>& B,
                                                        FluidSums<Dim>& s) const {
    fluid_batch_body(a, B, s);
  }
  __attribute__((target("avx512f"))) void fluid_batch_avx512(const FluidSide<Dim>& a, FluidBatch<Dim>& B,
                                                             FluidSums<Dim>& s) const {
    fluid_batch_body(a, B, s);
  }
#endif
  DAMSPH_INLINE void fluid_batch(const FluidSide<Dim>& a, FluidBatch<Dim>& B, FluidSums<Dim>& s) const {
#if DAMSPH_SIMD_CLONES
    if (simd == SimdTarget::avx512) return fluid_batch_avx512(a, B, s);
    if (simd == SimdTarget::avx2) return fluid_batch_avx2(a, B, s);
#endif
    fluid_batch_baseline(a, B, s);
  }

  // A fluid particle over a list with row ranges: the fluid neighbours in
  // batches (fluid_batch), each wall neighbour as it comes (the wall
  // model's term) after the fluid pairs visited before it, so every pair is
  // added in the traversal's order.
  DAMSPH_INLINE FluidSums<Dim> fluid_batched(std::size_t i, Real c_a) const {
    const Vec<Dim> va = P.vel(i);
    const Real rho_a = P.rho[i];
    const Real pa = P.p[i] / (rho_a * rho_a);
    FluidSums<Dim> s;
    const FluidSide<Dim> side{i, va, rho_a, pa, c_a, tools.tensile_r(pa)};
    FluidBatch<Dim> B;
    NearHits<Dim> hits{B.j, B.r2, {}};
    for (int d = 0; d < Dim; ++d) hits.dx[d] = B.dx[d];
    auto before_block = [&]() DAMSPH_INLINE {
      if (B.n > FluidBatch<Dim>::full) fluid_batch(side, B, s);
    };
    auto wall_pair = [&](std::size_t j, const Vec<Dim>& dx, Real r2) DAMSPH_INLINE {
      if (B.n > 0) fluid_batch(side, B, s);
      prm.walls.fluid_pair<UseKgc>(P, side, j, dx, r2, tools, s);
    };
    for_each_near_appended<Dim>(nb, X, i, hits, B.n, before_block, wall_pair);
    if (B.n > 0) fluid_batch(side, B, s);
    s.acc[vertical_axis<Dim>] -= prm.gravity;
    return s;
  }

  // A fluid particle: fluid neighbours (continuity, diffusion, momentum,
  // XSPH), then wall neighbours (the wall model's term).
  DAMSPH_INLINE FluidSums<Dim> fluid(std::size_t i, Real c_a) const {
    if constexpr (HasRowRanges<Neighbors, Dim>)
      return fluid_batched(i, c_a);
    else
      return fluid_one_by_one(i, c_a);
  }

  // The same one pair at a time, for searches without row ranges.
  DAMSPH_INLINE FluidSums<Dim> fluid_one_by_one(std::size_t i, Real c_a) const {
    const Vec<Dim> va = P.vel(i);
    const Real rho_a = P.rho[i];
    const Real pa = P.p[i] / (rho_a * rho_a);
    const bool use_xsph = prm.xsph_eps > 0;
    FluidSums<Dim> s;
    const FluidSide<Dim> side{i, va, rho_a, pa, c_a, tools.tensile_r(pa)};
    auto fluid_pair = [&](std::size_t j, const Vec<Dim>& dx, Real r2) DAMSPH_INLINE {
      const Real r = std::sqrt(r2);
      PairContext<Dim> c = pair_geometry<UseKgc>(P, i, j, va, dx, r2, r, kernel, kgc);
      s.drho += m * dot(c.vab, c.grad);
      pair_state(c, P, rho_a, c_a, eos, h);
      if constexpr (Diffusion::active) s.drho += diffusion.drho(c);
      const Real pb = tools.pressure_b(P.p[j] * c.inv_rho_b * c.inv_rho_b, side.tensile, r);
      const Vec<Dim> da = momentum_pair(c, pa, pb, visc);
      s.acc += da;
      s.de -= 0.5 * dot(da, c.vab);
      s.visc_max = std::max(s.visc_max, std::abs(c.mu));
      if (use_xsph) {
        const Real w = 2 * m * c.inv_rho_sum * kernel.W(r);  // m / rhobar_ab W
        for (int d = 0; d < Dim; ++d) s.xs[d] -= w * c.vab[d];
      }
    };
    auto wall_pair = [&](std::size_t j, const Vec<Dim>& dx, Real r2)
                         DAMSPH_INLINE { prm.walls.fluid_pair<UseKgc>(P, side, j, dx, r2, tools, s); };
    for_each_neighbor_batched<Dim>(nb, X, kind, i, true, fluid_pair, wall_pair);
    s.acc[vertical_axis<Dim>] -= prm.gravity;
    return s;
  }

  RateLimits run() {
    const std::size_t n = P.size();
    Real dtf = std::numeric_limits<Real>::infinity();
    Real dtcv = std::numeric_limits<Real>::infinity();
    const std::size_t blocks = (n + rate_block - 1) / rate_block;
    std::vector<ExactSum> thread_heat(static_cast<std::size_t>(omp_get_max_threads()));
    const std::size_t blk_hi = std::min(blocks, prm.blocks.hi);
    // Each thread takes the blocks of its range of the store's split, and
    // times them: the next split balances these times. Each particle's sums
    // do not depend on which thread computes them.
    std::vector<double>& seconds = P.threads.block_seconds();
    seconds.assign(blocks, 0.0);
#pragma omp parallel reduction(min : dtf, dtcv)
    {
      const auto mine = P.threads.range(omp_get_thread_num(), omp_get_num_threads(), n);
      // The pressures first, each thread its own range (every rank all of
      // them: they are its neighbours'), in this region: a barrier costs
      // half a region of its own.
      for (std::size_t i = mine.lo; i < mine.hi; ++i) P.p[i] = eos.pressure(P.rho[i]);
#pragma omp barrier
      const std::size_t lo = std::max(prm.blocks.lo, mine.lo / rate_block);
      const std::size_t hi = std::min(blk_hi, (mine.hi + rate_block - 1) / rate_block);
      for (std::size_t blk = lo; blk < hi; ++blk) {
        const auto t0 = std::chrono::steady_clock::now();
        block(blk, dtf, dtcv, thread_heat[static_cast<std::size_t>(omp_get_thread_num())]);
        seconds[blk] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      }
    }
    P.threads.rebalance(n, omp_get_max_threads());
    ExactSum heat;
    for (const auto& t : thread_heat) heat += t;
    if (prm.blocks.heat) *prm.blocks.heat += heat;
    return {dtf, dtcv, heat.value()};
  }

  // One block's rates: adds its heat, lowers the time-step limits.
  void block(std::size_t blk, Real& dtf, Real& dtcv, ExactSum& heat) {
    const auto fluid_kind = static_cast<std::uint8_t>(Kind::Fluid);
    const std::size_t end = std::min(P.size(), (blk + 1) * rate_block);
    const bool skipping = !prm.blocks.skip.empty();
    for (std::size_t i = blk * rate_block; i < end; ++i) {
      if (skipping && prm.blocks.skip[i] != 0) continue;
      if (P.kind[i] != fluid_kind) {
        wall(i);
        continue;
      }
      const Real c_a = eos.sound_speed(P.rho[i]);
      const FluidSums<Dim> s = fluid(i, c_a);
      P.drho[i] = s.drho;
      heat.add(m * s.de);
      for (int d = 0; d < Dim; ++d) P.acc[d][i] = s.acc[d];
      if (P.has_xsph())
        for (int d = 0; d < Dim; ++d) P.xsph[d][i] = prm.xsph_eps * s.xs[d];
      const Real f = norm(s.acc);
      if (f > 0) dtf = std::min(dtf, std::sqrt(h / f));
      dtcv = std::min(dtcv, h / (c_a + s.visc_max));
    }
  }
};
}  // namespace detail

template <int Dim, class Kernel, class Viscosity, class Diffusion, class Neighbors>
RateLimits compute_rates(Particles<Dim>& P, const Neighbors& nb, const Kernel& kernel, const Viscosity& visc,
                         const Diffusion& diffusion, const TaitEos& eos, const RateParams& prm,
                         const KernelCorrection<Dim>* kgc = nullptr) {
  require_kinds(nb);
  if (prm.xsph_eps > 0 && !P.has_xsph())
    throw std::logic_error("compute_rates: XSPH on, but no xsph arrays (enable_xsph)");
  if (kgc)
    return detail::RatePass<true, Dim, Kernel, Viscosity, Diffusion, Neighbors>(P, nb, kernel, visc, diffusion, eos,
                                                                                prm, kgc)
        .run();
  return detail::RatePass<false, Dim, Kernel, Viscosity, Diffusion, Neighbors>(P, nb, kernel, visc, diffusion, eos, prm,
                                                                               kgc)
      .run();
}

}  // namespace damsph

namespace damsph {

namespace detail {
template <bool UseKgc, int Dim, class Kernel, class Viscosity, class Neighbors>
std::vector<Vec<Dim>> boundary_forces_impl(Particles<Dim>& P, const Neighbors& nb, const Kernel& kernel,
                                           const Viscosity& visc, const TaitEos& eos, const KernelCorrection<Dim>* kgc,
                                           std::span<const std::uint32_t> targets, const WallModel& walls) {
  const std::size_t n = P.size();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) P.p[i] = eos.pressure(P.rho[i]);
  std::vector<Vec<Dim>> force(targets.size());
  const PositionsView<Dim> X = P.positions();
  const std::span<const std::uint8_t> kind(P.kind);
  // The tensile correction acts on fluid-fluid pairs only: none here.
  const PairTools<Dim, Kernel, Viscosity> tools{kernel, visc, eos, kernel.h(), kgc, nullptr, 0};
#pragma omp parallel for schedule(static)
  for (std::size_t t = 0; t < targets.size(); ++t) {
    const std::size_t b = targets[t];
    const Real rho_b = P.rho[b];
    const Real pb = P.p[b] / (rho_b * rho_b);
    Vec<Dim> f{};
    auto fluid_pair = [&](std::size_t a, const Vec<Dim>& dx_ba, Real r2) DAMSPH_INLINE {
      const Vec<Dim> dx = dx_ba * Real(-1);  // the pair as the fluid particle a sees it
      f += walls.reaction<UseKgc>(P, a, b, dx, r2, pb, tools);
    };
    for_each_neighbor_by_kind<Dim>(nb, X, kind, b, false, fluid_pair, [](std::size_t, const Vec<Dim>&, Real) {});
    force[t] = f;
  }
  return force;
}
}  // namespace detail

// Force the fluid exerts on each boundary particle targets[t] (N, or N/m in
// 2D), equal and opposite to the pressure and viscous terms the fluid
// receives from it in compute_rates(): the wall model's reaction
// (boundary/walls.hpp), evaluated by the same pair functions. Pressures are refreshed from the current densities.
// Gather over each target's fluid neighbours, so the result does not depend
// on the thread count.
template <int Dim, class Kernel, class Viscosity, class Neighbors>
std::vector<Vec<Dim>> boundary_forces(Particles<Dim>& P, const Neighbors& nb, const Kernel& kernel, Viscosity& visc,
                                      const TaitEos& eos, std::span<const std::uint32_t> targets,
                                      const KernelCorrection<Dim>* kgc = nullptr,
                                      const WallModel& walls = WallModel{}) {
  require_kinds(nb);
  visc.prepare(P, nb, kernel);
  if (kgc) return detail::boundary_forces_impl<true>(P, nb, kernel, visc, eos, kgc, targets, walls);
  return detail::boundary_forces_impl<false>(P, nb, kernel, visc, eos, kgc, targets, walls);
}

}  // namespace damsph
