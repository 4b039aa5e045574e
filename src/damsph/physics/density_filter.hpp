// Density re-initialisation filters, applied every M steps to the fluid
// (fluid neighbours only; wall densities keep their own evolution).
//
// Shepard (zeroth order): rho_a = sum_b m_b W_ab / sum_b (m_b/rho_b) W_ab,
//   self included; reproduces a constant field exactly.
// MLS (first order; Dilts 1999, IJNME 44, 1115; Colagrossi & Landrini 2003,
//   J. Comput. Phys. 191, 448): rho_a = sum_b m_b W^MLS_ab,
//   W^MLS_ab = (beta_0 + beta . (x_a - x_b)) W_ab, beta = A^-1 e_0,
//   A = sum_b (m_b/rho_b) W_ab [1, x_a - x_b] (x) [1, x_a - x_b];
//   reproduces a linear field exactly, also where the kernel is cut by the
//   free surface. Where A is near singular (isolated particles) it falls
//   back to Shepard.
#pragma once

#include <array>
#include <cmath>
#include <vector>

#include "damsph/core/particles.hpp"
#include "damsph/core/small_matrix.hpp"
#include "damsph/nsearch/cell_list.hpp"

namespace damsph {

enum class FilterKind { None, Shepard, Mls };

// Writes the filtered fluid densities into P.rho. `scratch` holds the new
// values until all are computed (a gather must read the old ones).
template <int Dim, class Kernel, class Neighbors>
void filter_density(Particles<Dim>& P, const Neighbors& nb, const Kernel& kernel, FilterKind kind,
                    std::vector<Real>& scratch) {
  if (kind == FilterKind::None) return;
  const std::size_t n = P.size();
  scratch.resize(n);
  const PositionsView<Dim> X = P.positions();
  const Real m = P.mass;
  const Real w0 = kernel.W(0);
  constexpr int N = Dim + 1;
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t a = 0; a < n; ++a) {
    scratch[a] = P.rho[a];
    if (!P.is_fluid(a)) continue;
    Real num = m * w0, den = m / P.rho[a] * w0;
    std::array<std::array<Real, N>, N> A{};
    A[0][0] = den;
    nb.for_each_neighbor(X, a, [&](std::size_t b, const Vec<Dim>& dx, Real r2) {
      if (!P.is_fluid(b)) return;
      const Real w = kernel.W(std::sqrt(r2));
      num += m * w;
      const Real v = m / P.rho[b] * w;
      den += v;
      if (kind == FilterKind::Mls) {
        const std::array<Real, N> e = [&] {
          std::array<Real, N> t{};
          t[0] = 1;
          for (int d = 0; d < Dim; ++d) t[d + 1] = dx[d];
          return t;
        }();
        for (int i = 0; i < N; ++i)
          for (int j = 0; j < N; ++j) A[i][j] += v * e[i] * e[j];
      }
    });
    std::array<Real, N> beta{}, e0{};
    e0[0] = 1;
    if (kind == FilterKind::Mls && solve_small<N>(A, e0, beta)) {
      Real rho = m * w0 * beta[0];
      nb.for_each_neighbor(X, a, [&](std::size_t b, const Vec<Dim>& dx, Real r2) {
        if (!P.is_fluid(b)) return;
        Real wm = beta[0];
        for (int d = 0; d < Dim; ++d) wm += beta[d + 1] * dx[d];
        rho += m * wm * kernel.W(std::sqrt(r2));
      });
      scratch[a] = rho;
    } else {
      scratch[a] = num / den;
    }
  }
  for_each_in_ranges(P.threads, n, [&](std::size_t a) { P.rho[a] = scratch[a]; });
}

}  // namespace damsph
