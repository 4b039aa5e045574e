// The cell list finds exactly the brute-force neighbour pairs: random
// points, lattice points on cell faces, points in the corners and beyond the
// grid, in 2D and 3D.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>
#include <tuple>

#include <omp.h>

#include "damsph/core/particles.hpp"
#include "damsph/nsearch/cell_list.hpp"
#include "damsph/nsearch/near_batch.hpp"

using namespace damsph;

namespace {
template <int Dim>
std::set<std::pair<std::uint32_t, std::uint32_t>> pairs_of(const auto& search,
                                                           const std::array<std::vector<Real>, Dim>& x,
                                                           const std::vector<std::uint32_t>& id) {
  PositionsView<Dim> X;
  for (int d = 0; d < Dim; ++d) X[d] = x[d];
  std::set<std::pair<std::uint32_t, std::uint32_t>> s;
  for (std::size_t i = 0; i < x[0].size(); ++i)
    search.for_each_neighbor(X, i, [&](std::size_t j, const Vec<Dim>& dx, Real r2) {
      Real r2c = 0;
      for (int d = 0; d < Dim; ++d) r2c += dx[d] * dx[d];
      EXPECT_DOUBLE_EQ(r2, r2c);
      s.insert({id[i], id[j]});
    });
  return s;
}

template <int Dim>
void check(std::array<std::vector<Real>, Dim> x, Vec<Dim> lo, Vec<Dim> hi, Real radius) {
  const std::size_t n = x[0].size();
  std::vector<std::uint32_t> id(n);
  for (std::size_t i = 0; i < n; ++i) id[i] = static_cast<std::uint32_t>(i);
  const auto expected = pairs_of<Dim>(BruteForceNeighbors<Dim>(radius), x, id);

  CellList<Dim> cl(lo, hi, radius);
  PositionsView<Dim> X;
  for (int d = 0; d < Dim; ++d) X[d] = x[d];
  std::vector<std::uint32_t> perm, cells;
  cl.build(X, perm, cells);
  // Apply the permutation the way the particle store does.
  std::array<std::vector<Real>, Dim> xs;
  std::vector<std::uint32_t> ids(n);
  for (int d = 0; d < Dim; ++d) xs[d].resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (int d = 0; d < Dim; ++d) xs[d][i] = x[d][perm[i]];
    ids[i] = id[perm[i]];
  }
  std::vector<std::uint32_t> sorted_perm(perm);
  std::sort(sorted_perm.begin(), sorted_perm.end());
  for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(sorted_perm[i], i) << "not a permutation";
  const auto found = pairs_of<Dim>(cl, xs, ids);
  EXPECT_EQ(found, expected);
  EXPECT_FALSE(expected.empty());
}
}  // namespace

TEST(CellList, RandomPoints2D) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<Real> u(-0.1, 1.1);  // some beyond the grid
  std::array<std::vector<Real>, 2> x;
  for (int i = 0; i < 3000; ++i)
    for (int d = 0; d < 2; ++d) x[d].push_back(u(rng));
  check<2>(x, Vec<2>{{0, 0}}, Vec<2>{{1, 1}}, 0.037);
}

TEST(CellList, RandomPoints3D) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<Real> u(0.0, 1.0);
  std::array<std::vector<Real>, 3> x;
  for (int i = 0; i < 4000; ++i)
    for (int d = 0; d < 3; ++d) x[d].push_back(u(rng) * (d == 2 ? 0.5 : 1.0));
  check<3>(x, Vec<3>{{0, 0, 0}}, Vec<3>{{1, 1, 0.5}}, 0.08);
}

