// Particle shifting: after each step, fluid particles move a little down the
// gradient of their own number density, which keeps the particles evenly
// spaced (no clumps, no voids) without changing the flow it carries.
//
// Fickian form (Lind et al. 2012, J. Comput. Phys. 231, 1499), with the
// anti-clumping term of Sun et al. 2017 (delta+-SPH, Comput. Methods Appl.
// Mech. Engrg. 315, 25):
//   dr_i = -D sum_j (1 + R (W_ij / W(dx))^n) grad_i W_ij V_j,   V_j = m / rho_j,
// summed over fluid AND wall neighbours (so fluid next to a wall is not
// pushed into it). D (m^2) is one of
//   scaling "velocity": D = C (2h)^2 CFL Ma = 4 C h U_max dt   (Sun et al.:
//     CFL Ma = U_max dt / h, with U_max the largest fluid speed of the step),
//   scaling "fixed":    D = C h^2                              (Lind et al.).
// Free surface (Lind et al.): the divergence of position,
//   div r_i = -sum_j (x_i - x_j) . grad_i W_ij V_j,
// is Dim inside the fluid and about Dim/2 on the surface. A particle with
// div r_i < surface_ratio * Dim (Lind et al.: 1.5 in 2D) is on the free
// surface; it and every fluid particle within its kernel support (the
// kernel of those is cut by the surface too, so their sum pushes outwards)
// form the free-surface region, where the shift loses its component along
//   n_i = -G_i / |G_i|,   G_i = sum_j grad_i W_ij V_j
// (the gradient of the kernel sum points into the water), as in Sun et al.
// A particle with div r_i < splash_ratio * Dim (drops, thin jets) does not
// shift. Walls that know their faces (mDBC: each wall particle's offset to
// its ghost node is twice its distance to the face, along the face normal)
// bound the shift: it never brings a fluid particle closer to a face than
// dx/4 (half the first fluid row's distance on the lattice), nor closer than
// it is. (A bound at dx/2 would ratchet the first rows, which sit near it,
// off the walls: still water then moves.)
// Without that, wherever the wall's side of the sum is light (wall densities
// raised by an impact, corners, a one-row wet bed) the shift pushes fluid
// into the wall a little every step. Every shift is capped at max_shift * dx.
// Optional Taylor correction of the carried fields (off by default):
//   f_i += grad f_i . dr_i,  grad f_i = sum_j (f_j - f_i) grad_i W_ij V_j
// over fluid neighbours, for rho and v.
// Gather form: each particle's shift is computed from the positions before
// any particle moves, then all move; neighbour order is the index's fixed
// order, so the result is the same for any thread count. No state: nothing
// to checkpoint.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "damsph/case/case_config.hpp"
#include "damsph/core/particles.hpp"
#include "damsph/nsearch/cell_list.hpp"

namespace damsph {

// What one application did (for tests and logs).
struct ShiftStats {
  Real max_shift = 0;       // largest |dr|, m
  std::size_t surface = 0;  // particles that kept only the tangential part
  std::size_t splash = 0;   // particles left in place
  std::size_t wall = 0;     // particles whose shift toward a wall face was cut
};

// Work space kept between steps (no state: rewritten at every call).
template <int Dim>
struct ShiftScratch {
  std::array<std::vector<Real>, Dim> dr, normal, shift;
  std::vector<Real> div;
  // correct_fields only: grad rho, grad v (component c, direction d at c * Dim + d) and the corrections.
  std::array<std::vector<Real>, Dim> grho, dv;
  std::array<std::vector<Real>, Dim * Dim> gv;
  std::vector<Real> drho;

