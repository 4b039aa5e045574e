// The command line: exit codes, errors naming file/line/key, nothing written
// on bad input, no overwrite without --force, unstable runs stop with code 3
// and leave valid frames.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <vector>

#include "damsph/io/json.hpp"
#include "test_util.hpp"

namespace fs = std::filesystem;

namespace {
using Result = damsph::test::ShellResult;

// env: "NAME=value" for this command only, or empty.
Result run(const std::string& args, const std::string& env = "") {
  return damsph::test::shell("", (env.empty() ? "" : "env " + env + " ") + std::string(DAMSPH_EXE) + " " + args);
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

  // --force replaces only damsph's own run folders: this one is the user's.
  const auto r2 = run("run " + file.string() + " --out " + out.string() + " --force --quiet");
  EXPECT_EQ(r2.code, 2) << r2.output;
  EXPECT_NE(r2.output.find(".damsph-run"), std::string::npos) << r2.output;
  EXPECT_EQ(read(out / "earlier.txt"), "earlier results");
  EXPECT_EQ(std::distance(fs::directory_iterator(out), fs::directory_iterator{}), 1);
}

// summary.json: every figure under its key, in order, as a JSON number or
// string, and doubles exact: the throughput recomputed from the written wall
// time gives the written throughput bit for bit.
TEST(Cli, SummaryHoldsEveryFigureAsJson) {
  const auto dir = damsph::test::temp_dir("cli");
  const auto out = dir / "out";
  const auto r = run("run " + damsph::test::write_text(dir / "c.toml", kTiny).string() + " --out " + out.string() +
                     " --quiet --threads 1");
  ASSERT_EQ(r.code, 0) << r.output;
  const auto j = damsph::read_json(out / "summary.json");
  ASSERT_TRUE(j.is_object()) << read(out / "summary.json");
  const std::vector<std::string> strings{"damsph_version", "case",   "case_file", "checkpoint",
                                         "heartbeat",      "status", "reason"};
  const std::vector<std::string> keys{"damsph_version",
                                      "case",
                                      "case_file",
                                      "dimension",
                                      "fluid_particles",
                                      "boundary_particles",
                                      "steps",
                                      "force_evaluations",
                                      "simulated_time",
                                      "end_time",
                                      "wall_seconds",
                                      "threads",
                                      "ranks",
                                      "rate_exchange_seconds",
                                      "rate_imbalance",
                                      "rank_split_seconds",
                                      "rate_pass_seconds",
                                      "step_seconds",
                                      "step_ns_per_particle",
                                      "particle_steps_per_second",
                                      "particle_force_evaluations_per_second",
                                      "bytes_per_particle",
                                      "relative_mass_change",
                                      "outflow_particles",
                                      "leaked_particles",
                                      "density_removed_particles",
                                      "close_particle_fraction",
                                      "checkpoint",
                                      "heartbeat",
                                      "status",
                                      "reason"};
  std::vector<std::string> written;
  for (const auto& [k, v] : j.items()) {
    written.push_back(k);
    if (std::find(strings.begin(), strings.end(), k) != strings.end())
      EXPECT_TRUE(v.is_string()) << k;
    else
      EXPECT_TRUE(v.is_number()) << k << " = " << v.dump();
  }
  EXPECT_EQ(written, keys);
  EXPECT_EQ(j["case"], "tiny");
  EXPECT_EQ(j["status"], "completed");
  EXPECT_EQ(j["reason"], "");
  EXPECT_EQ(j["dimension"], 2);
  EXPECT_EQ(j["fluid_particles"], 100);  // 0.1 m x 0.1 m at dx = 0.01 m
  EXPECT_EQ(j["threads"], 1);
  EXPECT_EQ(j["ranks"], 1);  // no mpirun
  EXPECT_EQ(j["rate_exchange_seconds"], 0);
  EXPECT_EQ(j["rate_imbalance"], 1);  // one rank: balanced by definition
  EXPECT_EQ(j["rank_split_seconds"], 0);
  // The rate passes are part of the steps.
  EXPECT_GT(j["rate_pass_seconds"].get<double>(), 0);
  EXPECT_LT(j["rate_pass_seconds"].get<double>(), j["step_seconds"].get<double>());
  // The steps' own time: some, and less than the whole run's.
  EXPECT_GT(j["step_seconds"].get<double>(), 0);
  EXPECT_LT(j["step_seconds"].get<double>(), j["wall_seconds"].get<double>());
  EXPECT_GT(j["step_ns_per_particle"].get<double>(), 0);
  EXPECT_EQ(j["end_time"].get<double>(), 0.02);
  const auto steps = j["steps"].get<long>();
  EXPECT_GT(steps, 0);
  EXPECT_EQ(j["force_evaluations"].get<long>(), 2 * steps);  // predictor-corrector
  const double particles = j["fluid_particles"].get<double>() + j["boundary_particles"].get<double>();
  const double wall = j["wall_seconds"].get<double>();
  ASSERT_GT(wall, 0);
  EXPECT_EQ(j["particle_steps_per_second"].get<double>(), static_cast<double>(steps) * particles / wall);
  EXPECT_EQ(j["relative_mass_change"].get<double>(), 0.0);
}

TEST(Cli, ForceReplacesARunFolderOrAnEmptyOne) {
  const auto dir = damsph::test::temp_dir("cli");
  const auto file = damsph::test::write_text(dir / "c.toml", kTiny);
  const auto out = dir / "out";
  ASSERT_EQ(run("run " + file.string() + " --out " + out.string() + " --quiet").code, 0);
  EXPECT_TRUE(fs::exists(out / ".damsph-run"));
  damsph::test::write_text(out / "stale.txt", "from the earlier run");
  const auto r = run("run " + file.string() + " --out " + out.string() + " --force --quiet");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_FALSE(fs::exists(out / "stale.txt"));
  EXPECT_TRUE(fs::exists(out / ".damsph-run"));
  EXPECT_NE(read(out / "summary.json").find("\"status\": \"completed\""), std::string::npos);
  EXPECT_TRUE(fs::exists(out / "frames.pvd"));
  EXPECT_TRUE(fs::exists(out / "series.csv"));
  EXPECT_TRUE(fs::exists(out / "damsph.log"));
  EXPECT_TRUE(fs::exists(out / "case.toml"));
  EXPECT_TRUE(fs::exists(out / "frames/fluid_00002.vtu"));
  EXPECT_TRUE(fs::exists(out / "frames/walls_00002.vtu"));

  const auto empty = dir / "empty";
  fs::create_directories(empty);
  EXPECT_EQ(run("run " + file.string() + " --out " + empty.string() + " --force --quiet").code, 0);
  EXPECT_TRUE(fs::exists(empty / "summary.json"));

  // A run folder from before the marker (case.toml and damsph's summary.json)
  // is still damsph's own; one whose summary is not damsph's is not.
  fs::remove(out / ".damsph-run");
  EXPECT_EQ(run("run " + file.string() + " --out " + out.string() + " --force --quiet").code, 0);
  EXPECT_TRUE(fs::exists(out / ".damsph-run"));
  const auto other = dir / "other";
  fs::create_directories(other);
  damsph::test::write_text(other / "case.toml", "[case]\n");
  damsph::test::write_text(other / "summary.json", "{\"mine\": 1}\n");
  EXPECT_EQ(run("run " + file.string() + " --out " + other.string() + " --force --quiet").code, 2);
  EXPECT_TRUE(fs::exists(other / "summary.json"));
}

// `--out . --force`, `--out ..`, the case file's own folder and a plain file
// are refused whatever they hold, even with a marker.
TEST(Cli, ForceNeverReplacesTheWorkingFolderItsParentsOrTheCaseFolder) {
  const auto dir = damsph::test::temp_dir("cli");
  const auto work = dir / "work";
  fs::create_directories(work);
  const auto file = damsph::test::write_text(work / "c.toml", kTiny);
  damsph::test::write_text(work / ".damsph-run", "");
  damsph::test::write_text(dir / ".damsph-run", "");
  const std::string in_work = "cd " + work.string() + " && " + std::string(DAMSPH_EXE);
  for (const std::string out : {".", "..", "./", "../work"}) {
    const std::string cmd = in_work + " run c.toml --out " + out + " --force --quiet > out.txt 2>&1";
    const int status = std::system(cmd.c_str());
    EXPECT_EQ(WEXITSTATUS(status), 2) << out << ": " << read(work / "out.txt");
    EXPECT_NE(read(work / "out.txt").find("working directory"), std::string::npos) << read(work / "out.txt");
    EXPECT_TRUE(fs::exists(file)) << out;
  }
  // From elsewhere: the folder holding the case file.
  auto r = run("run " + file.string() + " --out " + work.string() + " --force --quiet");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("holds the case file"), std::string::npos) << r.output;
  EXPECT_EQ(read(file), kTiny);
  // A plain file is never an output folder.
  const auto plain = damsph::test::write_text(dir / "notes.txt", "my notes");
  r = run("run " + file.string() + " --out " + plain.string() + " --force --quiet");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("not a folder"), std::string::npos) << r.output;
  EXPECT_EQ(read(plain), "my notes");
  // geometry and study follow the same rules.
  r = run("geometry " + file.string() + " --out " + work.string() + " --force");
  EXPECT_EQ(r.code, 2) << r.output;
  r = run("study kernels " + file.string() + " --out " + work.string() + " --force");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_EQ(read(file), kTiny);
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
  EXPECT_NE(pvd.find("frames/fluid_00000.vtu"), std::string::npos);
  EXPECT_NE(pvd.find("frames/walls_00000.vtu"), std::string::npos);
  for (const auto& e : fs::directory_iterator(out / "frames"))
    EXPECT_EQ(e.path().extension(), ".vtu") << "temporary file left: " << e.path();
}

