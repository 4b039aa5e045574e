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

#include <omp.h>

#include <algorithm>
#include <atomic>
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
  // Cells along axis d, and how many cells a query spans each way.
  std::int64_t cells_along(int d) const { return n_[d]; }
  int split() const { return split_; }
  Real cell_width() const { return 1 / inv_cell_; }
  // Whether the last build() binned fluid and boundary particles apart.
  bool split_by_kind() const { return groups_ == 2; }

  std::int64_t cell_coord(Real x, int d) const {
    // Clamped to the grid; truncation is the floor above 0, and below it
    // both give cell 0 (no libm call in a portable build).
    const Real t = (x - lo_[d]) * inv_cell_;
    if (!(t > 0)) return 0;
    return static_cast<std::int64_t>(std::min(t, static_cast<Real>(n_[d] - 1)));
  }

  std::size_t cell_of(const PositionsView<Dim>& x, std::size_t i) const {
    std::int64_t c = 0;
    for (int d = 0; d < Dim; ++d) c += cell_coord(x[d][i], d) * stride_[d];
    return static_cast<std::size_t>(c);
  }

  // Bins the particles; `perm` receives new-to-old indices (sorted[i] =
  // old[perm[i]]): a stable counting sort, so within a cell the particles
  // keep their order. `cell` is work space for the cell of each particle.
  // With `kind` (Kind per particle), fluid goes first, then the boundary
  // particles; without, one group.
  // `split`: the thread ranges the positions were written by.
  void build(const PositionsView<Dim>& x, std::vector<std::uint32_t>& perm, std::vector<std::uint32_t>& cell,
             std::span<const std::uint8_t> kind = {}, const ThreadRanges* split = nullptr) {
    if (2 * cells_ >= (std::size_t{1} << 32) - 1) throw std::length_error("cell grid too large");
    const std::size_t n = x[0].size();
    // An empty store is binned by kind too (its kind span is empty as well):
    // a rank's slab may hold no particle for a while.
    groups_ = kind.empty() && n > 0 ? 1 : 2;
    cell_start_.resize(groups_ * cells_ + 1);
    cell.resize(n);
    perm.resize(n);
    const ThreadRanges& ranges = ThreadRanges::or_equal(split);
    const auto fluid = static_cast<std::uint8_t>(Kind::Fluid);
    auto bin = [&](std::size_t i) {
      cell[i] = static_cast<std::uint32_t>(cell_of(x, i) + (!kind.empty() && kind[i] != fluid ? cells_ : 0));
    };
    sorted_by_ = 1;
    if (omp_get_max_threads() == 1 || n < parallel_sort_from) {
      for_each_in_ranges(ranges, n, bin);
      sort_serial(perm, cell);
    } else {
      sort_parallel(perm, cell, ranges, bin);
    }
    cell_start_.back() = static_cast<std::uint32_t>(n);
    if constexpr (checks_enabled) check_binning(perm, cell, kind);
  }

  // Orders each cell's particles in `perm` (from build()) by key[old index]
  // (the particle ids): the binned order is then a function of the
  // particles' cells and ids only, not of the store's earlier order, so a
  // rank holding part of the particles bins its part in the same relative
  // order as one rank holding all (the neighbour sums keep their order).
  // The stable sort leaves each cell nearly in id order (its particles come
  // from a few earlier cells, each in id order): an insertion sort is near
  // linear.
  void order_cells_by(std::span<const std::uint32_t> key, std::vector<std::uint32_t>& perm) const {
    const auto groups = static_cast<std::int64_t>(cell_start_.size() - 1);
#pragma omp parallel for schedule(static, 1024)
    for (std::int64_t c = 0; c < groups; ++c) {
      std::uint32_t* run = perm.data() + cell_start_[static_cast<std::size_t>(c)];
      const std::uint32_t len = cell_start_[static_cast<std::size_t>(c) + 1] - cell_start_[static_cast<std::size_t>(c)];
      for (std::uint32_t a = 1; a < len; ++a) {
        const std::uint32_t moving = run[a];
        const std::uint32_t k = key[moving];
        std::uint32_t b = a;
        for (; b > 0 && key[run[b - 1]] > k; --b) run[b] = run[b - 1];
        run[b] = moving;
      }
    }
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
  //
  // With Cull and 3D cells of half the radius, a row of the 5 x 5 x 5
  // block whose cells all lie farther than the radius from p is skipped, and
  // so is a row's end cell that lies that far: no particle there could pass
  // the distance test, so the neighbours, their order and every sum stay the
  // same, with 30 % fewer candidates. The gaps are measured in cells from
  // p's unclamped grid coordinate, each less a margin far above its
  // rounding (the bound stays on the safe side); an edge cell, which holds
  // the clamped particles beyond the grid, has no bound outward. It pays
  // where most rows hold candidates (the rate pass's fluid particles); for
  // a query among few (a dry wall's ghost node, whose rows are mostly
  // empty) the gaps cost more than they save, and in 2D, with cells of the
  // radius, no row lies beyond it and too few end cells do.
  template <bool Cull = false, class R>
  DAMSPH_INLINE void for_each_row_range(const Vec<Dim>& p, bool walls, R&& on_range) const {
    std::array<std::int64_t, Dim> ci;
    for (int d = 0; d < Dim; ++d) ci[d] = cell_coord(p[d], d);
    const std::int64_t s = split_;
    const std::int64_t x_lo = std::max<std::int64_t>(ci[0] - s, 0);
    const std::int64_t x_hi = std::min<std::int64_t>(ci[0] + s, n_[0] - 1);
    // Cells a..b of the row that starts at cell row_offset.
    auto cells = [&](std::int64_t row_offset, std::int64_t a, std::int64_t b) DAMSPH_INLINE {
      const auto first = static_cast<std::size_t>(row_offset + a);
      const auto last = static_cast<std::size_t>(row_offset + b + 1);
      on_range(cell_start_[first], cell_start_[last], false);
      if (groups_ == 2 && walls) on_range(cell_start_[first + cells_], cell_start_[last + cells_], true);
    };
    auto row = [&](std::int64_t row_offset) DAMSPH_INLINE { cells(row_offset, x_lo, x_hi); };
    const std::int64_t y_lo = std::max<std::int64_t>(ci[1] - s, 0);
    const std::int64_t y_hi = std::min<std::int64_t>(ci[1] + s, n_[1] - 1);
    if constexpr (Dim == 2) {
      for (std::int64_t cy = y_lo; cy <= y_hi; ++cy) row(cy * stride_[1]);
    } else {
      const std::int64_t z_lo = std::max<std::int64_t>(ci[2] - s, 0);
      const std::int64_t z_hi = std::min<std::int64_t>(ci[2] + s, n_[2] - 1);
      if (!Cull || s != 2) {
        for (std::int64_t cz = z_lo; cz <= z_hi; ++cz)
          for (std::int64_t cy = y_lo; cy <= y_hi; ++cy) row(cz * stride_[2] + cy * stride_[1]);
        return;
      }
      // The squared gap, in cells, from p to each of the five cells along
      // each axis (the radius is two cells).
      std::array<std::array<Real, 5>, 3> g2{};
      for (int d = 0; d < 3; ++d) {
        const Real t = (p[d] - lo_[d]) * inv_cell_;
        for (std::int64_t o = -2; o <= 2; ++o) {
          const std::int64_t k = ci[d] + o;
          Real g = 0;
          if (k > 0) g = std::max(g, static_cast<Real>(k) - t);
          if (k < n_[d] - 1) g = std::max(g, t - static_cast<Real>(k + 1));
          g = std::max(Real(0), g - cull_margin);
          g2[static_cast<std::size_t>(d)][static_cast<std::size_t>(o + 2)] = g * g;
        }
      }
      for (std::int64_t cz = z_lo; cz <= z_hi; ++cz)
        for (std::int64_t cy = y_lo; cy <= y_hi; ++cy) {
          const Real taken =
              g2[2][static_cast<std::size_t>(cz - ci[2] + 2)] + g2[1][static_cast<std::size_t>(cy - ci[1] + 2)];
          if (taken >= 4) continue;
          const Real rest = 4 - taken;
          std::int64_t a = x_lo, b = x_hi;
          if (a < ci[0] - 1 && g2[0][0] >= rest) ++a;
          if (b > ci[0] + 1 && g2[0][4] >= rest) --b;
          cells(cz * stride_[2] + cy * stride_[1], a, b);
        }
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

  // Threads that sorted the last build (1: serial, or too many strays).
  int sorted_by() const { return sorted_by_; }

  std::size_t bytes() const {
    std::size_t b = cell_start_.capacity() * sizeof(std::uint32_t);
    for (const auto& s : strays_) b += s.capacity() * sizeof(std::uint32_t);
    return b;
  }

 private:
  // Below this many particles one thread sorts faster than a team pays for
  // its barriers.
  static constexpr std::size_t parallel_sort_from = 8192;
  // for_each_row_range's margin, in cells: some 1e5 times the rounding of
  // a grid coordinate of 1e4 cells.
  static constexpr Real cull_margin = 1e-7;

  // The counting sort of `cell` on one thread: cell_start[c] as the fill
  // cursor of cell c, then the cursors shifted back to starts (no second
  // array per cell).
  void sort_serial(std::vector<std::uint32_t>& perm, const std::vector<std::uint32_t>& cell) {
    const std::size_t n = cell.size();
    std::fill(cell_start_.begin(), cell_start_.end(), 0u);
    for (std::size_t i = 0; i < n; ++i) ++cell_start_[cell[i] + 1];
    for (std::size_t c = 1; c < cell_start_.size(); ++c) cell_start_[c] += cell_start_[c - 1];
    for (std::size_t i = 0; i < n; ++i) perm[cell_start_[cell[i]]++] = static_cast<std::uint32_t>(i);
    for (std::size_t c = cell_start_.size() - 1; c > 0; --c) cell_start_[c] = cell_start_[c - 1];
    cell_start_[0] = 0;
  }

  // The same sort on every thread, with no array per thread and cell. The
  // store is sorted by cell from the last build and particles move less
  // than a cell a step, so the cells of thread t's range are nearly those
  // from the cell of its first particle to the next range's: thread t owns
  // that interval of cells (its counts, starts and cursors in cell_start_)
  // and every particle binned there. The few particles of its range that
  // fall in another thread's interval are strays, listed in index order;
  // the owner places the strays of earlier ranges, then its own, then the
  // strays of later ones, so each cell keeps index order and perm is the
  // serial sort's, bit for bit. A range with too many strays (a store not
  // sorted by cell: the first build) sends the whole sort to one thread.
  template <class Bin>
  void sort_parallel(std::vector<std::uint32_t>& perm, const std::vector<std::uint32_t>& cell,
                     const ThreadRanges& ranges, Bin&& bin) {
    const std::size_t n = cell.size(), total = cell_start_.size() - 1;
    strays_.resize(static_cast<std::size_t>(omp_get_max_threads()));
    interval_sums_.resize(strays_.size());
    std::atomic<bool> too_many{false};
#pragma omp parallel
    {
      const int threads = omp_get_num_threads(), t = omp_get_thread_num();
      const auto mine = ranges.range(t, threads, n);
      for (std::size_t i = mine.lo; i < mine.hi; ++i) bin(i);
#pragma omp barrier
      // Thread k's interval starts at the cell of its range's first
      // particle (kept non-decreasing): [bound(k), bound(k + 1)).
      auto bound = [&](int k) {
        if (k >= threads) return total;
        std::size_t b = 0;
        for (int j = 1; j <= k; ++j) {
          const auto r = ranges.range(j, threads, n);
          if (r.lo < r.hi) b = std::max<std::size_t>(b, cell[r.lo]);
        }
        return b;
      };
      const std::size_t c_lo = bound(t), c_hi = bound(t + 1);
      auto owned = [&](std::uint32_t c) { return c >= c_lo && c < c_hi; };
      std::fill(cell_start_.begin() + static_cast<std::ptrdiff_t>(c_lo),
                cell_start_.begin() + static_cast<std::ptrdiff_t>(c_hi), 0u);
      auto& strays = strays_[static_cast<std::size_t>(t)];
      strays.clear();
      const std::size_t cap = mine.hi - mine.lo < 64 ? 64 : (mine.hi - mine.lo) / 8;
      for (std::size_t i = mine.lo; i < mine.hi; ++i) {
        if (owned(cell[i]))
          ++cell_start_[cell[i]];
        else if (strays.size() < cap)
          strays.push_back(static_cast<std::uint32_t>(i));
        else
          too_many.store(true, std::memory_order_relaxed);
      }
#pragma omp barrier
      if (too_many.load(std::memory_order_relaxed)) {
#pragma omp single
        sort_serial(perm, cell);
      } else {
#pragma omp single nowait
        sorted_by_ = threads;
        const auto me = static_cast<std::size_t>(t), team = static_cast<std::size_t>(threads);
        for (std::size_t j = 0; j < team; ++j)
          if (j != me)
            for (const auto i : strays_[j])
              if (owned(cell[i])) ++cell_start_[cell[i]];
        std::uint32_t sum = 0;  // counts to starts within the interval
        for (std::size_t c = c_lo; c < c_hi; ++c) sum += std::exchange(cell_start_[c], sum);
        interval_sums_[me] = sum;
#pragma omp barrier
        std::uint32_t offset = 0;
        for (std::size_t j = 0; j < me; ++j) offset += interval_sums_[j];
        for (std::size_t c = c_lo; c < c_hi; ++c) cell_start_[c] += offset;
        auto place = [&](std::uint32_t i) {
          if (owned(cell[i])) perm[cell_start_[cell[i]]++] = i;
        };
        for (std::size_t j = 0; j < me; ++j)
          for (const auto i : strays_[j]) place(i);
        for (std::size_t i = mine.lo; i < mine.hi; ++i) place(static_cast<std::uint32_t>(i));
        for (std::size_t j = me + 1; j < team; ++j)
          for (const auto i : strays_[j]) place(i);
        // Each cursor now holds the next cell's start; the interval's first
        // start is the offset.
        for (std::size_t c = c_hi; c-- > c_lo + 1;) cell_start_[c] = cell_start_[c - 1];
        if (c_hi > c_lo) cell_start_[c_lo] = offset;
      }
    }
  }

  Vec<Dim> lo_;
  Real radius_, inv_cell_;
  int split_;
  std::array<std::int64_t, Dim> n_{}, stride_{};
  std::size_t cells_ = 1;                           // cells in the grid
  std::size_t groups_ = 1;                          // 2: fluid and boundary binned apart
  std::vector<std::uint32_t> cell_start_;           // groups_ * cells_ + 1 starts
  std::vector<std::vector<std::uint32_t>> strays_;  // per thread (sort_parallel)
  std::vector<std::uint32_t> interval_sums_;        // per thread (sort_parallel)
  int sorted_by_ = 1;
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
