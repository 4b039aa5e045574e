// Checkpoint, restart and interruption through the command line: a run cut
// short (time.max_steps, SIGKILL, SIGTERM) and resumed gives every CSV,
// frame, profile and summary figure bit for bit as the run never stopped,
// for every integrator and wall model, with a moving gate and a floating
// body; a changed case is refused.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include "damsph/io/files.hpp"
#include "test_util.hpp"

namespace fs = std::filesystem;

namespace {
using damsph::test::read_text;
using Result = damsph::test::ShellResult;

// Runs a shell command line; the damsph executable is $D.
Result sh(const std::string& script) { return damsph::test::shell("D='" + std::string(DAMSPH_EXE) + "'", script); }

// A gate lifting and (with dynamic walls: the others do not carry floating
// bodies yet) a block floating downstream, with every output. [output] comes
// last, so keys may be appended.
std::string gate_and_float(const std::string& integrator, const std::string& walls, double end) {
  return damsph::test::gate_case("restart", integrator, walls, end, walls == "dynamic", R"([[probe]]
name = "p1"
at = [0.1, 0.02]
[[gauge]]
name = "g1"
x = 0.3
[[sensor]]
name = "s1"
at = [0.6, 0.02]
normal = [-1, 0]
diameter = 0.02
[output]
frame_interval = 0.01
series_interval = 0.002
force_interval = 0.001
probe_interval = 0.001
gauge_interval = 0.003
sensor_interval = 0.0005
sensor_lowpass_hz = 500
profile_times = [0.01, 0.03, 0.05]
)");
}

// Every output file of `b` equals `a`'s byte for byte (logs, summaries and
// checkpoints aside), the same files exist, and the summaries' figures agree.
void expect_same_outputs(const fs::path& a, const fs::path& b) {
  EXPECT_GE(damsph::test::expect_same_files(a, b), 14u);  // 7 frames (fluid and walls), pvd, 7 CSVs, 3 profiles, case
  EXPECT_TRUE(fs::exists(a / "sensors.csv") && fs::exists(a / "sensors_filtered.csv"));
  EXPECT_EQ(damsph::test::summary_figures(a), damsph::test::summary_figures(b));
}

struct Runs {
  fs::path dir, case_file, full;
};
Runs uninterrupted(const std::string& name, const std::string& text, const std::string& sets = "") {
  Runs r;
  r.dir = damsph::test::temp_dir(name);
  r.case_file = damsph::test::write_text(r.dir / "case.toml", text);
  r.full = r.dir / "full";
  const auto res = sh("$D run " + r.case_file.string() + " --out " + r.full.string() + " --quiet --threads 1" + sets);
  EXPECT_EQ(res.code, 0) << res.output;
  EXPECT_EQ(damsph::summary_field(read_text(r.full / "summary.json"), "status"), "completed");
  return r;
}

// Stopped at two step counts, resumed each time, then to the end.
// `sets`: extra " --set KEY=VALUE" options of both runs.
void cut_twice_and_resume(const std::string& integrator, const std::string& walls, const std::string& sets = "") {
  const auto r = uninterrupted("restart_" + integrator + walls, gate_and_float(integrator, walls, 0.06), sets);
  const auto cut = r.dir / "cut";
  auto res = sh("$D run " + r.case_file.string() + " --out " + cut.string() +
                " --quiet --threads 1 --set time.max_steps=37" + sets);
  ASSERT_EQ(res.code, 0) << res.output;
  EXPECT_EQ(damsph::summary_field(read_text(cut / "summary.json"), "status"), "stopped");
  res = sh("$D resume " + cut.string() + " --quiet --threads 1 --set time.max_steps=151");
  ASSERT_EQ(res.code, 0) << res.output;
  EXPECT_EQ(damsph::summary_field(read_text(cut / "summary.json"), "steps"), "151");
  res = sh("$D resume " + cut.string() + " --quiet --threads 1 --set time.max_steps=0");
  ASSERT_EQ(res.code, 0) << res.output;
  EXPECT_EQ(damsph::summary_field(read_text(cut / "summary.json"), "status"), "completed");
  expect_same_outputs(r.full, cut);
}
}  // namespace

class RestartEveryIntegrator : public ::testing::TestWithParam<std::string> {};
TEST_P(RestartEveryIntegrator, CutTwiceAndResumedGivesTheSameBits) { cut_twice_and_resume(GetParam(), "dynamic"); }
INSTANTIATE_TEST_SUITE_P(Restart, RestartEveryIntegrator,
                         ::testing::Values("predictor_corrector", "symplectic", "verlet", "beeman"));