  void reset(std::size_t n, bool correct_fields) {
    for (int d = 0; d < Dim; ++d) {
      dr[d].assign(n, 0);
      normal[d].assign(n, 0);
      shift[d].assign(n, 0);
    }
    div.assign(n, Real(Dim));
    if (!correct_fields) return;
    drho.assign(n, 0);
    for (int d = 0; d < Dim; ++d) {
      dv[d].assign(n, 0);
      grho[d].assign(n, 0);
    }
    for (auto& g : gv) g.assign(n, 0);
  }
};

// D (m^2) for this step.
inline Real shifting_strength(const ShiftingConfig& s, Real h, Real u_max, Real dt) {
  return s.scaling == ShiftScaling::Fixed ? s.coefficient * h * h : 4 * s.coefficient * h * u_max * dt;
}

// Largest fluid speed (a max reduction: the same for any thread count).
template <int Dim>
Real max_fluid_speed(const Particles<Dim>& P) {
  Real u2 = 0;
#pragma omp parallel for schedule(static) reduction(max : u2)
  for (std::size_t i = 0; i < P.size(); ++i) {
    if (!P.is_fluid(i)) continue;
    Real s = 0;
    for (int d = 0; d < Dim; ++d) s += P.v[d][i] * P.v[d][i];
    u2 = std::max(u2, s);
  }
  return std::sqrt(u2);
}

namespace detail {
// Pass 1: each fluid particle's unconstrained shift -D sum_j (1 + R (W_ij /
// W(dx))^n) grad W_ij V_j, the surface normal from G = sum_j grad W_ij V_j,
// div r, and (correct_fields) grad rho and grad v.
template <int Dim, class Kernel, class Neighbors>
void unconstrained_shift(const Particles<Dim>& P, const Neighbors& nb, const Kernel& kernel, const ShiftingConfig& s,
                         Real D, Real dx, ShiftScratch<Dim>& w) {
  const std::size_t n = P.size();
  const PositionsView<Dim> X = P.positions();
  const Real m = P.mass;
  const Real inv_wdx = 1 / kernel.W(dx);
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t i = 0; i < n; ++i) {
    if (!P.is_fluid(i)) continue;
    Vec<Dim> g{}, G{}, grho{};
    std::array<Vec<Dim>, Dim> gv{};  // gv[c] = grad of v_c
    Real div = 0;
    nb.for_each_neighbor(X, i, [&](std::size_t j, const Vec<Dim>& xij, Real r2) {
      const Real r = std::sqrt(r2);
      const Real F = kernel.grad_factor(r) * (m / P.rho[j]);  // grad_i W_ij V_j = F x_ij
      const Real q = kernel.W(r) * inv_wdx;
      Real qn = 1;
      for (int k = 0; k < s.exponent; ++k) qn *= q;
      const Real a = 1 + s.anticlump * qn;
      for (int d = 0; d < Dim; ++d) {
        g[d] += a * F * xij[d];
        G[d] += F * xij[d];
      }
      div -= F * r2;
      if (s.correct_fields && P.is_fluid(j)) {
        const Real drho = P.rho[j] - P.rho[i];
        for (int d = 0; d < Dim; ++d) grho[d] += drho * F * xij[d];
        for (int c = 0; c < Dim; ++c) {
          const Real dvc = P.v[c][j] - P.v[c][i];
          for (int d = 0; d < Dim; ++d) gv[c][d] += dvc * F * xij[d];
        }
      }
    });
    w.div[i] = div;
    Vec<Dim> dr = g * (-D);
    const Real gn = norm(G);
    for (int d = 0; d < Dim; ++d) {
      w.dr[d][i] = dr[d];
      w.normal[d][i] = gn > 0 ? -G[d] / gn : 0;
    }
    if (s.correct_fields) {
      w.drho[i] = 0;
      for (int d = 0; d < Dim; ++d) {
        w.grho[d][i] = grho[d];
        for (int c = 0; c < Dim; ++c) w.gv[c * Dim + d][i] = gv[c][d];
      }
    }
  }
}

// Cuts the part of fluid particle i's shift dr that would bring it closer
// than dx/4 to the face of a wall neighbour with a ghost node (or closer
// than it is, if it is already nearer). Faces behind i (round a corner) do
// not bound it. Returns whether dr changed.
template <int Dim, class Neighbors>
bool keep_off_walls(const Particles<Dim>& P, const Neighbors& nb, const PositionsView<Dim>& X, std::size_t i, Real dx,
                    Vec<Dim>& dr) {
  bool cut = false;
  nb.for_each_neighbor(X, i, [&](std::size_t j, const Vec<Dim>& xij, Real) {
    if (P.is_fluid(j)) return;
    Vec<Dim> g;
    for (int d = 0; d < Dim; ++d) g[d] = P.ghost[d][j];
    const Real glen = norm(g);
    if (glen <= 0) return;
    const Vec<Dim> n = g * (1 / glen);        // the face normal, into the fluid
    const Real gap = dot(xij, n) - glen / 2;  // i's distance to the face
    if (gap < 0) return;
    const Real room = std::max(Real(0), gap - dx / 4);  // how much closer it may come
    const Real along = dot(dr, n);
    if (along >= -room) return;
    dr = dr + n * (-room - along);
    cut = true;
  });
  return cut;
}

// Pass 2: the free-surface region is every particle on the surface (its div
// r below the threshold) and every fluid particle within its kernel support;
// there the shift keeps its tangential part only. Splash does not move; walls
// with ghost nodes bound the shift (keep_off_walls); each shift is capped.
// Returns the largest shift and the particle counts.
template <int Dim, class Neighbors>
ShiftStats constrain_shift(const Particles<Dim>& P, const Neighbors& nb, const ShiftingConfig& s, Real dx,
                           ShiftScratch<Dim>& w) {
  const std::size_t n = P.size();
  const PositionsView<Dim> X = P.positions();
  const Real cap = s.max_shift * dx;
  const Real div_surface = s.surface_ratio * Dim, div_splash = s.splash_ratio * Dim;
  const bool faces = P.has_ghosts();
  std::size_t surface = 0, splash = 0, wall = 0;
  Real max_dr2 = 0;
#pragma omp parallel for schedule(dynamic, 256) reduction(+ : surface, splash, wall) reduction(max : max_dr2)
  for (std::size_t i = 0; i < n; ++i) {
    if (!P.is_fluid(i)) continue;
    Vec<Dim> dr, nrm;
    for (int d = 0; d < Dim; ++d) {
      dr[d] = w.dr[d][i];
      nrm[d] = w.normal[d][i];
    }
    if (w.div[i] < div_splash) {
      ++splash;
      dr = Vec<Dim>{};
    } else {
      bool near = w.div[i] < div_surface;
      if (!near)
        nb.for_each_neighbor(X, i, [&](std::size_t j, const Vec<Dim>&, Real) {
          near = near || (P.is_fluid(j) && w.div[j] < div_surface);
        });
      if (near) {
        ++surface;
        dr = dr - nrm * dot(dr, nrm);
      }
      if (faces && keep_off_walls<Dim>(P, nb, X, i, dx, dr)) ++wall;
    }
    const Real len = norm(dr);
    if (len > cap) dr = dr * (cap / len);
    const Real l = std::min(len, cap);
    max_dr2 = std::max(max_dr2, l * l);
    for (int d = 0; d < Dim; ++d) w.shift[d][i] = dr[d];
    if (s.correct_fields) {
      Real c0 = 0;
      for (int d = 0; d < Dim; ++d) c0 += w.grho[d][i] * dr[d];
      w.drho[i] = c0;
      for (int c = 0; c < Dim; ++c) {
        Real t = 0;
        for (int d = 0; d < Dim; ++d) t += w.gv[c * Dim + d][i] * dr[d];
        w.dv[c][i] = t;
      }
    }
  }
  ShiftStats stats;
  stats.max_shift = std::sqrt(max_dr2);
  stats.surface = surface;
  stats.splash = splash;
  stats.wall = wall;
  return stats;
}
}  // namespace detail

// Shifts the fluid particles of P by the Fickian law with strength D (m^2).
// `nb` must index P's current positions (any neighbour index with
// for_each_neighbor(x, i, f(j, x_i - x_j, r2))).
template <int Dim, class Kernel, class Neighbors>
ShiftStats shift_particles(Particles<Dim>& P, const Neighbors& nb, const Kernel& kernel, const ShiftingConfig& s,
                           Real D, Real dx, ShiftScratch<Dim>& w) {
  const std::size_t n = P.size();
  w.reset(n, s.correct_fields);
  if (D <= 0) return {};
  detail::unconstrained_shift(P, nb, kernel, s, D, dx, w);
  const ShiftStats stats = detail::constrain_shift(P, nb, s, dx, w);
  // Every shift was computed from the old positions; now all move.
  for_each_in_ranges(P.threads, n, [&](std::size_t i) {
    if (!P.is_fluid(i)) return;
    for (int d = 0; d < Dim; ++d) P.x[d][i] += w.shift[d][i];
    if (s.correct_fields) {
      P.rho[i] += w.drho[i];
      for (int c = 0; c < Dim; ++c) P.v[c][i] += w.dv[c][i];
    }
  });
  return stats;
}

}  // namespace damsph
