// What built the binary (--version) and the installed tree: `cmake --install`
// into a fresh prefix gives a damsph that takes its scripts and cases from
// PREFIX/share/damsph, not from the source tree it was built from.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <sstream>

#include <fmt/format.h>

#include "test_util.hpp"

namespace fs = std::filesystem;

namespace {
damsph::test::ShellResult shell(const std::string& cmd) { return damsph::test::shell("", cmd); }

// The line of `damsph --version` that starts with KEY ("tools: ...").
std::string version_line(const std::string& out, const std::string& key) {
  std::istringstream in(out);
  for (std::string line; std::getline(in, line);)
    if (line.rfind(key, 0) == 0) return line.substr(key.size());
  return {};
}
}  // namespace

TEST(Version, NamesVersionCommitAndBuildType) {
  const auto r = shell(std::string(DAMSPH_EXE) + " --version");
  ASSERT_EQ(r.code, 0) << r.output;
  std::smatch m;
  const std::regex first(R"(^damsph (\d+\.\d+\.\d+) \(commit ([^,]+), ([A-Za-z]+)\)\n)");
  ASSERT_TRUE(std::regex_search(r.output, m, first)) << r.output;
  EXPECT_EQ(m[3].str(), DAMSPH_BUILD_TYPE);
  // The commit is git describe's of the source tree: its hash is a prefix of HEAD's.
  const auto head = shell("git -C '" + damsph::test::source_dir().string() + "' rev-parse HEAD");
  if (head.code == 0) {
    std::string commit = m[2].str();
    if (commit.size() > 6 && commit.ends_with("-dirty")) commit.resize(commit.size() - 6);
    const auto g = commit.rfind("-g");
    if (g != std::string::npos) commit = commit.substr(g + 2);
    ASSERT_GE(commit.size(), 7u) << r.output;
    EXPECT_EQ(head.output.rfind(commit, 0), 0u) << "commit " << commit << ", HEAD " << head.output;
  } else {
    EXPECT_EQ(m[2].str(), "unknown");
  }
  // A build-tree binary uses the source tree's scripts and cases.
  EXPECT_EQ(fs::path(version_line(r.output, "tools: ")), damsph::test::source_dir() / "tools");
  EXPECT_EQ(fs::path(version_line(r.output, "cases: ")), damsph::test::source_dir() / "cases");
}

TEST(Install, InstalledBinaryUsesItsOwnToolsAndCases) {
  const auto prefix = damsph::test::temp_dir("install") / "prefix with space";
  const auto inst =
      shell(fmt::format("'{}' --install '{}' --prefix '{}'", DAMSPH_CMAKE, DAMSPH_BUILD_DIR, prefix.string()));
  ASSERT_EQ(inst.code, 0) << inst.output;
  const fs::path share = prefix / "share" / "damsph";
  for (const auto* f : {"bin/damsph", "share/damsph/tools/plot_geometry.py", "share/damsph/tools/validate_2d_report.py",
                        "share/damsph/cases/study/2d/validate.toml", "share/damsph/cases/2d/dam_break_1a.toml",
                        "share/damsph/data/validation/README.md"})
    EXPECT_TRUE(fs::exists(prefix / f)) << f;

  // Moved: the tree works from wherever it lands, not where it was installed.
  const auto moved = prefix.parent_path() / "moved";
  fs::rename(prefix, moved);
  const std::string exe = "'" + (moved / "bin" / "damsph").string() + "'";
  const auto v = shell(exe + " --version");
  ASSERT_EQ(v.code, 0) << v.output;
  EXPECT_EQ(fs::path(version_line(v.output, "tools: ")), moved / "share" / "damsph" / "tools");
  EXPECT_EQ(fs::path(version_line(v.output, "cases: ")), moved / "share" / "damsph" / "cases");

  // `validate 2d` reads the installed manifest and cases: a bad override is
  // reported against the installed case file, and nothing is written.
  const auto out = moved.parent_path() / "suite";
  const auto bad = shell("cd / && " + exe + " validate 2d --quick --out '" + out.string() + "' --set nosuch.key=1");
  EXPECT_EQ(bad.code, 2) << bad.output;
  EXPECT_NE(bad.output.find((moved / "share" / "damsph" / "cases" / "study" / "2d").string()), std::string::npos)
      << bad.output;
  EXPECT_FALSE(fs::exists(out));

  // The geometry preview runs the installed plotting script from a folder
  // outside both trees.
  const auto geo = moved.parent_path() / "geo";
  const auto g = shell("cd / && " + exe + " geometry '" + (moved / "share/damsph/cases/2d/dam_break_1a.toml").string() +
                       "' --out '" + geo.string() + "' --set particles.dx=0.05");
  ASSERT_EQ(g.code, 0) << g.output;
  EXPECT_TRUE(fs::exists(geo / "geometry.vtu"));
  EXPECT_TRUE(fs::exists(geo / "geometry.png")) << g.output;
  fs::remove_all(moved.parent_path());
}
