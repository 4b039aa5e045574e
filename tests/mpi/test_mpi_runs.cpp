// One case on several MPI ranks (docs/mpi.md): `mpirun -np N damsph run`
// writes every CSV, frame, profile and summary figure bit for bit as the
// plain run does, for N = 1 to 4 and with several threads per rank, and a
// run stopped on 2 ranks resumes on 3 to the same bits. Only the first rank
// writes. Skipped in a build without MPI, which refuses to run under mpirun.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include "damsph/io/files.hpp"
#include "damsph/parallel/ranks.hpp"
#include "test_util.hpp"

namespace fs = std::filesystem;

namespace {
using damsph::test::read_text;
using Result = damsph::test::ShellResult;

// Runs a shell command line; $D is damsph, $M mpirun (root allowed, more
// ranks than cores allowed, no core binding: a rank's threads may spread).
Result sh(const std::string& script) {
  return damsph::test::shell("D='" + std::string(DAMSPH_EXE) + "'; M='" + std::string(DAMSPH_MPIEXEC) +
                                 " --oversubscribe --allow-run-as-root --bind-to none'",
                             script);
}

#define SKIP_WITHOUT_MPI() \
  if (!damsph::mpi_built()) GTEST_SKIP() << "built without MPI (DAMSPH_MPI=OFF)"

// The same files in both folders, byte for byte (the log, the summary and
// the checkpoints aside), and the same particles in every frame (a run on
// several ranks writes each frame part as a .pvtu of one piece per rank), at
// least `min_files` of them (a frame part counts one), and the same summary
// figures (the ranks and the exchange's clock time aside).
void expect_same_outputs(const fs::path& a, const fs::path& b, std::size_t min_files) {
  EXPECT_GE(damsph::test::expect_same_files(a, b, true), min_files);
  EXPECT_EQ(damsph::test::summary_figures(a, {"ranks"}), damsph::test::summary_figures(b, {"ranks"}));
}

// The plain run (no mpirun), then the same case on each rank count; every
// output compared with the plain run's.
// `mpi_sets`: options of the runs under mpirun only (--decomposition).
void expect_rank_counts_agree(const std::string& name, const std::string& text, const std::vector<int>& counts,
                              std::size_t min_files, const std::string& sets = "", const std::string& mpi_sets = "") {
  const auto dir = damsph::test::temp_dir(name);
  const auto file = damsph::test::write_text(dir / "case.toml", text);
  const auto plain = dir / "plain";
  auto res = sh("$D run " + file.string() + " --out " + plain.string() + " --quiet --threads 1" + sets);
  ASSERT_EQ(res.code, 0) << res.output;
  const auto summary = read_text(plain / "summary.json");
  ASSERT_EQ(damsph::summary_field(summary, "status"), "completed");
  ASSERT_GE(std::stol(damsph::summary_field(summary, "steps")), 100) << "a few hundred steps";
  for (const int n : counts) {
    const auto out = dir / ("np" + std::to_string(n));
    res = sh("$M -np " + std::to_string(n) + " $D run " + file.string() + " --out " + out.string() +
             " --quiet --threads 1" + sets + mpi_sets);
    ASSERT_EQ(res.code, 0) << n << " ranks: " << res.output;
    EXPECT_TRUE(res.output.empty()) << n << " ranks, --quiet: " << res.output;
    EXPECT_EQ(damsph::summary_field(read_text(out / "summary.json"), "ranks"), std::to_string(n));
    // One piece a rank, the parallel set listing them; one rank, one file.
    const auto frame0 = out / "frames" / (n > 1 ? "fluid_00000.pvtu" : "fluid_00000.vtu");
    EXPECT_TRUE(fs::is_regular_file(frame0)) << frame0;
    if (n > 1) {
      EXPECT_TRUE(fs::is_regular_file(out / "frames" / ("walls_00000_p" + std::to_string(n - 1) + ".vtu")));
      EXPECT_FALSE(fs::exists(out / "frames" / ("fluid_00000_p" + std::to_string(n) + ".vtu")));
    }
    expect_same_outputs(plain, out, min_files);
  }
  fs::remove_all(dir);
}

// The flume of the restart tests at dx = 5 mm (about 2600 particles, 11
// blocks of the rate pass): a lifting gate, probes, a gauge, profiles.
std::string gate_case(bool floating, const std::string& walls) {
  return damsph::test::gate_case("mpi_gate", "predictor_corrector", walls, 0.03, floating, R"([[probe]]
name = "p1"
at = [0.1, 0.02]
[[gauge]]
name = "g1"
x = 0.3
[output]
frame_interval = 0.01
series_interval = 0.002
force_interval = 0.001
probe_interval = 0.001
gauge_interval = 0.003
profile_times = [0.01, 0.02]
)");
}

// A 3D tank with a box in the way of a collapsing column (dx = 12.5 mm).
std::string box_3d_case() {
  return R"([case]
name = "mpi_box3d"
dimension = 3
[tank]
min = [0.0, 0.0, 0.0]
max = [0.3, 0.15, 0.2]
[[fluid]]
min = [0.0, 0.0, 0.0]
max = [0.1, 0.15, 0.125]
[[obstacle]]
name = "box"
shape = "box"
min = [0.175, 0.05, 0.0]
max = [0.2125, 0.1, 0.05]
[particles]
dx = 0.0125
[time]
end = 0.05
[[probe]]
name = "p1"
at = [0.05, 0.075, 0.02]
[output]
frame_interval = 0.025
series_interval = 0.001
force_interval = 0.001
probe_interval = 0.001
)";
}
}  // namespace