class RestartEveryWallModel : public ::testing::TestWithParam<std::string> {};
TEST_P(RestartEveryWallModel, CutTwiceAndResumedGivesTheSameBits) { cut_twice_and_resume("symplectic", GetParam()); }
INSTANTIATE_TEST_SUITE_P(Restart, RestartEveryWallModel, ::testing::Values("mdbc", "repulsive"));

// Particle shifting has no state of its own: a resumed run shifts as the
// uninterrupted one did.
TEST(Restart, WithShiftingCutTwiceAndResumedGivesTheSameBits) {
  cut_twice_and_resume("symplectic", "mdbc",
                       " --set physics.shifting.model=fickian --set physics.shifting.correct_fields=true");
}

// A real SIGKILL once a checkpoint is on disk: whatever the run wrote after
// it (rows, frames) is cut back or written again on resume. The killed run
// used two threads, the others one.
TEST(Restart, KilledRunResumedOnAnotherThreadCountGivesTheSameBits) {
  // 0.15 s: the kill, 50 ms of wall time after the first checkpoint (t =
  // 0.004 s), must land well before the end on a fast machine too.
  auto text = gate_and_float("beeman", "dynamic", 0.15);
  text += "checkpoint_interval = 0.004\n";
  const auto r = uninterrupted("restart_kill", text);
  const auto k = r.dir / "killed";
  auto res = sh("$D run " + r.case_file.string() + " --out " + k.string() +
                " --quiet --threads 2 --set time.end=100 & p=$!; "
                "while ! ls " +
                k.string() +
                "/checkpoints/*.ckpt >/dev/null 2>&1; do sleep 0.01; done; "
                "sleep 0.05; kill -KILL $p; wait $p; echo killed $?");
  ASSERT_NE(res.output.find("killed 137"), std::string::npos) << res.output;
  EXPECT_EQ(damsph::summary_field(read_text(k / "summary.json"), "status"), "running");  // a dead run
  EXPECT_FALSE(damsph::summary_field(read_text(k / "summary.json"), "heartbeat").empty());
  // The killed run was extended to 100 s; resuming at the case's end time
  // brings it back to the uninterrupted run.
  res = sh("$D resume " + k.string() + " --quiet --threads 1 --set time.end=0.15");
  ASSERT_EQ(res.code, 0) << res.output;
  expect_same_outputs(r.full, k);
}

// SIGTERM: the step finishes, a checkpoint is written, status
// "interrupted", exit 143; the resumed run gives the same bits.
TEST(Restart, TerminatedRunCheckpointsAndResumes) {
  const auto r = uninterrupted("restart_term", gate_and_float("verlet", "dynamic", 0.06));
  const auto t = r.dir / "term";
  auto res = sh("$D run " + r.case_file.string() + " --out " + t.string() +
                " --quiet --threads 1 --set time.end=100 & p=$!; "
                "while ! test -s " +
                t.string() +
                "/forces.csv; do sleep 0.01; done; "
                "sleep 0.03; kill -TERM $p; wait $p; echo exit $?");
  ASSERT_NE(res.output.find("exit 143"), std::string::npos) << res.output;
  const auto summary = read_text(t / "summary.json");
  EXPECT_EQ(damsph::summary_field(summary, "status"), "interrupted");
  EXPECT_FALSE(damsph::summary_field(summary, "checkpoint").empty());
  res = sh("$D resume " + t.string() + " --quiet --threads 1 --set time.end=0.06");
  ASSERT_EQ(res.code, 0) << res.output;
  expect_same_outputs(r.full, t);
}

