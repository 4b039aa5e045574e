#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "damsph/core/particles.hpp"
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

// The reorder gathers several arrays per phase, each into a free Transient
// buffer or into the buffer of the array S places before it: every carried
// array must end as old[perm[i]], whatever the number of arrays per type,
// the scratch count S, the split or a removal, and nothing else may move.
TEST(FieldRegistry, ReorderCarriesEveryArrayThroughItsScratchChain) {
  const std::size_t n = 5 * ThreadRanges::block + 11;
  for (const std::size_t transient : {std::size_t{0}, std::size_t{1}, std::size_t{3}}) {
    for (const bool keep : {true, false}) {
      damsph::FieldRegistry reg;
      std::vector<std::vector<double>> state(7, std::vector<double>(n)), step(2, std::vector<double>(n)),
          scratch(transient, std::vector<double>(n, -1.0));
      std::vector<std::vector<std::uint32_t>> ints(3, std::vector<std::uint32_t>(n));
      std::vector<std::uint8_t> bytes(n);
      for (std::size_t k = 0; k < state.size(); ++k) {
        for (std::size_t i = 0; i < n; ++i) state[k][i] = static_cast<double>(1000 * k + i);
        reg.add_real("s" + std::to_string(k), "", "", false, damsph::FieldRole::State, {&state[k]});
      }
      for (std::size_t k = 0; k < step.size(); ++k) {
        for (std::size_t i = 0; i < n; ++i) step[k][i] = static_cast<double>(-1000 * (k + 1) - i);
        reg.add_real("n" + std::to_string(k), "", "", false, damsph::FieldRole::StepState, {&step[k]});
      }
      std::vector<std::vector<double>*> t;
      for (auto& a : scratch) t.push_back(&a);
      if (!t.empty()) reg.add_real("t", "", "", false, damsph::FieldRole::Transient, t);
      for (std::size_t k = 0; k < ints.size(); ++k) {
        for (std::size_t i = 0; i < n; ++i) ints[k][i] = static_cast<std::uint32_t>(100000 * k + i);
        reg.add_u32("u" + std::to_string(k), "", "", false, &ints[k]);
      }
      for (std::size_t i = 0; i < n; ++i) bytes[i] = static_cast<std::uint8_t>(i % 251);
      reg.add_u8("b", "", "", false, &bytes);
      // A reversal in steps of 7 that drops the last 3 particles.
      std::vector<std::uint32_t> perm;
      for (std::size_t i = 0; i < n; ++i) perm.push_back(static_cast<std::uint32_t>((7 * i + 5) % n));
      perm.resize(n - 3);
      ThreadRanges split;
      split.balance(std::vector<double>{1, 1, 1, 5, 1, 1}, n - 3, 2);
      omp_set_num_threads(2);
      std::vector<std::uint32_t> lend;
      reg.apply_permutation(perm, keep, &lend, &split);
      const std::string what = "transient " + std::to_string(transient) + (keep ? ", keep" : "");
      for (std::size_t i = 0; i < perm.size(); ++i) {
        for (std::size_t k = 0; k < state.size(); ++k)
          ASSERT_EQ(state[k][i], static_cast<double>(1000 * k + perm[i])) << what << " array " << k << " at " << i;
        if (keep) {
          for (std::size_t k = 0; k < step.size(); ++k)
            ASSERT_EQ(step[k][i], static_cast<double>(-1000 * (k + 1) - perm[i])) << what << " step " << k;
        }
        for (std::size_t k = 0; k < ints.size(); ++k)
          ASSERT_EQ(ints[k][i], 100000 * k + perm[i]) << what << " u32 " << k << " at " << i;
        ASSERT_EQ(bytes[i], perm[i] % 251) << what << " at " << i;
      }
      // Every array, carried or not, has the new length.
      for (const auto* group : {&state, &step, &scratch})
        for (const auto& a : *group) EXPECT_EQ(a.size(), perm.size()) << what;
      for (const auto& a : ints) EXPECT_EQ(a.size(), perm.size()) << what;
      EXPECT_EQ(bytes.size(), perm.size()) << what;
    }
  }
}
