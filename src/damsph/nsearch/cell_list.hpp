// Cell-linked list on a uniform grid whose cells are one kernel support wide.
//
// build() bins the particles with a stable counting sort and returns the
// permutation that orders them by cell; the caller applies it to every field
// (FieldRegistry::apply_permutation). Queries then assume that sorted order,
// so each row of three neighbouring cells is one contiguous index range.
// Physics sees only for_each_neighbor() and for_each_neighbor_by_kind();
// BruteForceNeighbors has the same interface for tests and debugging.
//
// Built with the particle kinds, the list bins fluid and boundary particles
// apart: all fluid first, then all boundary particles, each group by cell.
// A row of cells is then one fluid range and one boundary range, so a query
// that wants only fluid neighbours (a wall particle's, the mDBC ghosts')
// never looks at a boundary particle: most of a wall's neighbours are walls.
#pragma once

#include <algorithm>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <utility>
#include <vector>

#include "damsph/core/check.hpp"
#include "damsph/core/thread_ranges.hpp"
#include "damsph/core/types.hpp"

namespace damsph {

// "Leave no particle out" for for_each_near().
inline constexpr std::size_t no_skip = static_cast<std::size_t>(-1);

template <int Dim>
class CellList {
 public:
  // The grid covers [lo, hi]; positions outside are clamped into the edge
  // cells (still correct, only slower). radius is the interaction radius;
  // cells are radius / split wide and a query spans split cells each way.
  // In 3D, cells of half the radius (5 x 5 x 5 of them, 125 (r/2)^3 = 15.6
  // r^3) test 42 % fewer candidates than 3 x 3 x 3 cells of the radius (27
  // r^3) for the same 4.2 r^3 sphere; in 2D the gain (30 %) does not pay for
  // four times the cell starts.
  CellList(const Vec<Dim>& lo, const Vec<Dim>& hi, Real radius, int split = Dim == 3 ? 2 : 1)
      : lo_(lo), radius_(radius), split_(split) {
    if (split < 1) throw std::invalid_argument("cell split must be at least 1");
    inv_cell_ = split / radius;
    std::size_t total = 1;
    for (int d = 0; d < Dim; ++d) {
      n_[d] = std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil((hi[d] - lo[d]) * inv_cell_)));
      stride_[d] = static_cast<std::int64_t>(total);
      total *= static_cast<std::size_t>(n_[d]);
    }
    cells_ = total;
    cell_start_.assign(total + 1, 0);
  }

  Real radius() const { return radius_; }
  std::size_t cell_count() const { return cells_; }
  // Whether the last build() binned fluid and boundary particles apart.
  bool split_by_kind() const { return groups_ == 2; }

  std::int64_t cell_coord(Real x, int d) const {
    const auto c = static_cast<std::int64_t>(std::floor((x - lo_[d]) * inv_cell_));
    return std::clamp<std::int64_t>(c, 0, n_[d] - 1);
  }

  std::size_t cell_of(const PositionsView<Dim>& x, std::size_t i) const {
    std::int64_t c = 0;
    for (int d = 0; d < Dim; ++d) c += cell_coord(x[d][i], d) * stride_[d];
    return static_cast<std::size_t>(c);
  }

  // Bins the particles; `perm` receives new-to-old indices (sorted[i] =
  // old[perm[i]]). `cell` is work space for the cell of each particle
  // (computed in parallel; the counting sort itself is serial and cheap).
  // With `kind` (Kind per particle), fluid goes first, then the boundary
  // particles; without, one group.
  // `split`: the thread ranges the positions were written by.
  void build(const PositionsView<Dim>& x, std::vector<std::uint32_t>& perm, std::vector<std::uint32_t>& cell,
             std::span<const std::uint8_t> kind = {}, const ThreadRanges* split = nullptr) {
    if (2 * cells_ >= (std::size_t{1} << 32) - 1) throw std::length_error("cell grid too large");
    const std::size_t n = x[0].size();
    groups_ = kind.empty() ? 1 : 2;
    cell_start_.assign(groups_ * cells_ + 1, 0);
    cell.resize(n);
    const auto fluid = static_cast<std::uint8_t>(Kind::Fluid);
    for_each_in_ranges(ThreadRanges::or_equal(split), n, [&](std::size_t i) {
      cell[i] = static_cast<std::uint32_t>(cell_of(x, i) + (!kind.empty() && kind[i] != fluid ? cells_ : 0));
    });
    for (std::size_t i = 0; i < n; ++i) ++cell_start_[cell[i] + 1];
    for (std::size_t c = 1; c < cell_start_.size(); ++c) cell_start_[c] += cell_start_[c - 1];
    perm.resize(n);
    // Scatter with cell_start[c] as the fill cursor of cell c, then shift
    // the cursors back to starts: no second array per cell.
    for (std::size_t i = 0; i < n; ++i) perm[cell_start_[cell[i]]++] = static_cast<std::uint32_t>(i);
    for (std::size_t c = cell_start_.size() - 1; c > 0; --c) cell_start_[c] = cell_start_[c - 1];
    cell_start_[0] = 0;
    if constexpr (checks_enabled) check_binning(perm, cell, kind);
  }

  // What the queries rely on: cell_start monotonic and ending at n, each
  // particle inside its own cell's range, fluid before boundary.
  void check_binning(std::span<const std::uint32_t> perm, std::span<const std::uint32_t> cell,
                     std::span<const std::uint8_t> kind) const {
    for (std::size_t c = 1; c < cell_start_.size(); ++c)
      DAMSPH_CHECK(cell_start_[c - 1] <= cell_start_[c], "cell_start decreases at cell " + std::to_string(c));
    DAMSPH_CHECK(cell_start_.back() == perm.size(), "cell_start does not end at the particle count");
    const auto fluid = static_cast<std::uint8_t>(Kind::Fluid);
    for (std::size_t k = 0; k < perm.size(); ++k) {
      const std::uint32_t c = cell[perm[k]];
      DAMSPH_CHECK(cell_start_[c] <= k && k < cell_start_[c + 1],
                   "sorted particle " + std::to_string(k) + " lies outside its cell " + std::to_string(c));
      DAMSPH_CHECK(kind.empty() || (kind[perm[k]] == fluid) == (c < cells_),
                   "sorted particle " + std::to_string(k) + " is in the other kind's group");
    }
  }

  // Calls f(j, dx, r2) for every particle j != i with |x_i - x_j|^2 < radius^2,
  // dx = x_i - x_j. Order is fixed by the sorted layout, so sums are
  // reproducible for any thread count.
  template <class F>
  DAMSPH_INLINE void for_each_neighbor(const PositionsView<Dim>& x, std::size_t i, F&& f) const {
    Vec<Dim> xi;
    for (int d = 0; d < Dim; ++d) xi[d] = x[d][i];
    for_each_near(x, xi, i, std::forward<F>(f));
  }

  // The same for an arbitrary point p (skip: an index to leave out, or
  // no_skip): f(j, p - x_j, r2). Fluid neighbours first, then boundary ones
  // (when built with kinds).
  // Inlined into the caller's loop, so that its per-pair sums stay in registers.
  template <class F>
  DAMSPH_INLINE void for_each_near(const PositionsView<Dim>& x, const Vec<Dim>& p, std::size_t skip, F&& f) const {
    for_each_near_split(x, p, skip, true, f, f);
  }

  // Neighbours of i by kind: on_fluid(j, dx, r2) for each fluid j, then,
  // if `walls`, on_wall(j, dx, r2) for each boundary j. Needs a build with
  // kinds (split_by_kind()); see require_kinds() below.
  template <class FF, class FW>
  DAMSPH_INLINE void for_each_neighbor_split(const PositionsView<Dim>& x, std::size_t i, bool walls, FF&& on_fluid,
                                             FW&& on_wall) const {
    Vec<Dim> xi;
    for (int d = 0; d < Dim; ++d) xi[d] = x[d][i];
    for_each_near_split(x, xi, i, walls, on_fluid, on_wall);
  }

  template <class FF, class FW>
  DAMSPH_INLINE void for_each_near_split(const PositionsView<Dim>& x, const Vec<Dim>& p, std::size_t skip, bool walls,
                                         FF&& on_fluid, FW&& on_wall) const {
    visit_near(x, p, skip, walls, on_fluid, on_wall, [](std::uint32_t k) DAMSPH_INLINE { return k; });
  }

  // The contiguous index ranges near p, in the order every query visits
  // them: for each row of cells its fluid range on_range(b, e, false),
  // then, if `walls` (and the list was built with kinds), its boundary
  // range on_range(b, e, true). Places in the binned order.
  template <class R>
  DAMSPH_INLINE void for_each_row_range(const Vec<Dim>& p, bool walls, R&& on_range) const {
    std::array<std::int64_t, Dim> ci;
    for (int d = 0; d < Dim; ++d) ci[d] = cell_coord(p[d], d);
    const std::int64_t s = split_;
    const std::int64_t x_lo = std::max<std::int64_t>(ci[0] - s, 0);
    const std::int64_t x_hi = std::min<std::int64_t>(ci[0] + s, n_[0] - 1);
    auto row = [&](std::int64_t row_offset) DAMSPH_INLINE {
      const auto first = static_cast<std::size_t>(row_offset + x_lo);
      const auto last = static_cast<std::size_t>(row_offset + x_hi + 1);
      on_range(cell_start_[first], cell_start_[last], false);
      if (groups_ == 2 && walls) on_range(cell_start_[first + cells_], cell_start_[last + cells_], true);
    };
    const std::int64_t y_lo = std::max<std::int64_t>(ci[1] - s, 0);
    const std::int64_t y_hi = std::min<std::int64_t>(ci[1] + s, n_[1] - 1);
    if constexpr (Dim == 2) {
      for (std::int64_t cy = y_lo; cy <= y_hi; ++cy) row(cy * stride_[1]);
    } else {
      const std::int64_t z_lo = std::max<std::int64_t>(ci[2] - s, 0);
      const std::int64_t z_hi = std::min<std::int64_t>(ci[2] + s, n_[2] - 1);
      for (std::int64_t cz = z_lo; cz <= z_hi; ++cz)
        for (std::int64_t cy = y_lo; cy <= y_hi; ++cy) row(cz * stride_[2] + cy * stride_[1]);
    }
  }

  // The traversal behind every query. `index` maps a place in the binned
  // order to a store index: the identity when the store was permuted into
  // that order (the solver), the binning's permutation when it was not
  // (IndexCells, for output sampling).
  template <class FF, class FW, class Index>
  DAMSPH_INLINE void visit_near(const PositionsView<Dim>& x, const Vec<Dim>& p, std::size_t skip, bool walls,
                                FF& on_fluid, FW& on_wall, Index index) const {
    const Real r2max = radius_ * radius_;
    auto range = [&](std::uint32_t b, std::uint32_t e, auto& f) DAMSPH_INLINE {
      for (std::uint32_t k = b; k < e; ++k) {
        const std::size_t j = index(k);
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
    for_each_row_range(p, walls, [&](std::uint32_t b, std::uint32_t e, bool wall) DAMSPH_INLINE {
      if (wall)
        range(b, e, on_wall);
      else
        range(b, e, on_fluid);
    });
  }

  std::size_t bytes() const { return cell_start_.capacity() * sizeof(std::uint32_t); }

 private:
  Vec<Dim> lo_;
  Real radius_, inv_cell_;
  int split_;
  std::array<std::int64_t, Dim> n_{}, stride_{};
  std::size_t cells_ = 1;                  // cells in the grid
  std::size_t groups_ = 1;                 // 2: fluid and boundary binned apart
  std::vector<std::uint32_t> cell_start_;  // groups_ * cells_ + 1 starts
};

// O(N^2) twin of CellList with the same query, for tests and debugging.
template <int Dim>
class BruteForceNeighbors {
 public:
  explicit BruteForceNeighbors(Real radius) : radius_(radius) {}
  template <class F>
  void for_each_neighbor(const PositionsView<Dim>& x, std::size_t i, F&& f) const {
    Vec<Dim> xi;
    for (int d = 0; d < Dim; ++d) xi[d] = x[d][i];
    for_each_near(x, xi, i, std::forward<F>(f));
  }
  template <class F>
  void for_each_near(const PositionsView<Dim>& x, const Vec<Dim>& p, std::size_t skip, F&& f) const {
    const Real r2max = radius_ * radius_;
    for (std::size_t j = 0; j < x[0].size(); ++j) {
      if (j == skip) continue;
      Vec<Dim> dx;
      Real r2 = 0;
      for (int d = 0; d < Dim; ++d) {
        dx[d] = p[d] - x[d][j];
        r2 += dx[d] * dx[d];
      }
      if (r2 < r2max) f(j, dx, r2);
    }
  }

 private:
  Real radius_;
};

// By-kind queries on a binned list (CellList, IndexCells) walk its fluid and
// boundary ranges, so it must have been built with kinds: call
// require_kinds() once before the loop. Only other searches (brute force)
// test each neighbour's kind; a binned list has no such fallback, which
// would compile every pair body a second time.
template <class Neighbors>
void require_kinds(const Neighbors& nb) {
  if constexpr (requires { nb.split_by_kind(); })
    if (!nb.split_by_kind())
      throw std::logic_error("neighbour list built without particle kinds; by-kind queries need build(..., kind)");
}

// Neighbours of the point p by kind (skip as in for_each_near): on_fluid
// for fluid neighbours, then on_wall for boundary ones if `walls`.
template <int Dim, class Neighbors, class FF, class FW>
DAMSPH_INLINE inline void for_each_near_by_kind(const Neighbors& nb, const PositionsView<Dim>& x,
                                                std::span<const std::uint8_t> kind, const Vec<Dim>& p, std::size_t skip,
                                                bool walls, FF&& on_fluid, FW&& on_wall) {
  if constexpr (requires { nb.split_by_kind(); }) {
    DAMSPH_CHECK(nb.split_by_kind(), "by-kind query on a list built without kinds");
    nb.for_each_near_split(x, p, skip, walls, on_fluid, on_wall);
  } else {
    const auto fluid = static_cast<std::uint8_t>(Kind::Fluid);
    nb.for_each_near(x, p, skip, [&](std::size_t j, const Vec<Dim>& dx, Real r2) DAMSPH_INLINE {
      if (kind[j] == fluid)
        on_fluid(j, dx, r2);
      else if (walls)
        on_wall(j, dx, r2);
    });
  }
}

// The same for particle i's neighbours.
template <int Dim, class Neighbors, class FF, class FW>
DAMSPH_INLINE inline void for_each_neighbor_by_kind(const Neighbors& nb, const PositionsView<Dim>& x,
                                                    std::span<const std::uint8_t> kind, std::size_t i, bool walls,
                                                    FF&& on_fluid, FW&& on_wall) {
  Vec<Dim> xi;
  for (int d = 0; d < Dim; ++d) xi[d] = x[d][i];
  for_each_near_by_kind<Dim>(nb, x, kind, xi, i, walls, on_fluid, on_wall);
}

}  // namespace damsph
