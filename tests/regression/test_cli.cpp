// The command line: exit codes, errors naming file/line/key, nothing written
// on bad input, no overwrite without --force, unstable runs stop with code 3
// and leave valid frames.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <sys/wait.h>

#include "test_util.hpp"

namespace fs = std::filesystem;

namespace {
struct Result {
  int code;
  std::string output;
};

Result run(const std::string& args) {
  const auto log = fs::temp_directory_path() / ("damsph_cli_" + std::to_string(std::rand()) + ".txt");
  const std::string cmd = std::string(DAMSPH_EXE) + " " + args + " > " + log.string() + " 2>&1";
  const int status = std::system(cmd.c_str());
  std::ifstream f(log);
  std::stringstream s;
  s << f.rdbuf();
  fs::remove(log);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, s.str()};
}

std::string read(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

const char* kTiny = R"([case]
name = "tiny"
dimension = 2
[tank]
min = [0.0, 0.0]
max = [0.4, 0.2]
[[fluid]]
min = [0.0, 0.0]
max = [0.1, 0.1]
[particles]
dx = 0.01
[time]
end = 0.02
[output]
frame_interval = 0.01
)";
}  // namespace

TEST(Cli, CheckPrintsTheResolvedCase) {
  const auto dir = damsph::test::temp_dir("cli");
  const auto r = run("check " + damsph::test::write_text(dir / "c.toml", kTiny).string());
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("h_over_dx = 1.3"), std::string::npos);
  EXPECT_NE(r.output.find("cfl = 0.2"), std::string::npos);
}

TEST(Cli, BadCaseGivesExitTwoAndWritesNothing) {
  const auto dir = damsph::test::temp_dir("cli");
  std::string bad = kTiny;
  bad.replace(bad.find("dx = 0.01"), 9, "dx = 0.01\ncolour = 3");
  const auto file = damsph::test::write_text(dir / "bad.toml", bad);
  const auto r = run("run " + file.string() + " --out " + (dir / "out").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("bad.toml:12"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("particles.colour"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(Cli, BadOverrideAndMissingFileGiveExitTwo) {
  const auto dir = damsph::test::temp_dir("cli");
  const auto file = damsph::test::write_text(dir / "c.toml", kTiny);
  EXPECT_EQ(run("check " + file.string() + " --set time.cfl=2").code, 2);
  EXPECT_EQ(run("check " + (dir / "missing.toml").string()).code, 2);
  EXPECT_EQ(run("run " + file.string()).code, 2);  // --out is required
}

TEST(Cli, ExistingOutputIsNotOverwrittenWithoutForce) {
  const auto dir = damsph::test::temp_dir("cli");
  const auto file = damsph::test::write_text(dir / "c.toml", kTiny);
  const auto out = dir / "out";
  fs::create_directories(out);
  damsph::test::write_text(out / "earlier.txt", "earlier results");
  const auto r = run("run " + file.string() + " --out " + out.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("--force"), std::string::npos);
  EXPECT_EQ(read(out / "earlier.txt"), "earlier results");
  EXPECT_EQ(std::distance(fs::directory_iterator(out), fs::directory_iterator{}), 1);

  const auto r2 = run("run " + file.string() + " --out " + out.string() + " --force --quiet");
  EXPECT_EQ(r2.code, 0) << r2.output;
  EXPECT_FALSE(fs::exists(out / "earlier.txt"));
  const std::string summary = read(out / "summary.json");
  EXPECT_NE(summary.find("\"status\": \"completed\""), std::string::npos);
  EXPECT_TRUE(fs::exists(out / "frames.pvd"));
  EXPECT_TRUE(fs::exists(out / "series.csv"));
  EXPECT_TRUE(fs::exists(out / "damsph.log"));
  EXPECT_TRUE(fs::exists(out / "case.toml"));
  EXPECT_TRUE(fs::exists(out / "frames/frame_00002.vtu"));
}

TEST(Cli, UnstableRunStopsWithExitThreeAndAReason) {
  // A speed of sound far below the flow speed: density leaves its bounds.
  const auto dir = damsph::test::temp_dir("cli");
  std::string s = kTiny;
  s += "[physics]\nc0 = 0.3\n";
  s.replace(s.find("end = 0.02"), 10, "end = 1.0");
  const auto file = damsph::test::write_text(dir / "unstable.toml", s);
  const auto out = dir / "out";
  const auto r = run("run " + file.string() + " --out " + out.string() + " --quiet");
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_NE(r.output.find("unstable"), std::string::npos);
  EXPECT_NE(r.output.find("particle"), std::string::npos);
  const std::string summary = read(out / "summary.json");
  EXPECT_NE(summary.find("\"status\": \"unstable\""), std::string::npos) << summary;
  EXPECT_NE(summary.find("density"), std::string::npos) << summary;
  // The frames written before the stop are complete files listed in the series.
  const std::string pvd = read(out / "frames.pvd");
  EXPECT_NE(pvd.find("frame_00000.vtu"), std::string::npos);
  for (const auto& e : fs::directory_iterator(out / "frames"))
    EXPECT_EQ(e.path().extension(), ".vtu") << "temporary file left: " << e.path();
}
