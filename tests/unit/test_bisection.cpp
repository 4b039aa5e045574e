// Bisection (parallel/bisection.hpp): the regions of a recursive coordinate
// bisection tile the cells, balance the cost within a cell layer, and
// near() and inside() find exactly the regions within reach of a cell.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <random>
#include <set>
#include <vector>

#include "damsph/parallel/bisection.hpp"

using damsph::Bisection;

namespace {
// Particles in a 2D grid of 60 x 12 cells: a dense block (the water, cost
// 8) in the low-x corner 24 cells long and 10 high, a ring of walls (cost 1).
struct Cloud {
  std::vector<Bisection<2>::Cell> cells;
  std::vector<std::uint8_t> cost;
};

Cloud dam_break_cloud() {
  Cloud c;
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> x(0, 23), z(1, 10);
  for (int k = 0; k < 4000; ++k) {
    c.cells.push_back({x(rng), z(rng)});
    c.cost.push_back(8);
  }
  for (int i = 0; i < 60; ++i)
    for (const int j : {0, 11}) {
      c.cells.push_back({i, j});
      c.cost.push_back(1);
    }
  return c;
}

auto cost_of(const Cloud& c) {
  return [&c](std::size_t i) { return c.cost[i]; };
}
}  // namespace

TEST(Bisection, OneRegionOwnsEverything) {
  const Bisection<3> b;
  EXPECT_EQ(b.owner({5, -2, 40}), 0);
  std::vector<int> near;
  b.near({0, 0, 0}, 3, near);
  EXPECT_EQ(near, std::vector<int>{0});
  EXPECT_EQ(b.cuts(), "none");
  const std::vector<Bisection<3>::Cell> none;
  EXPECT_EQ(Bisection<3>::build(
                none, [](std::size_t) { return 1; }, {1, 1, 1}, 1, nullptr)
                .cuts(),
            "none");
}

TEST(Bisection, RegionsBalanceTheCostWithinACellLayer) {
  const Cloud c = dam_break_cloud();
  std::uint64_t total = 0;
  for (const auto w : c.cost) total += w;
  for (int parts = 2; parts <= 7; ++parts) {
    const auto b = Bisection<2>::build(c.cells, cost_of(c), {60, 12}, parts, nullptr);
    std::vector<std::uint64_t> load(static_cast<std::size_t>(parts), 0);
    for (std::size_t i = 0; i < c.cells.size(); ++i) {
      const int r = b.owner(c.cells[i]);
      ASSERT_GE(r, 0);
      ASSERT_LT(r, parts);
      load[static_cast<std::size_t>(r)] += c.cost[i];
    }
    // The heaviest cell layer across the block: 10 cells of about 17
    // particles each (4000 over 24 x 10 cells), cost 8; a region is off its
    // share by at most about one layer a cut above it.
    const double share = static_cast<double>(total) / parts, layer = 10 * 17 * 8 * 1.5;
    const int depth = parts <= 2 ? 1 : parts <= 4 ? 2 : 3;
    for (int r = 0; r < parts; ++r)
      EXPECT_NEAR(static_cast<double>(load[static_cast<std::size_t>(r)]), share, depth * layer)
          << parts << " regions, region " << r;
  }
  // Four regions of a block 24 x 10 cells: the first cut across x (the
  // widest spread, the walls' 60 cells), then the halves (the water's
  // 12 cells and the rest) across x again or across z.
  const auto four = Bisection<2>::build(c.cells, cost_of(c), {60, 12}, 4, nullptr);
  EXPECT_EQ(four.cuts().substr(0, 1), "x") << four.cuts();
}

TEST(Bisection, NearFindsExactlyTheRegionsWithinReach) {
  const Cloud c = dam_break_cloud();
  for (const int parts : {3, 5, 8}) {
    const auto b = Bisection<2>::build(c.cells, cost_of(c), {60, 12}, parts, nullptr);
    // Each cell's owner, over the grid and a margin around it.
    auto owner = [&](int x, int z) { return b.owner({x, z}); };
    for (const int reach : {1, 2, 4})
      for (int x = -3; x < 63; ++x)
        for (int z = -3; z < 15; ++z) {
          std::set<int> expect;
          for (int dx = -reach; dx <= reach; ++dx)
            for (int dz = -reach; dz <= reach; ++dz) expect.insert(owner(x + dx, z + dz));
          std::vector<int> got;
          b.near({x, z}, reach, got);
          ASSERT_TRUE(std::is_sorted(got.begin(), got.end()));
          ASSERT_EQ(std::set<int>(got.begin(), got.end()), expect)
              << parts << " regions, cell (" << x << ", " << z << "), reach " << reach;
          ASSERT_EQ(got.size(), expect.size());
          // inside(): the whole reach in one region, the owner's.
          ASSERT_EQ(b.inside({x, z}, reach, owner(x, z)), got.size() == 1) << x << ", " << z;
        }
  }
}

TEST(Bisection, CutsAcrossTheWidestSpread) {
  // A column of particles 4 cells wide and 40 high: every cut across z.
  std::vector<Bisection<2>::Cell> cells;
  for (int x = 0; x < 4; ++x)
    for (int z = 0; z < 40; ++z) cells.push_back({x, z});
  const auto one = [](std::size_t) { return 1; };
  const auto b = Bisection<2>::build(cells, one, {4, 40}, 4, nullptr);
  EXPECT_EQ(b.cuts(), "z, z, z");
  // Even cost: ten layers a region, the cuts at z = 10, 20, 30.
  for (int z = 0; z < 40; ++z) EXPECT_EQ(b.owner({0, z}), z / 10) << z;
  // Three regions of 40 layers: 13 | 13 | 14 (the low side one region's share, 13.3).
  const auto three = Bisection<2>::build(cells, one, {4, 40}, 3, nullptr);
  EXPECT_EQ(three.owner({0, 12}), 0);
  EXPECT_EQ(three.owner({0, 13}), 1);
}