// An obstacle over all the water: refused (exit 2) before the output folder
// is touched, so --force leaves an earlier run's results in place.
TEST(Cli, NoWaterLeftIsRefusedBeforeTheFolderIsTouched) {
  const auto dir = damsph::test::temp_dir("cli");
  const auto good = damsph::test::write_text(dir / "c.toml", kTiny);
  const auto out = dir / "out";
  ASSERT_EQ(run("run " + good.string() + " --out " + out.string() + " --quiet").code, 0);
  const std::string summary = read(out / "summary.json");
  const auto dry = damsph::test::write_text(dir / "dry.toml",
                                            std::string(kTiny) +
                                                "[[obstacle]]\nname = \"block\"\nshape = \"box\"\nmin = [0.0, 0.0]\n"
                                                "max = [0.15, 0.12]\n");
  for (const std::string cmd : {"run --quiet", "geometry"}) {
    const auto r = run(cmd + " " + dry.string() + " --out " + out.string() + " --force");
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("obstacle 'block' covers all the water"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("dry.toml:16"), std::string::npos) << r.output;
    EXPECT_EQ(read(out / "summary.json"), summary) << cmd << ": the earlier results were touched";
  }
}

// A case far beyond any machine's memory: check and run refuse it at once,
// from the estimate, before any particle is allocated.
TEST(Cli, CaseTooLargeForTheMemoryIsRefusedAtOnce) {
  const auto dir = damsph::test::temp_dir("cli");
  const auto file = damsph::test::write_text(dir / "huge.toml", R"([case]
name = "huge"
dimension = 3
[tank]
min = [0.0, 0.0, 0.0]
max = [1.0, 1.0, 1.0]
[[fluid]]
min = [0.0, 0.0, 0.0]
max = [1.0, 1.0, 0.9]
[particles]
dx = 0.001
)");
  for (const std::string cmd : {"check", "run --quiet", "geometry"}) {
    const auto t0 = std::chrono::steady_clock::now();
    const auto r = run(cmd + " " + file.string() + (cmd == "check" ? "" : " --out " + (dir / "out").string()));
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_EQ(r.code, 2) << cmd << ": " << r.output;
    EXPECT_NE(r.output.find("'particles.dx'"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("GiB of memory are available"), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("bad_alloc"), std::string::npos) << r.output;
    EXPECT_LT(seconds, 1.0) << cmd << " took " << seconds << " s: it must not build the particles";
    EXPECT_FALSE(fs::exists(dir / "out"));
  }
  // 9e8 fluid particles from the water's volume (0.9 m^3 / dx^3), and the walls.
  const auto r = run("check " + file.string());
  EXPECT_NE(r.output.find("# memory estimate: 9"), std::string::npos) << r.output;
}

TEST(Cli, CheckPrintsTheMemoryEstimate) {
  const auto dir = damsph::test::temp_dir("cli");
  const auto r = run("check " + damsph::test::write_text(dir / "c.toml", kTiny).string());
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("# memory estimate: "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(" particles, "), std::string::npos) << r.output;
}

TEST(Cli, UnknownCommandIsNamedWithTheClosestOne) {
  const auto r = run("rn case.toml");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("unknown command 'rn' (did you mean 'run'?)"), std::string::npos) << r.output;
  EXPECT_NE(run("frobnicate").output.find("unknown command 'frobnicate'; the commands are check, run"),
            std::string::npos);
}