TEST(MpiRanks, GateCase2dSameBitsOn1To4Ranks) {
  SKIP_WITHOUT_MPI();
  // 4 frames x 2 parts, pvd, series, forces, probes, gauges, 2 profiles, case.toml, marker
  expect_rank_counts_agree("mpi_gate", gate_case(false, "mdbc"), {1, 2, 3, 4}, 14, " --set particles.dx=0.005");
}

// Without XSPH the ranks send no xsph rows (the pass writes +0 everywhere).
TEST(MpiRanks, GateCase2dWithoutXsphSameBitsOn2And3Ranks) {
  SKIP_WITHOUT_MPI();
  expect_rank_counts_agree("mpi_gate_noxsph", gate_case(false, "mdbc"), {2, 3}, 14,
                           " --set particles.dx=0.005 --set physics.xsph=0");
}

TEST(MpiRanks, FloatingBody2dSameBitsOn2And3Ranks) {
  SKIP_WITHOUT_MPI();
  expect_rank_counts_agree("mpi_float", gate_case(true, "dynamic"), {2, 3}, 15, " --set particles.dx=0.005");
}

TEST(MpiRanks, Obstacle3dSameBitsOn2And3Ranks) {
  SKIP_WITHOUT_MPI();
  expect_rank_counts_agree("mpi_box3d", box_3d_case(), {2, 3}, 8);
}

// The first split kept (--frozen-rank-split) moves work between ranks, not
// results; the imbalance figure is the slowest rank's time over the mean, so
// between 1 and the rank count.
TEST(MpiRanks, FrozenRankSplitSameBitsAndItsImbalance) {
  SKIP_WITHOUT_MPI();
  const auto dir = damsph::test::temp_dir("mpi_frozen");
  const auto file = damsph::test::write_text(dir / "case.toml", box_3d_case());
  auto res = sh("$D run " + file.string() + " --out " + (dir / "plain").string() + " --quiet --threads 1");
  ASSERT_EQ(res.code, 0) << res.output;
  const auto out = dir / "np3";
  res = sh("$M -np 3 $D run " + file.string() + " --out " + out.string() + " --quiet --threads 1 --frozen-rank-split");
  ASSERT_EQ(res.code, 0) << res.output;
  expect_same_outputs(dir / "plain", out, 8);
  const auto summary = read_text(out / "summary.json");
  const double imbalance = std::stod(damsph::summary_field(summary, "rate_imbalance"));
  EXPECT_GE(imbalance, 1.0);
  EXPECT_LE(imbalance, 3.0);
  EXPECT_GT(std::stod(damsph::summary_field(summary, "rate_pass_seconds")), 0);
  fs::remove_all(dir);
}