// 3D cells are half the radius wide, and the rate pass's query skips the
// rows and row ends that lie beyond the radius (for_each_row_range<true>;
// that it loses no neighbour, points beyond the grid and in clumps
// included, is CellListBatched's check against the plain traversal): the
// ranges it visits hold markedly fewer candidates than the whole 5 x 5 x 5
// block of cells (about two thirds for evenly spread points), which the
// plain traversal visits.
TEST(CellList, RatePassQueryLeavesOutRowsBeyondTheRadius3D) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<Real> u(-0.15, 1.15);
  std::array<std::vector<Real>, 3> x;
  for (int i = 0; i < 5000; ++i) {
    const bool clump = i % 7 == 0;
    for (int d = 0; d < 3; ++d) x[d].push_back(clump ? 0.5 + 0.01 * u(rng) : u(rng) * (d == 2 ? 0.5 : 1.0));
  }
  const Vec<3> lo{{0, 0, 0}}, hi{{1, 1, 0.5}};
  const Real radius = 0.08;
  check<3>(x, lo, hi, radius);

  CellList<3> cl(lo, hi, radius);
  ASSERT_EQ(cl.split(), 2);
  PositionsView<3> X;
  for (int d = 0; d < 3; ++d) X[d] = x[d];
  std::vector<std::uint32_t> perm, cells;
  cl.build(X, perm, cells);
  std::array<std::vector<Real>, 3> xs;
  for (int d = 0; d < 3; ++d)
    for (std::size_t i = 0; i < perm.size(); ++i) xs[d].push_back(x[d][perm[i]]);
  // Candidates visited against those of the whole block, over the points
  // inside the grid away from its faces (where the block is whole).
  std::size_t visited = 0, whole = 0, block = 0;
  const Real w = cl.cell_width();
  for (std::size_t i = 0; i < perm.size(); ++i) {
    const Vec<3> p{{xs[0][i], xs[1][i], xs[2][i]}};
    bool inner = true;
    for (int d = 0; d < 3; ++d) inner = inner && p[d] > lo[d] + 3 * w && p[d] < hi[d] - 3 * w;
    if (!inner || (std::abs(p[0] - 0.5) < 0.2 && std::abs(p[1] - 0.5) < 0.2)) continue;  // not the clump
    cl.for_each_row_range<true>(p, false, [&](std::uint32_t b, std::uint32_t e, bool) { visited += e - b; });
    cl.for_each_row_range(p, false, [&](std::uint32_t b, std::uint32_t e, bool) { whole += e - b; });
    std::int64_t c[3];
    for (int d = 0; d < 3; ++d) c[d] = cl.cell_coord(p[d], d);
    // The whole block: 25 rows of 5 cells, counted from the binned cells.
    for (std::size_t j = 0; j < perm.size(); ++j) {
      bool in = true;
      for (int d = 0; d < 3; ++d) in = in && std::abs(cl.cell_coord(xs[d][j], d) - c[d]) <= 2;
      block += in;
    }
  }
  ASSERT_GT(block, 0u);
  EXPECT_EQ(whole, block) << "without Cull every row of the block is visited whole";
  const double share = static_cast<double>(visited) / static_cast<double>(block);
  EXPECT_LT(share, 0.75) << "visited " << visited << " of " << block;
  EXPECT_GT(share, 0.55) << "visited " << visited << " of " << block;
}

TEST(CellList, LatticeOnCellFacesAndCorners2D) {
  // Spacing = radius/2: many points sit exactly on cell faces and many pairs
  // are at exactly the radius (excluded on both sides, r < radius).
  const Real radius = 0.04;
  std::array<std::vector<Real>, 2> x;
  for (int i = 0; i <= 50; ++i)
    for (int j = 0; j <= 25; ++j) {
      x[0].push_back(i * radius / 2);
      x[1].push_back(j * radius / 2);
    }
  // Corner points of the tank and just outside it.
  for (Real cx : {0.0, 1.0, -1e-12, 1.0 + 1e-12})
    for (Real cz : {0.0, 0.5, -1e-12}) {
      x[0].push_back(cx);
      x[1].push_back(cz);
    }
  check<2>(x, Vec<2>{{0, 0}}, Vec<2>{{1, 0.5}}, radius);
}

TEST(CellList, LatticeOnCellFaces3D) {
  const Real radius = 0.1;
  std::array<std::vector<Real>, 3> x;
  for (int i = 0; i <= 10; ++i)
    for (int j = 0; j <= 10; ++j)
      for (int k = 0; k <= 6; ++k) {
        x[0].push_back(i * 0.05);
        x[1].push_back(j * 0.05);
        x[2].push_back(k * 0.05);
      }
  check<3>(x, Vec<3>{{0, 0, 0}}, Vec<3>{{0.5, 0.5, 0.3}}, radius);
}