TEST(Cli, SetErrorsSayTheyCameFromSet) {
  const auto dir = damsph::test::temp_dir("cli");
  const auto file = damsph::test::write_text(dir / "c.toml", kTiny);
  const auto r = run("check " + file.string() + " --set time.cfl=2");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("--set time.cfl=2: 'time.cfl'"), std::string::npos) << r.output;
}

// A water depth that is not a whole number of spacings cannot hold the
// case's depth and mass with particles of one mass: refused by default with
// the sizes that fit (0.106 m at dx 0.01 m: 0.1 or 0.11 m, or another dx),
// nothing written; particles.fill = "nearest" fills 11 layers and says so.
TEST(Cli, RoundedWaterDepthIsRefusedWithTheNearestExactSizes) {
  const auto dir = damsph::test::temp_dir("cli");
  std::string text(kTiny);
  text.replace(text.find("max = [0.1, 0.1]"), 16, "max = [0.1, 0.106]");
  const auto file = damsph::test::write_text(dir / "r.toml", text);
  auto r = run("check " + file.string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find(file.string() +
                          ":7: 'fluid[0]': fluid[0] is not a whole number of particle spacings (dx "
                          "= 0.01 m): z 0.106 m = 10.6 spacings (nearest fill: 11 layers = 0.11 m; exact: 0.1 or 0.11 "
                          "m, or for this side dx = 0.0106 or 0.00963636364 m); the nearest fill's water volume is "
                          "+3.8 % of the case's; "
                          "give sizes or a spacing that fit, or set particles.fill = \"nearest\""),
            std::string::npos)
      << r.output;
  // The offered depths, as printed, are accepted.
  for (const std::string depth : {"0.1", "0.11"})
    EXPECT_EQ(run("check " + file.string() + " --set fluid[0].max=[0.1," + depth + "]").code, 0) << depth;
  const auto out = dir / "out";
  r = run("run " + file.string() + " --out " + out.string() + " --quiet");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_FALSE(std::filesystem::exists(out)) << "a refused case writes nothing";

  // The wet bed likewise, over the whole tank floor; a spacing that fits is accepted.
  std::string bed(kTiny);
  bed += "[wet_bed]\ndepth = 0.015\n";
  const auto bed_file = damsph::test::write_text(dir / "b.toml", bed);
  r = run("check " + bed_file.string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find(":16: 'wet_bed.depth': the wet bed is not a whole number of particle spacings (dx = 0.01 "
                          "m): z 0.015 m = 1.5 spacings"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(run("check " + bed_file.string() + " --set particles.dx=0.005").code, 0);

  r = run("check " + file.string() + " --set particles.fill=nearest");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(
      r.output.find("warning: fluid[0] (line 7) is not a whole number of particle spacings (dx = 0.01 m): z "
                    "0.106 m = 10.6 spacings (nearest fill: 11 layers = 0.11 m; exact: 0.1 or 0.11 m, or for this "
                    "side dx = 0.0106 or 0.00963636364 m); the nearest fill's water volume is +3.8 % of the case's"),
      std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("fill = \"nearest\""), std::string::npos) << "the resolved case says the rule";
}

// Allowed but probably not meant: warned by check and in the run's log.
TEST(Cli, CheckAndRunWarnAboutSuspiciousSetUps) {
  const auto dir = damsph::test::temp_dir("cli");
  std::string tiny(kTiny);
  tiny.replace(tiny.find("dx = 0.01\n"), 10, "dx = 0.01\nfill = \"nearest\"\n");
  const auto file = damsph::test::write_text(dir / "w.toml", tiny + R"([[fluid]]
min = [0.3, 0.0]
max = [0.305, 0.05]
[[obstacle]]
name = "gate"
shape = "box"
min = [0.15, 0.0]
max = [0.16, 0.15]
motion = [[0.0, 0.0, 0.0], [0.01, 0.0, 0.1]]
[[probe]]
name = "p1"
at = [0.155, 0.05]
)");
  const auto r = run("check " + file.string());
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("warning: probe 'p1' lies inside obstacle 'gate'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("warning: fluid[1] (line 17) is not a whole number of particle spacings (dx = 0.01 m): x "
                          "0.005 m = 0.5 spacings (nearest fill: 1 layer = 0.01 m; exact: 0 or 0.01 m, or for this "
                          "side dx = 0.005 m); the nearest fill's water volume is +100.0 % of the case's"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("warning: obstacle 'gate' moves out of the tank (from t = 0.01 s)"), std::string::npos)
      << r.output;
  // The same lines in the run's log; the clean case has none.
  const auto out = dir / "out";
  ASSERT_EQ(run("run " + file.string() + " --out " + out.string() + " --quiet").code, 0);
  const std::string log = read(out / "damsph.log");
  EXPECT_NE(log.find("[warning] probe 'p1' lies inside obstacle 'gate'"), std::string::npos) << log;
  EXPECT_EQ(run("check " + damsph::test::write_text(dir / "c.toml", kTiny).string()).output.find("warning"),
            std::string::npos);
}

namespace {
// Every file under dir, by relative name, with its bytes.
std::map<std::string, std::string> files_under(const fs::path& dir) {
  std::map<std::string, std::string> m;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) m[fs::relative(e.path(), dir).string()] = read(e.path());
  return m;
}
}  // namespace

// The neighbour-selection kernel and the pair loop's batch maths are picked
// for the CPU at run time (AVX-512, AVX2 or the SSE2 baseline);
// DAMSPH_SIMD=baseline forces the baseline. Both must give the same frames
// byte for byte, in 2D and 3D, with every kernel, viscosity and diffusion
// option, with the kernel-gradient correction and with the tensile correction.
TEST(Cli, DispatchedAndBaselineSimdGiveTheSameBytes) {
  const auto dir = damsph::test::temp_dir("cli_simd");
  const auto version = run("--version");
  ASSERT_EQ(version.code, 0) << version.output;
  EXPECT_NE(version.output.find("simd: "), std::string::npos) << version.output;
  const auto forced = run("--version", "DAMSPH_SIMD=baseline");
  EXPECT_NE(forced.output.find("simd: baseline"), std::string::npos) << forced.output;
  if (version.output.find("simd: baseline") != std::string::npos)
    std::cout << "this CPU has neither AVX2 nor AVX-512: both runs use the baseline kernel\n";
  std::string tiny3d = kTiny;
  tiny3d.replace(tiny3d.find("dimension = 2"), 13, "dimension = 3");
  tiny3d.replace(tiny3d.find("max = [0.4, 0.2]"), 16, "max = [0.3, 0.12, 0.2]");
  tiny3d.replace(tiny3d.find("min = [0.0, 0.0]"), 16, "min = [0.0, 0.0, 0.0]");
  tiny3d.replace(tiny3d.find("min = [0.0, 0.0]"), 16, "min = [0.0, 0.0, 0.0]");
  tiny3d.replace(tiny3d.find("max = [0.1, 0.1]"), 16, "max = [0.1, 0.12, 0.1]");
  tiny3d.replace(tiny3d.find("dx = 0.01"), 9, "dx = 0.02");
  struct Variant {
    const char* name;
    std::string text;
    std::string sets;
  };
  const std::string fourtakas_kgc =
      " --set physics.kernel=cubic_spline --set 'physics.viscosity={ model = \"laminar\", nu0 = 1e-3 }'"
      " --set 'physics.density_diffusion={ model = \"fourtakas\", delta = 0.1 }' --set physics.kernel_correction=true";
  const std::string molteni_sps =
      " --set physics.kernel=quadratic --set 'physics.viscosity={ model = \"laminar_sps\", nu0 = 1e-3 }'"
      " --set 'physics.density_diffusion={ model = \"molteni_colagrossi\", delta = 0.1 }' --set physics.xsph=0";
  const Variant variants[] = {{"2d", kTiny, ""},
                              {"3d", tiny3d, ""},
                              {"2d_cubic_laminar_fourtakas_kgc", kTiny, fourtakas_kgc},
                              {"2d_quadratic_sps_molteni", kTiny, molteni_sps},
                              {"2d_tensile", kTiny,
                               " --set physics.tensile_correction.model=monaghan"
                               " --set physics.tensile_correction.epsilon_positive=0.01"},
                              {"3d_gaussian_fourtakas", tiny3d,
                               " --set physics.kernel=gaussian"
                               " --set 'physics.density_diffusion={ model = \"fourtakas\", delta = 0.1 }'"}};
  for (const auto& [name, text, sets] : variants) {
    const auto file = damsph::test::write_text(dir / (std::string(name) + ".toml"), text);
    std::map<std::string, std::string> out[2];
    for (int forced_baseline = 0; forced_baseline < 2; ++forced_baseline) {
      const auto o = dir / (std::string(name) + (forced_baseline ? "_baseline" : "_dispatched"));
      const auto r =
          run("run " + file.string() + " --out " + o.string() + " --quiet --threads 2 --set time.end=0.05" + sets,
              forced_baseline ? "DAMSPH_SIMD=baseline" : "");
      ASSERT_EQ(r.code, 0) << r.output;
      out[forced_baseline] = files_under(o / "frames");  // Float64 fields (checkpoints hold wall times)
    }
    EXPECT_GE(out[0].size(), 10u) << name << ": fluid and wall frames at t = 0, 0.01, ..., 0.05 expected";
    EXPECT_TRUE(out[0] == out[1]) << name << ": the baseline kernel gave other bytes";
  }
}