// Two ranks of two threads each against the plain one-thread run, and three
// decomposed ones.
TEST(MpiRanks, TwoRanksOfTwoThreadsSameBits) {
  SKIP_WITHOUT_MPI();
  const auto dir = damsph::test::temp_dir("mpi_threads");
  const auto file = damsph::test::write_text(dir / "case.toml", gate_case(true, "dynamic"));
  const std::string sets = " --quiet --set particles.dx=0.005";
  auto res = sh("$D run " + file.string() + " --out " + (dir / "plain").string() + " --threads 1" + sets);
  ASSERT_EQ(res.code, 0) << res.output;
  res = sh("$M -np 2 $D run " + file.string() + " --out " + (dir / "np2t2").string() + " --threads 2" + sets);
  ASSERT_EQ(res.code, 0) << res.output;
  EXPECT_EQ(damsph::summary_field(read_text(dir / "np2t2" / "summary.json"), "threads"), "2");
  expect_same_outputs(dir / "plain", dir / "np2t2", 15);
  // Decomposed: 3 ranks of 2 threads (each rank's region split into blocks
  // by its threads).
  res = sh("$M -np 3 $D run " + file.string() + " --out " + (dir / "np3t2").string() + " --threads 2" + sets +
           " --decomposition space");
  ASSERT_EQ(res.code, 0) << res.output;
  EXPECT_EQ(damsph::summary_field(read_text(dir / "np3t2" / "summary.json"), "threads"), "2");
  expect_same_outputs(dir / "plain", dir / "np3t2", 15);
  fs::remove_all(dir);
}

// Stopped on 2 ranks (time.max_steps), resumed on 3 to the end: the
// checkpoint is the whole state, which every rank reads.
TEST(MpiRanks, StoppedOnTwoRanksResumedOnThreeSameBits) {
  SKIP_WITHOUT_MPI();
  const auto dir = damsph::test::temp_dir("mpi_restart");
  const auto file = damsph::test::write_text(dir / "case.toml", gate_case(true, "dynamic"));
  const std::string sets = " --quiet --threads 1 --set particles.dx=0.005";
  auto res = sh("$D run " + file.string() + " --out " + (dir / "plain").string() + sets);
  ASSERT_EQ(res.code, 0) << res.output;
  const auto cut = dir / "cut";
  res = sh("$M -np 2 $D run " + file.string() + " --out " + cut.string() + sets + " --set time.max_steps=90");
  ASSERT_EQ(res.code, 0) << res.output;
  EXPECT_EQ(damsph::summary_field(read_text(cut / "summary.json"), "status"), "stopped");
  res = sh("$M -np 3 $D resume " + cut.string() + " --quiet --threads 1 --set time.max_steps=0");
  ASSERT_EQ(res.code, 0) << res.output;
  EXPECT_EQ(damsph::summary_field(read_text(cut / "summary.json"), "status"), "completed");
  EXPECT_EQ(damsph::summary_field(read_text(cut / "summary.json"), "ranks"), "3");
  expect_same_outputs(dir / "plain", cut, 15);
  fs::remove_all(dir);
}

