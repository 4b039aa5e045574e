// Every 2D case of the reference study (cases/study/2d/) passes validation
// and runs 0.1 s at twice its spacing without a health-check failure, and
// its water-level outputs are well formed.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include "damsph/output/water_level.hpp"
#include "damsph/solver/simulation.hpp"
#include "test_util.hpp"

using namespace damsph;
namespace fs = std::filesystem;

TEST(StudyCases2d, EveryCaseChecksAndRunsATenthOfASecond) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(test::source_dir() / "cases" / "study" / "2d"))
    if (e.path().extension() == ".toml" && e.path().filename() != "validate.toml")  // the suite manifest
      files.push_back(e.path());
  std::sort(files.begin(), files.end());
  ASSERT_EQ(files.size(), 12u);  // runs 1a, 1b, 2, 3, 4, 5, each with the study's and modern numerics
  for (const auto& f : files) {
    SCOPED_TRACE(f.string());
    const CaseConfig study = read_case(f.string());
    EXPECT_FALSE(study.gauges.empty());
    EXPECT_FALSE(study.output.profile_times.empty());
    const CaseConfig c = read_case(f.string(), {fmt::format("particles.dx={}", 2 * study.particles.dx)});
    Simulation<2> sim(c);
    WaterLevel<2> level(c);
    level.update(sim.particles());
    // At rest, the depth at the first gauge is the still-water depth (the
    // gauges stand on the tank floor or, run 4 and 5 aside, behind the gate).
    const auto w0 = level.column({c.gauges[0].at[0]});
    EXPECT_GE(w0.depth, 0.0);
    while (sim.time() < 0.1) {
      sim.step();
      const auto bad = sim.check_health();
      ASSERT_FALSE(bad.has_value()) << bad->reason;
    }
    EXPECT_EQ(sim.leaked_count(), 0u);
    level.update(sim.particles());
    const std::string csv = profile_csv(level, c, sim.time());
    EXPECT_EQ(csv.rfind("time_s,x_m,depth_m,surface_m,bed_m\n", 0), 0u);
    EXPECT_EQ(csv.find('#'), std::string::npos) << "no comment lines in a CSV";
    for (const auto& g : c.gauges) {
      const auto w = level.column({g.at[0]});
      EXPECT_GE(w.depth, 0.0) << g.name;
      EXPECT_LT(w.surface, c.tank.interior.hi[1] + 2 * c.h) << g.name;
    }
  }
}