TEST(ParticleStore, PermutationMovesEveryRegisteredField) {
  Particles<2> P;
  P.resize(4);
  for (std::uint32_t i = 0; i < 4; ++i) {
    P.id[i] = i;
    P.rho[i] = 1000 + i;
    P.x[0][i] = i;
    P.v_n[1][i] = 10.0 * i;
    P.kind[i] = static_cast<std::uint8_t>(i % 2);
  }
  const std::vector<std::uint32_t> perm{3, 1, 2};  // also drops particle 0
  P.registry.apply_permutation(perm);
  ASSERT_EQ(P.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(P.id[i], perm[i]);
    EXPECT_EQ(P.rho[i], 1000 + perm[i]);
    EXPECT_EQ(P.x[0][i], perm[i]);
    EXPECT_EQ(P.v_n[1][i], 10.0 * perm[i]);
    EXPECT_EQ(P.kind[i], perm[i] % 2);
    EXPECT_EQ(P.acc[0].size(), 3u);
  }
}

// By-kind queries split fluid from boundary neighbours exactly as the brute
// force does by testing kinds; a binned list built without kinds refuses
// them (it has no kind-testing fallback).
TEST(CellListByKind, SplitMatchesKindsAndUnkindedListIsRefused) {
  std::mt19937 gen(7);
  std::uniform_real_distribution<Real> u(0, 1);
  const std::size_t n = 400;
  std::array<std::vector<Real>, 2> x;
  std::vector<std::uint8_t> kind(n);
  for (std::size_t i = 0; i < n; ++i) {
    x[0].push_back(u(gen));
    x[1].push_back(u(gen));
    kind[i] = u(gen) < 0.3 ? std::uint8_t(1) : std::uint8_t(0);
  }
  const Real radius = 0.1;
  CellList<2> cl(Vec<2>{{0, 0}}, Vec<2>{{1, 1}}, radius);
  std::vector<std::uint32_t> perm, cells;
  EXPECT_THROW(require_kinds(cl), std::logic_error) << "a fresh list has no kinds";
  cl.build(PositionsView<2>{x[0], x[1]}, perm, cells);
  EXPECT_THROW(require_kinds(cl), std::logic_error);
  cl.build(PositionsView<2>{x[0], x[1]}, perm, cells, kind);
  EXPECT_NO_THROW(require_kinds(cl));
  std::array<std::vector<Real>, 2> xs;
  std::vector<std::uint8_t> ks(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (int d = 0; d < 2; ++d) xs[d].push_back(x[d][perm[i]]);
    ks[i] = kind[perm[i]];
  }
  const PositionsView<2> X{xs[0], xs[1]};
  const BruteForceNeighbors<2> brute(radius);
  for (const bool walls : {false, true})
    for (std::size_t i = 0; i < n; ++i) {
      std::set<std::size_t> fluid, wall, bf_fluid, bf_wall;
      for_each_neighbor_by_kind<2>(
          cl, X, ks, i, walls, [&](std::size_t j, const Vec<2>&, Real) { fluid.insert(j); },
          [&](std::size_t j, const Vec<2>&, Real) { wall.insert(j); });
      for_each_neighbor_by_kind<2>(
          brute, X, ks, i, walls, [&](std::size_t j, const Vec<2>&, Real) { bf_fluid.insert(j); },
          [&](std::size_t j, const Vec<2>&, Real) { bf_wall.insert(j); });
      ASSERT_EQ(fluid, bf_fluid) << "particle " << i;
      ASSERT_EQ(wall, bf_wall) << "particle " << i;
      for (const std::size_t j : fluid) ASSERT_EQ(ks[j], 0);
      for (const std::size_t j : wall) ASSERT_EQ(ks[j], 1);
      if (!walls) {
        ASSERT_TRUE(wall.empty());
      }
    }
}