// SIGTERM reaches the ranks at different times: they agree to stop after
// the same step, the first writes the checkpoint, and the run resumes on one
// rank (no mpirun) to the bits of a plain run to the same end time.
TEST(MpiRanks, TerminatedOnTwoRanksStopsTogetherAndResumesOnOne) {
  SKIP_WITHOUT_MPI();
  const auto dir = damsph::test::temp_dir("mpi_term");
  const auto file = damsph::test::write_text(dir / "case.toml", gate_case(true, "dynamic"));
  const std::string sets = " --quiet --threads 1 --set particles.dx=0.005";
  const auto t = dir / "term";
  auto res = sh("$M -np 2 $D run " + file.string() + " --out " + t.string() + sets +
                " --set time.end=100 & p=$!; while ! test -s " + t.string() +
                "/forces.csv; do sleep 0.01; done; sleep 0.2; kill -TERM $p; wait $p; echo exit $?");
  const auto summary = read_text(t / "summary.json");
  ASSERT_EQ(damsph::summary_field(summary, "status"), "interrupted") << res.output;
  EXPECT_EQ(damsph::summary_field(summary, "reason").rfind("signal 15", 0), 0u) << summary;
  ASSERT_FALSE(damsph::summary_field(summary, "checkpoint").empty());
  // A little past the checkpoint, so the resumed run has steps to take.
  const std::string end = std::to_string(std::stod(damsph::summary_field(summary, "simulated_time")) + 0.004);
  res = sh("$D resume " + t.string() + " --quiet --threads 1 --set time.end=" + end);
  ASSERT_EQ(res.code, 0) << res.output;
  res = sh("$D run " + file.string() + " --out " + (dir / "plain").string() + sets + " --set time.end=" + end);
  ASSERT_EQ(res.code, 0) << res.output;
  expect_same_outputs(dir / "plain", t, 8);
  fs::remove_all(dir);
}

// Domain decomposition (--decomposition space): each rank holds its slab's
// particles and a halo; the same bits as the plain run (one rank under
// mpirun is one slab), with mDBC walls (a halo two queries and a ghost
// offset deep), a lifting gate, probes, a gauge and profiles.
TEST(MpiDecomposed, GateCase2dSameBitsOn1To4Ranks) {
  SKIP_WITHOUT_MPI();
  expect_rank_counts_agree("mpi_dd_gate", gate_case(false, "mdbc"), {1, 2, 3, 4}, 14, " --set particles.dx=0.005",
                           " --decomposition space");
}

TEST(MpiDecomposed, Obstacle3dSameBitsOn2And4Ranks) {
  SKIP_WITHOUT_MPI();
  expect_rank_counts_agree("mpi_dd_box3d", box_3d_case(), {2, 4}, 8, "", " --decomposition space");
}

// mDBC in 3D: the walls' halo one query deep, the fluid's two and the
// largest ghost offset (along any axis) deeper.
TEST(MpiDecomposed, Obstacle3dMdbcSameBitsOn3Ranks) {
  SKIP_WITHOUT_MPI();
  expect_rank_counts_agree("mpi_dd_box3d_mdbc", box_3d_case(), {3}, 8, " --set boundary.model=mdbc",
                           " --decomposition space");
}

// Halo correctness against the whole store: after some steps (the water
// moving, particles migrated), each particle's neighbour list on its rank,
// with the halo, is the one-rank list, id for id and in order; every
// particle on exactly one rank (tests/mpi/halo_check.cpp). 2D with mDBC
// (the deep fluid halo) on 3 ranks, 3D with an obstacle on 4 and 8, where
// the bisection cuts across more than one axis (the halo then reaches
// across edges and corners of the regions).
TEST(MpiDecomposed, HaloHoldsEveryNeighbourOfEveryParticle) {
  SKIP_WITHOUT_MPI();
  const auto dir = damsph::test::temp_dir("mpi_dd_halo");
  const auto gate = damsph::test::write_text(dir / "gate.toml", gate_case(false, "mdbc"));
  const auto box = damsph::test::write_text(dir / "box.toml", box_3d_case());
  const std::string check = " '" + std::string(DAMSPH_HALO_CHECK) + "' ";
  auto res = sh("$M -np 3" + check + gate.string() + " 150 --set particles.dx=0.005 --set time.end=1");
  ASSERT_EQ(res.code, 0) << res.output;
  EXPECT_NE(res.output.find(" 0 lists differ"), std::string::npos) << res.output;
  EXPECT_EQ(res.output.find(" 0 halo particles"), std::string::npos) << res.output;
  res = sh("$M -np 4" + check + box.string() + " 40 --set time.end=1");
  ASSERT_EQ(res.code, 0) << res.output;
  EXPECT_NE(res.output.find(" 0 lists differ"), std::string::npos) << res.output;
  EXPECT_NE(res.output.find("cuts across x, z"), std::string::npos) << res.output;
  res = sh("$M -np 8" + check + box.string() + " 40 --set time.end=1");
  ASSERT_EQ(res.code, 0) << res.output;
  EXPECT_NE(res.output.find(" 0 lists differ"), std::string::npos) << res.output;
  const auto cuts = res.output.substr(res.output.find("cuts across"));
  for (const char* axis : {"x", "y", "z"}) EXPECT_NE(cuts.find(axis), std::string::npos) << res.output;
  fs::remove_all(dir);
}