TEST(Restart, ChangedCaseOrOtherKeysAreRefusedAndNothingIsWritten) {
  const auto dir = damsph::test::temp_dir("restart_refuse");
  const auto cf = damsph::test::write_text(dir / "c.toml", gate_and_float("symplectic", "dynamic", 0.06));
  const auto run = dir / "run";
  auto res = sh("$D run " + cf.string() + " --out " + run.string() + " --quiet --threads 1 --set time.max_steps=20");
  ASSERT_EQ(res.code, 0) << res.output;
  const auto series = read_text(run / "series.csv");
  // Only the end time may change.
  res = sh("$D resume " + run.string() + " --quiet --set time.cfl=0.1");
  EXPECT_EQ(res.code, 2) << res.output;
  EXPECT_NE(res.output.find("time.cfl"), std::string::npos) << res.output;
  // An edited case.toml no longer matches the checkpoint.
  fs::copy_file(run / "case.toml", run / "case.toml.orig");
  auto text = read_text(run / "case.toml");
  const auto at = text.find("cfl = ");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, text.find('\n', at) - at, "cfl = 0.1");
  damsph::test::write_text(run / "case.toml", text);
  res = sh("$D resume " + run.string() + " --quiet");
  EXPECT_EQ(res.code, 2) << res.output;
  EXPECT_NE(res.output.find("changed since checkpoint"), std::string::npos) << res.output;
  EXPECT_EQ(read_text(run / "series.csv"), series) << "a refused resume wrote output";
  // A frame the checkpoint lists is gone: the series would name a missing file.
  fs::copy_file(run / "case.toml.orig", run / "case.toml", fs::copy_options::overwrite_existing);
  fs::remove(run / "frames/walls_00000.vtu");
  res = sh("$D resume " + run.string() + " --quiet");
  EXPECT_EQ(res.code, 2) << res.output;
  EXPECT_NE(res.output.find("walls_00000.vtu' is missing"), std::string::npos) << res.output;
  EXPECT_EQ(read_text(run / "series.csv"), series) << "a refused resume wrote output";
  // No checkpoint at all.
  fs::remove_all(run / "checkpoints");
  res = sh("$D resume " + run.string() + " --quiet");
  EXPECT_EQ(res.code, 2) << res.output;
  EXPECT_NE(res.output.find("no checkpoint"), std::string::npos) << res.output;
}

// Output settings never change the solution: three runs with different
// force, probe, series, gauge and frame intervals (one without frames) take
// the same steps and force evaluations and end in the same state.
class OutputSettings : public ::testing::TestWithParam<std::string> {};
TEST_P(OutputSettings, GiveTheSameSolution) {
  const auto dir = damsph::test::temp_dir("output_settings");
  const auto cf = damsph::test::write_text(dir / "c.toml", gate_and_float(GetParam(), "dynamic", 0.05));
  auto run = [&](const std::string& name, const std::string& sets) {
    const auto res = sh("$D run " + cf.string() + " --out " + (dir / name).string() + " --quiet --threads 1 " + sets);
    EXPECT_EQ(res.code, 0) << res.output;
    return dir / name;
  };
  const auto a = run("a", "");
  const auto b = run("b",
                     "--set output.force_interval=0 --set output.probe_interval=0.0037 --set output.series_interval=0 "
                     "--set output.frame_interval=0.025 --set output.gauge_interval=0");
  const auto c =
      run("c", "--set output.frames=false --set output.force_interval=0.01 --set output.probe_interval=0.02");
  for (const auto& key : {"steps", "force_evaluations", "simulated_time", "relative_mass_change"}) {
    EXPECT_EQ(damsph::summary_field(read_text(a / "summary.json"), key),
              damsph::summary_field(read_text(b / "summary.json"), key))
        << key;
    EXPECT_EQ(damsph::summary_field(read_text(a / "summary.json"), key),
              damsph::summary_field(read_text(c / "summary.json"), key))
        << key;
  }
  // The final frame (a: frame 5 at 0.05 s; b: frame 2 at 0.05 s) bit for bit.
  for (const char* part : {"fluid", "walls"}) {
    const auto fa = a / "frames" / (std::string(part) + "_00005.vtu");
    const auto fb = b / "frames" / (std::string(part) + "_00002.vtu");
    ASSERT_TRUE(fs::exists(fa) && fs::exists(fb)) << part;
    EXPECT_TRUE(read_text(fa) == read_text(fb)) << "final " << part << " frames differ";
  }
  EXPECT_TRUE(fs::is_empty(c / "frames"));
  // The last series row (written at the end time by each run).
  auto last_row = [](const fs::path& folder) {
    auto text = read_text(folder / "series.csv");
    text.pop_back();
    return text.substr(text.rfind('\n') + 1);
  };
  const auto ra = last_row(a), rb = last_row(b), rc = last_row(c);
  EXPECT_EQ(ra, rb);
  EXPECT_EQ(ra, rc);
  EXPECT_EQ(ra.rfind("0.05,", 0), 0u) << ra;
}
INSTANTIATE_TEST_SUITE_P(EveryIntegrator, OutputSettings,
                         ::testing::Values("predictor_corrector", "symplectic", "verlet", "beeman"));
