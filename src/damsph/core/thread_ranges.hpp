// One contiguous range of particles per OpenMP thread, shared by every
// per-particle loop of a step (rates, integration, reorder, health).
//
// Why one split for all loops: on a node whose cores sit on different
// chiplets, handing a cache line that one core wrote to another costs a
// round trip through the memory fabric (0.46 us measured on the 2-core
// development machine, against under 0.1 us within a chiplet). A loop split
// differently from the one before it (dynamic blocks after a static loop)
// makes each thread read half its data from the other core's cache; with
// one split, each thread finds its rows where it left them, and only the
// neighbours across a range edge move.
//
// The ranges follow the cost of the rate pass, its dominant loop: the pass
// times each block of particles, and the next split gives every thread an
// equal share of that time (wall particles are cheaper than fluid, the free
// surface cheaper than the bulk). Which thread computes a particle never
// changes its sums, so the split moves no bit of the results.
#pragma once

#include <omp.h>

#include <algorithm>
#include <cstddef>
#include <span>
#include <vector>

namespace damsph {

class ThreadRanges {
 public:
  // Particles per block: the unit the split is made of and that the rate
  // pass times (and sums its heat over, in block order).
  static constexpr std::size_t block = 256;

  // The range [lo, hi) of `n` particles that thread t of `threads` takes.
  // A split made for another particle count or thread count (particles
  // removed since, a nested or smaller team) falls back to equal counts.
  struct Range {
    std::size_t lo = 0, hi = 0;
  };
  Range range(int t, int threads, std::size_t n) const {
    const auto tt = static_cast<std::size_t>(t);
    if (n == n_ && static_cast<std::size_t>(threads) + 1 == start_.size())
      return {std::min(n, start_[tt] * block), std::min(n, start_[tt + 1] * block)};
    const auto parts = static_cast<std::size_t>(threads);
    const std::size_t blocks = (n + block - 1) / block;
    return {std::min(n, blocks * tt / parts * block), std::min(n, blocks * (tt + 1) / parts * block)};
  }

  // `split`, or equal counts where there is none (a caller without a store).
  static const ThreadRanges& or_equal(const ThreadRanges* split) {
    static const ThreadRanges equal;
    return split ? *split : equal;
  }

  // Splits the blocks of `n` particles into `threads` contiguous ranges of
  // near-equal summed cost (one cost per block, any unit).
  void balance(std::span<const double> cost, std::size_t n, int threads) {
    const auto parts = static_cast<std::size_t>(std::max(1, threads));
    n_ = n;
    start_.assign(parts + 1, cost.size());
    start_[0] = 0;
    double total = 0;
    for (const double c : cost) total += c;
    if (!(total > 0)) {
      start_.clear();  // nothing measured: equal counts
      return;
    }
    double acc = 0;
    std::size_t t = 1;
    for (std::size_t b = 0; b < cost.size() && t < parts; ++b) {
      acc += cost[b];
      while (t < parts && acc >= total * static_cast<double>(t) / static_cast<double>(parts)) start_[t++] = b + 1;
    }
  }

  // Block costs of the last timed rate pass (seconds), one per block of the
  // store as it was then; empty before the first.
  std::vector<double>& block_seconds() { return seconds_; }

  // Re-splits by the last timed pass where it timed this many blocks.
  void rebalance(std::size_t n, int threads) {
    if (seconds_.size() == (n + block - 1) / block) balance(seconds_, n, threads);
  }

 private:
  std::size_t n_ = 0;
  std::vector<std::size_t> start_;  // block index where each thread's range starts, then the block count
  std::vector<double> seconds_;
};

// f(i) for every particle i < n, each thread over its range of `split`.
template <class F>
void for_each_in_ranges(const ThreadRanges& split, std::size_t n, F&& f) {
#pragma omp parallel
  {
    const auto r = split.range(omp_get_thread_num(), omp_get_num_threads(), n);
    for (std::size_t i = r.lo; i < r.hi; ++i) f(i);
  }
}

}  // namespace damsph
