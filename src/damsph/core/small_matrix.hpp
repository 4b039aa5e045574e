// Dense solves of the small (Dim+1) x (Dim+1) systems of first-order
// corrections (MLS density filter, mDBC ghost-node extrapolation).
#pragma once

#include <array>
#include <cmath>
#include <utility>

#include "damsph/core/types.hpp"

namespace damsph {

// Solves A x = b by Gaussian elimination with partial pivoting. Returns
// false, leaving x unspecified, when A is near singular relative to its
// largest diagonal entry (e.g. too few neighbours to fix a gradient).
template <int N>
bool solve_small(std::array<std::array<Real, N>, N> A, std::array<Real, N> b, std::array<Real, N>& x,
                 Real rel_tol = 1e-10) {
  Real scale = 0;
  for (int i = 0; i < N; ++i) scale = std::max(scale, std::abs(A[i][i]));
  if (!(scale > 0)) return false;
  for (int c = 0; c < N; ++c) {
    int p = c;
    for (int r = c + 1; r < N; ++r)
      if (std::abs(A[r][c]) > std::abs(A[p][c])) p = r;
    if (std::abs(A[p][c]) < rel_tol * scale) return false;
    std::swap(A[p], A[c]);
    std::swap(b[p], b[c]);
    for (int r = c + 1; r < N; ++r) {
      const Real f = A[r][c] / A[c][c];
      for (int k = c; k < N; ++k) A[r][k] -= f * A[c][k];
      b[r] -= f * b[c];
    }
  }
  for (int r = N - 1; r >= 0; --r) {
    Real s = b[r];
    for (int k = r + 1; k < N; ++k) s -= A[r][k] * x[k];
    x[r] = s / A[r][r];
  }
  return true;
}

}  // namespace damsph