// Migration under a fast flow: to 0.12 s the released water runs along the
// 4 ranks' slabs (over 1 m/s), particles cross slab faces every few steps
// and the slabs move with the water; the same bits as the plain run, and
// the first rank's log counts its halo and the particles that crossed.
TEST(MpiDecomposed, ParticlesMigrateUnderAFastFlowSameBits) {
  SKIP_WITHOUT_MPI();
  const auto dir = damsph::test::temp_dir("mpi_dd_migrate");
  const auto file = damsph::test::write_text(dir / "case.toml", gate_case(false, "dynamic"));
  const std::string sets = " --quiet --threads 1 --set particles.dx=0.005 --set time.end=0.12";
  auto res = sh("$D run " + file.string() + " --out " + (dir / "plain").string() + sets);
  ASSERT_EQ(res.code, 0) << res.output;
  const auto out = dir / "np4";
  res = sh("$M -np 4 $D run " + file.string() + " --out " + out.string() + sets + " --decomposition space");
  ASSERT_EQ(res.code, 0) << res.output;
  expect_same_outputs(dir / "plain", out, 14);
  const auto log = read_text(out / "damsph.log");
  const auto at = log.find("domain decomposition:");
  ASSERT_NE(at, std::string::npos) << log;
  // "... B a particle, N halo particles at its last pass, M particles moved ..."
  std::istringstream line(log.substr(log.find(" B a particle, ", at) + 15));
  std::size_t halo = 0, moved = 0;
  std::string word;
  line >> halo >> word >> word >> word >> word >> word >> word >> moved;
  EXPECT_GT(halo, 50u) << log.substr(at, 200);
  EXPECT_GT(moved, 100u) << log.substr(at, 200);
  // The slabs rebalanced at every pass (above) or the first pass's kept:
  // other slabs, other migrations, the same bits.
  const auto frozen = dir / "np4_frozen";
  res = sh("$M -np 4 $D run " + file.string() + " --out " + frozen.string() + sets +
           " --decomposition space --frozen-rank-split");
  ASSERT_EQ(res.code, 0) << res.output;
  expect_same_outputs(dir / "plain", frozen, 14);
  fs::remove_all(dir);
}

// Stopped decomposed on 2 ranks, resumed decomposed on 3: the checkpoint is
// the whole store, which each rank reads and keeps its slab of.
TEST(MpiDecomposed, StoppedOnTwoRanksResumedOnThreeSameBits) {
  SKIP_WITHOUT_MPI();
  const auto dir = damsph::test::temp_dir("mpi_dd_restart");
  const auto file = damsph::test::write_text(dir / "case.toml", gate_case(false, "dynamic"));
  const std::string sets = " --quiet --threads 1 --set particles.dx=0.005";
  auto res = sh("$D run " + file.string() + " --out " + (dir / "plain").string() + sets);
  ASSERT_EQ(res.code, 0) << res.output;
  const auto cut = dir / "cut";
  res = sh("$M -np 2 $D run " + file.string() + " --out " + cut.string() + sets +
           " --decomposition space --set time.max_steps=90");
  ASSERT_EQ(res.code, 0) << res.output;
  EXPECT_EQ(damsph::summary_field(read_text(cut / "summary.json"), "status"), "stopped");
  res = sh("$M -np 3 $D resume " + cut.string() + " --quiet --threads 1 --decomposition space --set time.max_steps=0");
  ASSERT_EQ(res.code, 0) << res.output;
  EXPECT_EQ(damsph::summary_field(read_text(cut / "summary.json"), "status"), "completed");
  expect_same_outputs(dir / "plain", cut, 14);
  fs::remove_all(dir);
}

