#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <vector>

#include "damsph/core/thread_ranges.hpp"

using damsph::ThreadRanges;

namespace {
// The ranges of n particles for `threads` threads, checked to tile [0, n)
// in order.
std::vector<ThreadRanges::Range> tiles(const ThreadRanges& s, std::size_t n, int threads) {
  std::vector<ThreadRanges::Range> r;
  std::size_t next = 0;
  for (int t = 0; t < threads; ++t) {
    r.push_back(s.range(t, threads, n));
    EXPECT_EQ(r.back().lo, next) << "thread " << t;
    EXPECT_LE(r.back().lo, r.back().hi) << "thread " << t;
    next = r.back().hi;
  }
  EXPECT_EQ(next, n);
  return r;
}
}  // namespace

TEST(ThreadRanges, UnbalancedSplitIsEqualBlocks) {
  const ThreadRanges s;
  const auto r = tiles(s, 10 * ThreadRanges::block + 7, 2);
  EXPECT_EQ(r[0].hi, 5 * ThreadRanges::block);  // 11 blocks: 5 and 6
  tiles(s, 3, 4);                               // fewer particles than threads: some ranges empty
}

TEST(ThreadRanges, BalanceGivesEachThreadAnEqualShareOfTheCost) {
  // Cheap blocks at the end (walls sort last): the split moves toward them.
  std::vector<double> cost(100, 1.0);
  for (std::size_t b = 80; b < 100; ++b) cost[b] = 0.1;
  const std::size_t n = 100 * ThreadRanges::block;
  ThreadRanges s;
  s.balance(cost, n, 2);
  const auto r = tiles(s, n, 2);
  auto share = [&](const ThreadRanges::Range& x) {
    double c = 0;
    for (std::size_t b = x.lo / ThreadRanges::block; b < x.hi / ThreadRanges::block; ++b) c += cost[b];
    return c;
  };
  // Total 82: each thread within one block's cost of 41.
  EXPECT_NEAR(share(r[0]), 41, 1.0);
  EXPECT_NEAR(share(r[1]), 41, 1.0);
  EXPECT_EQ(r[0].hi, 41 * ThreadRanges::block);
  s.balance(cost, n, 4);
  const auto r4 = tiles(s, n, 4);
  for (const auto& x : r4) EXPECT_NEAR(share(x), 20.5, 1.0);
}

TEST(ThreadRanges, SplitForAnotherCountFallsBackToEqualBlocks) {
  std::vector<double> cost(10, 1.0);
  cost[0] = 100;
  ThreadRanges s;
  s.balance(cost, 10 * ThreadRanges::block, 2);
  EXPECT_EQ(s.range(0, 2, 10 * ThreadRanges::block).hi, ThreadRanges::block);
  // Particles removed since, or another team size: equal blocks again.
  EXPECT_EQ(tiles(s, 9 * ThreadRanges::block, 2)[0].hi, 4 * ThreadRanges::block);
  EXPECT_EQ(tiles(s, 10 * ThreadRanges::block, 3)[0].hi, 3 * ThreadRanges::block);
  // Nothing measured: equal blocks.
  s.balance(std::vector<double>(10, 0.0), 10 * ThreadRanges::block, 2);
  EXPECT_EQ(tiles(s, 10 * ThreadRanges::block, 2)[0].hi, 5 * ThreadRanges::block);
}

TEST(ThreadRanges, LoopVisitsEveryParticleOnceOnTheThreadOfItsRange) {
  const std::size_t n = 7 * ThreadRanges::block + 3;
  std::vector<double> cost(8, 1.0);
  cost[7] = 5;
  ThreadRanges s;
  s.balance(cost, n, 2);
  omp_set_num_threads(2);
  std::vector<int> visits(n, 0), thread(n, -1);
  damsph::for_each_in_ranges(s, n, [&](std::size_t i) {
    ++visits[i];
    thread[i] = omp_get_thread_num();
  });
  const int team = static_cast<int>(*std::max_element(thread.begin(), thread.end())) + 1;
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_EQ(visits[i], 1) << i;
    const auto r = s.range(thread[i], team, n);
    EXPECT_TRUE(r.lo <= i && i < r.hi) << i;
  }
}