namespace {
// One visit of the traversal: which callback, the neighbour, its dx and r2.
struct Visit {
  bool wall;
  std::size_t j;
  std::array<Real, 3> dx;
  Real r2;
  bool operator==(const Visit&) const = default;
};

// The batched traversals of the rate pass (blocks of candidates with their
// hit masks; hits appended straight into a batch) against the plain one:
// the same neighbours in the same order with the same dx and r2 bits, walls
// or not.
// Clumped points put more than one batch block into a cell row, and points
// beyond the grid are clamped into its edge cells.
template <int Dim>
void check_batched(std::uint32_t seed) {
  static_assert(HasRowRanges<CellList<Dim>, Dim>, "the cell list must take the batched path");
  static_assert(!HasRowRanges<BruteForceNeighbors<Dim>, Dim>);
  std::mt19937 gen(seed);
  std::uniform_real_distribution<Real> u(0, 1);
  const std::size_t n = Dim == 2 ? 1500 : 3000;
  std::array<std::vector<Real>, Dim> x;
  std::vector<std::uint8_t> kind(n);
  for (std::size_t i = 0; i < n; ++i) {
    const bool clump = i % 5 == 0;
    for (int d = 0; d < Dim; ++d) x[d].push_back(clump ? 0.4 + 0.02 * u(gen) : 1.2 * u(gen) - 0.1);
    kind[i] = u(gen) < 0.3 ? std::uint8_t(1) : std::uint8_t(0);
  }
  const Real radius = 0.1;
  Vec<Dim> lo, hi;
  for (int d = 0; d < Dim; ++d) lo[d] = 0, hi[d] = 1;
  CellList<Dim> cl(lo, hi, radius);
  PositionsView<Dim> X0;
  for (int d = 0; d < Dim; ++d) X0[d] = x[d];
  std::vector<std::uint32_t> perm, cells;
  cl.build(X0, perm, cells, kind);
  std::array<std::vector<Real>, Dim> xs;
  std::vector<std::uint8_t> ks(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (int d = 0; d < Dim; ++d) xs[d].push_back(x[d][perm[i]]);
    ks[i] = kind[perm[i]];
  }
  PositionsView<Dim> X;
  for (int d = 0; d < Dim; ++d) X[d] = xs[d];
  std::size_t longest = 0;
  for (const bool walls : {false, true})
    for (std::size_t i = 0; i < n; ++i) {
      std::vector<Visit> plain, batched;
      auto rec = [](std::vector<Visit>& v, bool wall) {
        return [&v, wall](std::size_t j, const Vec<Dim>& dx, Real r2) {
          Visit e{wall, j, {0, 0, 0}, r2};
          for (int d = 0; d < Dim; ++d) e.dx[d] = dx[d];
          v.push_back(e);
        };
      };
      for_each_neighbor_by_kind<Dim>(cl, X, ks, i, walls, rec(plain, false), rec(plain, true));
      for_each_neighbor_batched<Dim>(cl, X, ks, i, walls, rec(batched, false), rec(batched, true));
      ASSERT_EQ(batched, plain) << "particle " << i << " walls " << walls;
      longest = std::max(longest, plain.size());
      if (!walls) continue;
      // The rate pass's form: fluid neighbours appended into a batch of 64
      // (emptied when more than 32 wait, and before each wall neighbour).
      std::vector<Visit> appended;
      std::array<std::uint32_t, 64> bj{};
      std::array<Real, 64> br2{};
      std::array<std::array<Real, 64>, Dim> bdx{};
      NearHits<Dim> hits{bj.data(), br2.data(), {}};
      for (int d = 0; d < Dim; ++d) hits.dx[d] = bdx[static_cast<std::size_t>(d)].data();
      std::uint32_t count = 0;
      auto flush = [&] {
        for (std::uint32_t k = 0; k < count; ++k) {
          Visit e{false, bj[k], {0, 0, 0}, br2[k]};
          for (int d = 0; d < Dim; ++d) e.dx[d] = bdx[static_cast<std::size_t>(d)][k];
          appended.push_back(e);
        }
        count = 0;
      };
      auto wall = rec(appended, true);
      for_each_near_appended<Dim>(
          cl, X, i, hits, count,
          [&] {
            if (count > 32) flush();
          },
          [&](std::size_t j, const Vec<Dim>& dx, Real r2) {
            flush();
            wall(j, dx, r2);
          });
      flush();
      ASSERT_EQ(appended, plain) << "particle " << i << " (appended)";
    }
  EXPECT_GT(longest, 2 * NearBatch<Dim>::block) << "the clump should fill several blocks";
}
}  // namespace

