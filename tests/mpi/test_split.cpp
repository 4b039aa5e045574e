// The rate pass's split between ranks (parallel/ranks.hpp): contiguous
// ranges in order that cover every block once, each within one block's
// weight of its share, for any rank count, and the same split every call.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

#include "damsph/parallel/ranks.hpp"

namespace {
using damsph::IndexRange;
using damsph::split_balanced;

void expect_balanced_cover(const std::vector<std::size_t>& w, int parts) {
  const auto s = split_balanced(w, parts);
  ASSERT_EQ(s.size(), static_cast<std::size_t>(parts));
  EXPECT_EQ(s.front().lo, 0u);
  EXPECT_EQ(s.back().hi, w.size());
  const std::size_t total = std::accumulate(w.begin(), w.end(), std::size_t{0});
  const std::size_t wmax = w.empty() ? 0 : *std::max_element(w.begin(), w.end());
  std::size_t prefix = 0;
  for (std::size_t r = 0; r < s.size(); ++r) {
    ASSERT_LE(s[r].lo, s[r].hi) << "part " << r;
    if (r > 0) {
      ASSERT_EQ(s[r].lo, s[r - 1].hi) << "parts " << r - 1 << " and " << r << " must touch";
    }
    prefix += std::accumulate(w.begin() + static_cast<std::ptrdiff_t>(s[r].lo),
                              w.begin() + static_cast<std::ptrdiff_t>(s[r].hi), std::size_t{0});
    // Each boundary is within one item's weight of its target total (r + 1) / parts.
    const double target = static_cast<double>(total) * static_cast<double>(r + 1) / parts;
    EXPECT_LE(std::abs(static_cast<double>(prefix) - target), static_cast<double>(wmax))
        << "part " << r << " of " << parts;
  }
  EXPECT_EQ(prefix, total);
  EXPECT_EQ(split_balanced(w, parts), s) << "the same weights give the same split";
}
}  // namespace

TEST(RankSplit, UniformWeightsGiveEqualParts) {
  const std::vector<std::size_t> w(12, 5);
  const auto s = split_balanced(w, 4);
  for (int r = 0; r < 4; ++r) EXPECT_EQ(s[static_cast<std::size_t>(r)].size(), 3u) << "part " << r;
  const auto one = split_balanced(w, 1);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0], (IndexRange{0, 12}));
}

// Heavy (fluid) blocks on one side, light (wall) blocks on the other: the
// light side's part takes more blocks.
TEST(RankSplit, FollowsTheWeightNotTheCount) {
  std::vector<std::size_t> w(20, 1);
  for (std::size_t b = 0; b < 5; ++b) w[b] = 100;
  const auto s = split_balanced(w, 2);
  EXPECT_EQ(s[0], (IndexRange{0, 3}));  // 300 of 515; the boundary at 2 blocks (200) is farther from 257.5
  EXPECT_EQ(s[1], (IndexRange{3, 20}));
}

TEST(RankSplit, RandomWeightsAnyRankCountBalancedContiguousComplete) {
  std::mt19937 rng(7);
  for (const std::size_t blocks : {1u, 2u, 3u, 7u, 64u, 1000u}) {
    std::vector<std::size_t> w(blocks);
    for (auto& x : w) x = std::uniform_int_distribution<std::size_t>(0, 2048)(rng);
    for (const int parts : {1, 2, 3, 4, 5, 8, 17, 64}) expect_balanced_cover(w, parts);
  }
}

// More ranks than blocks, or no weight at all: some parts are empty, the
// ranges still cover every block once.
TEST(RankSplit, MoreRanksThanBlocksAndZeroWeights) {
  expect_balanced_cover({3, 9}, 5);
  expect_balanced_cover({}, 3);
  const auto s = split_balanced(std::vector<std::size_t>(6, 0), 3);
  EXPECT_EQ(s[0], (IndexRange{0, 2}));
  EXPECT_EQ(s[1], (IndexRange{2, 4}));
  EXPECT_EQ(s[2], (IndexRange{4, 6}));
  EXPECT_THROW(split_balanced(std::vector<std::size_t>(3, 1), 0), std::invalid_argument);
}

// Outside mpirun the library is one rank: every exchange leaves the data.
TEST(RankSplit, OneRankOutsideMpirun) {
  const auto r = damsph::Ranks::world();
  EXPECT_EQ(r.size, 1);
  EXPECT_TRUE(r.root());
  std::vector<damsph::Real> v{1, 2, 3};
  const std::vector<IndexRange> parts{{0, 3}};
  r.allgather(v, parts);
  EXPECT_EQ(v, (std::vector<damsph::Real>{1, 2, 3}));
  EXPECT_EQ(r.min(2.5), 2.5);
  EXPECT_TRUE(r.any(true));
  EXPECT_FALSE(r.any(false));
}
