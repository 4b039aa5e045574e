// The invariant checks (DAMSPH_CHECK, -DDAMSPH_CHECKS=ON or a Debug build):
// compiled in, a broken invariant throws std::logic_error naming where;
// compiled out, a check costs nothing and does not even evaluate its
// condition. The tests that break an invariant skip when the checks are off.
#include <gtest/gtest.h>

#include <numeric>
#include <stdexcept>
#include <string>

#include "damsph/core/check.hpp"
#include "damsph/core/particles.hpp"
#include "damsph/nsearch/cell_list.hpp"

using namespace damsph;

namespace {
#define SKIP_UNLESS_CHECKS() \
  if (!checks_enabled) GTEST_SKIP() << "invariant checks compiled out (configure with -DDAMSPH_CHECKS=ON)"

// The message of the std::logic_error that f throws ("" if none).
template <class F>
std::string broken(F&& f) {
  try {
    f();
  } catch (const std::logic_error& e) {
    return e.what();
  }
  return "";
}

// A store of n particles whose ids count up (id i at place i).
void fill(Particles<2>& P, std::size_t n) {
  P.resize(n);
  std::iota(P.id.begin(), P.id.end(), 0u);
  for (std::size_t i = 0; i < n; ++i) {
    P.x[0][i] = 0.1 * static_cast<Real>(i);
    P.x[1][i] = 0.05 * static_cast<Real>(i % 3);
    P.kind[i] = static_cast<std::uint8_t>(i % 2 == 0 ? Kind::Fluid : Kind::Boundary);
  }
}
}  // namespace

TEST(InvariantChecks, FailedCheckNamesFileLineAndMessage) {
  SKIP_UNLESS_CHECKS();
  const int line = __LINE__ + 1;
  const auto what = broken([] { DAMSPH_CHECK(1 + 1 == 3, "arithmetic holds"); });
  EXPECT_NE(what.find("test_checks.cpp:" + std::to_string(line)), std::string::npos) << what;
  EXPECT_NE(what.find("arithmetic holds"), std::string::npos) << what;
  EXPECT_NE(what.find("1 + 1 == 3"), std::string::npos) << what;
  EXPECT_EQ(broken([] { DAMSPH_CHECK(2 + 2 == 4, "never built"); }), "");
}

TEST(InvariantChecks, CompiledOutCheckDoesNotEvaluate) {
  int evaluated = 0;
  if constexpr (checks_enabled) {
    DAMSPH_CHECK(++evaluated == 1, "evaluated once");
    EXPECT_EQ(evaluated, 1);
  } else {
    DAMSPH_CHECK(++evaluated == 5, "not evaluated");
    EXPECT_EQ(evaluated, 0);
  }
}

TEST(InvariantChecks, RepeatedPermutationIndexThrowsAndLeavesTheStore) {
  SKIP_UNLESS_CHECKS();
  Particles<2> P;
  fill(P, 5);
  const std::vector<std::uint32_t> dup{4, 1, 1, 0, 2};
  const auto what = broken([&] { P.registry.apply_permutation(dup); });
  EXPECT_NE(what.find("particles.cpp:"), std::string::npos) << what;
  EXPECT_NE(what.find("index 1 repeated"), std::string::npos) << what;
  // Caught before any field moved.
  for (std::uint32_t i = 0; i < 5; ++i) EXPECT_EQ(P.id[i], i);
}

TEST(InvariantChecks, OutOfRangePermutationIndexThrows) {
  SKIP_UNLESS_CHECKS();
  Particles<2> P;
  fill(P, 4);
  const std::vector<std::uint32_t> far{0, 7, 2};
  EXPECT_NE(broken([&] { P.registry.apply_permutation(far); }).find("index 7 out of range (4)"), std::string::npos);
  // A valid removal (a shorter permutation) passes and leaves every field one length.
  const std::vector<std::uint32_t> keep{3, 0};
  EXPECT_EQ(broken([&] { P.registry.apply_permutation(keep); }), "");
  ASSERT_EQ(P.size(), 2u);
  EXPECT_EQ(P.id[0], 3u);
  EXPECT_EQ(P.x[0].size(), 2u);
}

TEST(InvariantChecks, FieldOfAnotherLengthThrows) {
  SKIP_UNLESS_CHECKS();
  Particles<2> P;
  fill(P, 6);
  EXPECT_EQ(broken([&] { P.registry.check_lengths(6); }), "");
  P.v[1].resize(5);  // what a checkpoint read or a missed resize would leave
  const auto what = broken([&] { P.registry.check_lengths(6); });
  EXPECT_NE(what.find("field 'velocity' has 5 entries, the store 6"), std::string::npos) << what;
  // And a reorder refuses to start on such a store.
  const std::vector<std::uint32_t> id{0, 1, 2, 3, 4, 5};
  EXPECT_NE(broken([&] { P.registry.apply_permutation(id); }).find("before the reorder"), std::string::npos);
}

TEST(InvariantChecks, CellListBinningChecked) {
  SKIP_UNLESS_CHECKS();
  Particles<2> P;
  fill(P, 12);
  PositionsView<2> X{P.x[0], P.x[1]};
  CellList<2> cells(Vec<2>{0, 0}, Vec<2>{1.2, 0.1}, 0.1);
  std::vector<std::uint32_t> perm, cell;
  EXPECT_EQ(broken([&] { cells.build(X, perm, cell, P.kind); }), "");  // build() checks itself
  ASSERT_TRUE(cells.split_by_kind());
  EXPECT_EQ(broken([&] { cells.check_binning(perm, cell, P.kind); }), "");
  // Fluid first: swapping the first sorted particle (fluid) with the last
  // (boundary) puts each outside its cell and in the other kind's group.
  auto wrong = perm;
  std::swap(wrong.front(), wrong.back());
  EXPECT_NE(broken([&] { cells.check_binning(wrong, cell, P.kind); }).find("outside its cell"), std::string::npos);
  // The cells right but the kinds relabelled: the groups no longer match.
  auto kinds = P.kind;
  kinds[perm.front()] = static_cast<std::uint8_t>(Kind::Boundary);
  EXPECT_NE(broken([&] { cells.check_binning(perm, cell, kinds); }).find("other kind's group"), std::string::npos);
}