TEST(CellListBatched, SameNeighboursOrderAndBitsAsPlainTraversal2D) { check_batched<2>(11); }
TEST(CellListBatched, SameNeighboursOrderAndBitsAsPlainTraversal3D) { check_batched<3>(12); }

namespace {
// Particles in [0, 1]^Dim with a kind each (every fifth a wall), binned by
// `threads` threads; returns the permutation, per particle its neighbour
// count (which reads the cell starts), and the threads that sorted.
template <int Dim>
std::tuple<std::vector<std::uint32_t>, std::vector<int>, int> binned(const std::array<std::vector<Real>, Dim>& x,
                                                                     const std::vector<std::uint8_t>& kind,
                                                                     int threads) {
  Vec<Dim> lo, hi;
  for (int d = 0; d < Dim; ++d) lo[d] = 0, hi[d] = 1;
  CellList<Dim> cells(lo, hi, 0.05);
  PositionsView<Dim> X;
  for (int d = 0; d < Dim; ++d) X[d] = x[d];
  std::vector<std::uint32_t> perm, cell;
  omp_set_num_threads(threads);
  cells.build(X, perm, cell, kind);
  omp_set_num_threads(2);
  std::vector<int> count(x[0].size(), 0);
  for (std::size_t i = 0; i < x[0].size(); ++i)
    cells.for_each_near_split(
        X, Vec<Dim>{}, no_skip, true, [&](std::size_t, const Vec<Dim>&, Real) { ++count[i]; },
        [&](std::size_t, const Vec<Dim>&, Real) { ++count[i]; });
  return {perm, count, cells.sorted_by()};
}
}  // namespace

// The parallel counting sort must give the serial one's permutation: on a
// store sorted by the last build with particles moved since (the
// steady state, a few strays per range), and on an unsorted store (so many
// strays that one thread sorts).
TEST(CellList, ParallelSortIsTheSerialSortBitForBit) {
  const std::size_t n = 30000;
  std::mt19937 rng(7);
  std::uniform_real_distribution<Real> u(0, 1), step(-0.04, 0.04);
  std::array<std::vector<Real>, 2> x;
  for (auto& c : x) c.resize(n);
  std::vector<std::uint8_t> kind(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (auto& c : x) c[i] = u(rng);
    kind[i] = static_cast<std::uint8_t>(i % 5 == 0 ? Kind::Boundary : Kind::Fluid);
  }
  const auto [perm1, count1, by1] = binned<2>(x, kind, 1);
  const auto [perm2, count2, by2] = binned<2>(x, kind, 2);
  EXPECT_EQ(perm1, perm2) << "unsorted store";
  EXPECT_EQ(count1, count2);
  EXPECT_EQ(by2, 1);  // too many strays: one thread
  // Sort the store by that permutation, then move every particle a little.
  std::array<std::vector<Real>, 2> y;
  std::vector<std::uint8_t> k2(n);
  for (int d = 0; d < 2; ++d) y[d].resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (int d = 0; d < 2; ++d) y[d][i] = std::clamp<Real>(x[d][perm1[i]] + step(rng), 0, 1);
    k2[i] = kind[perm1[i]];
  }
  const auto [perm3, count3, by3] = binned<2>(y, k2, 1);
  const auto [perm4, count4, by4] = binned<2>(y, k2, 2);
  EXPECT_EQ(perm3, perm4) << "sorted store, moved";
  EXPECT_EQ(count3, count4);
  EXPECT_EQ(by4, 2);
  std::size_t moved = 0;
  for (std::size_t i = 0; i < n; ++i) moved += perm3[i] != i;
  EXPECT_GT(moved, n / 10);  // the second sort had work to do
}