// The passes that read values their neighbours computed from their own
// neighbours (mDBC ghost nodes, the kernel correction, SPS stresses) take a
// halo twice as deep; with the MLS density filter (its own sort and halo)
// and the symplectic integrator (rates carried from one step to the next
// through the migration).
TEST(MpiDecomposed, ChainedPassesFilterAndSymplecticSameBitsOn3Ranks) {
  SKIP_WITHOUT_MPI();
  const std::string text = damsph::test::gate_case("mpi_dd_chain", "symplectic", "mdbc", 0.03, false, R"([[probe]]
name = "p1"
at = [0.1, 0.02]
[output]
series_interval = 0.002
force_interval = 0.001
probe_interval = 0.001
)");
  expect_rank_counts_agree("mpi_dd_chain", text, {3}, 6,
                           " --set particles.dx=0.005 --set physics.kernel_correction=true"
                           " --set physics.viscosity.model=laminar_sps --set physics.density_filter.model=mls"
                           " --set physics.density_filter.every=5",
                           " --decomposition space");
}

// A floating body: its load is summed exactly over the ranks' wall
// particles (each with its fluid neighbours from the halo) every step.
TEST(MpiDecomposed, FloatingBody2dSameBitsOn2And3Ranks) {
  SKIP_WITHOUT_MPI();
  expect_rank_counts_agree("mpi_dd_float", gate_case(true, "dynamic"), {2, 3}, 15, " --set particles.dx=0.005",
                           " --decomposition space");
}

// Particle shifting after the step: a halo gathered without a sort (the
// rates stay valid), the store put in the one-rank order by key, two
// queries deep (its second pass reads the first's results).
TEST(MpiDecomposed, ShiftingSameBitsOn2And3Ranks) {
  SKIP_WITHOUT_MPI();
  expect_rank_counts_agree("mpi_dd_shift", gate_case(false, "dynamic"), {2, 3}, 14,
                           " --set particles.dx=0.005 --set physics.shifting=fickian", " --decomposition space");
}

// Other commands refuse several ranks (exit 2, one message); a bad case
// ends every rank with exit 2 and writes nothing.
TEST(MpiRanks, OtherCommandsAndBadInputEndEveryRank) {
  SKIP_WITHOUT_MPI();
  const auto dir = damsph::test::temp_dir("mpi_refuse");
  const auto file = damsph::test::write_text(dir / "case.toml", gate_case(false, "dynamic"));
  auto res = sh("$M -np 2 $D check " + file.string());
  EXPECT_EQ(res.code, 2) << res.output;
  EXPECT_NE(res.output.find("only `damsph run` and `damsph resume` run on several MPI ranks (2 here)"),
            std::string::npos)
      << res.output;
  res = sh("$M -np 2 $D run " + file.string() + " --out " + (dir / "bad").string() + " --quiet --set particles.dx=-1");
  EXPECT_EQ(res.code, 2) << res.output;
  EXPECT_NE(res.output.find("particles.dx"), std::string::npos) << res.output;
  EXPECT_FALSE(fs::exists(dir / "bad"));
  fs::remove_all(dir);
}

// A build without MPI started by mpirun: each process would run the whole
// case into the same folder, so each refuses (exit 2), nothing written.
TEST(MpiRanks, BuildWithoutMpiRefusesSeveralRanks) {
  if (damsph::mpi_built()) GTEST_SKIP() << "built with MPI";
  if (sh("command -v " + std::string(DAMSPH_MPIEXEC)).code != 0) GTEST_SKIP() << "no mpirun to try it with";
  const auto dir = damsph::test::temp_dir("mpi_off");
  const auto file = damsph::test::write_text(dir / "case.toml", gate_case(false, "dynamic"));
  const auto res = sh("$M -np 2 $D run " + file.string() + " --out " + (dir / "out").string() + " --quiet");
  EXPECT_EQ(res.code, 2) << res.output;
  EXPECT_NE(res.output.find("built without MPI (DAMSPH_MPI=OFF), so it cannot share a run between 2 ranks"),
            std::string::npos)
      << res.output;
  EXPECT_FALSE(fs::exists(dir / "out"));
  fs::remove_all(dir);
}
