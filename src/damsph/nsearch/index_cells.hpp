// A cell index over particles left where they are: the same grid and
// queries as CellList, but binning produces an index (cell order -> store
// index) instead of a permutation to apply. Output sampling (forces on
// bodies, probes) uses it so that reading the state never reorders the
// store: a reorder, even one that keeps every field, changes later
// neighbour orders and so the bits of the solution.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "damsph/nsearch/cell_list.hpp"

namespace damsph {

template <int Dim>
class IndexCells {
 public:
  IndexCells(const Vec<Dim>& lo, const Vec<Dim>& hi, Real radius) : lo_(lo), radius_(radius) {
    inv_cell_ = 1 / radius;
    std::size_t total = 1;
    for (int d = 0; d < Dim; ++d) {
      n_[d] = std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil((hi[d] - lo[d]) * inv_cell_)));
      stride_[d] = static_cast<std::int64_t>(total);
      total *= static_cast<std::size_t>(n_[d]);
    }
    if (total >= (std::size_t{1} << 32) - 1) throw std::length_error("cell grid too large");
    cell_start_.assign(total + 1, 0);
  }

  // Bins the positions (stable: within a cell, store order).
  void build(const PositionsView<Dim>& x) {
    const std::size_t n = x[0].size();
    cell_.resize(n);
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      std::int64_t c = 0;
      for (int d = 0; d < Dim; ++d) c += coord(x[d][i], d) * stride_[d];
      cell_[i] = static_cast<std::uint32_t>(c);
    }
    std::fill(cell_start_.begin(), cell_start_.end(), 0);
    for (std::size_t i = 0; i < n; ++i) ++cell_start_[cell_[i] + 1];
    for (std::size_t c = 1; c < cell_start_.size(); ++c) cell_start_[c] += cell_start_[c - 1];
    order_.resize(n);
    for (std::size_t i = 0; i < n; ++i) order_[cell_start_[cell_[i]]++] = static_cast<std::uint32_t>(i);
    for (std::size_t c = cell_start_.size() - 1; c > 0; --c) cell_start_[c] = cell_start_[c - 1];
    cell_start_[0] = 0;
  }

  // f(j, x_i - x_j, r2) for every j != i within the radius (store indices).
  template <class F>
  void for_each_neighbor(const PositionsView<Dim>& x, std::size_t i, F&& f) const {
    Vec<Dim> xi;
    for (int d = 0; d < Dim; ++d) xi[d] = x[d][i];
    for_each_near(x, xi, i, f);
  }

  template <class F>
  void for_each_near(const PositionsView<Dim>& x, const Vec<Dim>& p, std::size_t skip, F&& f) const {
    std::array<std::int64_t, Dim> lo, hi;
    for (int d = 0; d < Dim; ++d) {
      const auto c = coord(p[d], d);
      lo[d] = std::max<std::int64_t>(c - 1, 0);
      hi[d] = std::min<std::int64_t>(c + 1, n_[d] - 1);
    }
    const Real r2max = radius_ * radius_;
    auto row = [&](std::int64_t offset) {
      const auto b = cell_start_[static_cast<std::size_t>(offset + lo[0])];
      const auto e = cell_start_[static_cast<std::size_t>(offset + hi[0] + 1)];
      for (std::uint32_t k = b; k < e; ++k) {
        const std::size_t j = order_[k];
        if (j == skip) continue;
        Vec<Dim> dx;
        Real r2 = 0;
        for (int d = 0; d < Dim; ++d) {
          dx[d] = p[d] - x[d][j];
          r2 += dx[d] * dx[d];
        }
        if (r2 < r2max) f(j, dx, r2);
      }
    };
    if constexpr (Dim == 2) {
      for (std::int64_t cy = lo[1]; cy <= hi[1]; ++cy) row(cy * stride_[1]);
    } else {
      for (std::int64_t cz = lo[2]; cz <= hi[2]; ++cz)
        for (std::int64_t cy = lo[1]; cy <= hi[1]; ++cy) row(cz * stride_[2] + cy * stride_[1]);
    }
  }

  std::size_t bytes() const { return (cell_start_.capacity() + order_.capacity() + cell_.capacity()) * 4; }

 private:
  std::int64_t coord(Real x, int d) const {
    return std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor((x - lo_[d]) * inv_cell_)), 0, n_[d] - 1);
  }
  Vec<Dim> lo_;
  Real radius_, inv_cell_;
  std::array<std::int64_t, Dim> n_{}, stride_{};
  std::vector<std::uint32_t> cell_start_, order_, cell_;
};

}  // namespace damsph
