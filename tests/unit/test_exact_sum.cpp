// ExactSum (core/exact_sum.hpp): sums without rounding, so the same bits in
// any order and from any split into partial sums.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "damsph/core/exact_sum.hpp"

using damsph::ExactSum;

namespace {
double exact(const std::vector<double>& v) {
  ExactSum s;
  for (const double x : v) s.add(x);
  return s.value();
}
}  // namespace

TEST(ExactSum, AddsWithoutRounding) {
  // Plain double sums lose the 1 (2^53 + 1 is not a double); the exact sum
  // keeps every bit until the end.
  EXPECT_EQ(exact({1e16, 1.0, -1e16}), 1.0);
  EXPECT_EQ(exact({1e300, 1e-300, -1e300}), 1e-300);
  // 0.1 + 0.2 - 0.3 in exact arithmetic of the three doubles: 2^-55 (the
  // doubles nearest 0.1, 0.2 and 0.3 do not cancel).
  EXPECT_EQ(exact({0.1, 0.2, -0.3}), std::ldexp(1.0, -55));
  EXPECT_EQ(exact({-2.5, -0.25}), -2.75);
  const double tiny = std::numeric_limits<double>::denorm_min();
  EXPECT_EQ(exact({tiny, tiny, -tiny}), tiny);
  EXPECT_EQ(exact({}), 0.0);
  EXPECT_EQ(exact({std::numeric_limits<double>::max(), -std::numeric_limits<double>::max(), 3.0}), 3.0);
  EXPECT_TRUE(std::isnan(exact({1.0, std::numeric_limits<double>::infinity()})));
}

TEST(ExactSum, SameBitsForAnyOrderAndSplit) {
  std::mt19937_64 rng(7);
  std::lognormal_distribution<double> mag(0.0, 6.0);
  std::vector<double> v(20000);
  for (auto& x : v) x = (rng() % 2 ? 1 : -1) * mag(rng);
  const double ref = exact(v);
  double naive_fwd = 0, naive_rev = 0;
  for (const double x : v) naive_fwd += x;
  for (auto it = v.rbegin(); it != v.rend(); ++it) naive_rev += *it;
  EXPECT_NE(naive_fwd, naive_rev) << "the data should make plain sums order-dependent";
  for (int trial = 0; trial < 5; ++trial) {
    std::shuffle(v.begin(), v.end(), rng);
    // Split into three partial sums at random points, then combined.
    const std::size_t a = rng() % v.size(), b = a + rng() % (v.size() - a);
    ExactSum p[3];
    for (std::size_t i = 0; i < v.size(); ++i) p[i < a ? 0 : i < b ? 1 : 2].add(v[i]);
    p[2] += p[0];
    p[2] += p[1];
    EXPECT_EQ(p[2].value(), ref);
  }
  // The value is the exact sum rounded (to within an ulp): compare with a
  // long-double Kahan-free reference of sorted magnitudes.
  long double ld = 0;
  std::sort(v.begin(), v.end(), [](double x, double y) { return std::abs(x) < std::abs(y); });
  for (const double x : v) ld += x;
  EXPECT_NEAR(ref, static_cast<double>(ld), 1e-12 * std::abs(static_cast<double>(ld)));
}
