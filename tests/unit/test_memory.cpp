// The memory estimate against the particles a case really builds.
#include <gtest/gtest.h>

#include "damsph/solver/memory.hpp"
#include "damsph/solver/simulation.hpp"
#include "test_util.hpp"

using namespace damsph;

namespace {
template <int Dim>
void expect_close_to_the_built_case(const std::string& rel, const std::vector<std::string>& sets) {
  const auto c = read_case((test::source_dir() / rel).string(), sets);
  const auto m = estimate_memory(c);
  Simulation<Dim> sim(c);
  const auto& P = sim.particles();
  std::size_t fluid = 0;
  for (std::size_t i = 0; i < P.size(); ++i) fluid += P.is_fluid(i);
  const double boundary = static_cast<double>(P.size() - fluid);
  // Water from its volume: within 5 % (lattice rounding at the block faces,
  // obstacles not carved out); walls from their faces' areas: within 30 %.
  EXPECT_NEAR(m.fluid / static_cast<double>(fluid), 1.0, 0.05) << rel;
  EXPECT_NEAR(m.boundary / boundary, 1.0, 0.3) << rel << ": " << m.boundary << " vs " << boundary;
  // The fields a run registers, plus the cell sort's two index arrays.
  EXPECT_DOUBLE_EQ(m.bytes_per_particle, static_cast<double>(P.bytes_per_particle() + 2 * sizeof(std::uint32_t)))
      << rel;
  EXPECT_GT(m.bytes, m.particles() * m.bytes_per_particle);
}
}  // namespace

TEST(MemoryEstimate, MatchesTheBuiltParticles) {
  // Coarse spacings that do not fit the water in whole layers: filled to the nearest.
  const std::string near = "particles.fill=nearest";
  expect_close_to_the_built_case<2>("cases/2d/dam_break_1a.toml", {"particles.dx=0.02", near});
  expect_close_to_the_built_case<2>("cases/2d/obstacle_triangle.toml", {"particles.dx=0.02", near});
  expect_close_to_the_built_case<2>("cases/2d/dam_break_1a.toml", {"particles.dx=0.02", "boundary.model=mdbc", near});
  expect_close_to_the_built_case<2>("cases/2d/dam_break_1a.toml",
                                    {"particles.dx=0.02", "boundary.model=repulsive", near});
  expect_close_to_the_built_case<3>("cases/3d/collapse.toml", {"particles.dx=0.02", near});
}

TEST(MemoryEstimate, OptionsThatAddFieldsCostMore) {
  const auto base = test::case_from_text(test::still_water_2d_case());
  const auto beeman = test::case_from_text(test::still_water_2d_case(), {"time.integrator=beeman"});
  const auto mdbc = test::case_from_text(test::still_water_2d_case(), {"boundary.model=mdbc"});
  const auto verlet = test::case_from_text(test::still_water_2d_case(), {"time.integrator=verlet"});
  const double b0 = estimate_memory(base).bytes_per_particle;  // predictor-corrector
  // Beeman's history: 2 Dim + 2 doubles, less the step-start positions (Dim
  // doubles) that only the predictor-corrector keeps; Verlet keeps none;
  // mDBC's ghost offsets: Dim doubles.
  EXPECT_DOUBLE_EQ(estimate_memory(beeman).bytes_per_particle - b0, (2 * 2 + 2 - 2) * 8.0);
  EXPECT_DOUBLE_EQ(estimate_memory(verlet).bytes_per_particle - b0, -2 * 8.0);
  EXPECT_DOUBLE_EQ(estimate_memory(mdbc).bytes_per_particle - b0, 2 * 8.0);
  // XSPH (on by default, 0.5): its correction, Dim doubles; without it the
  // store keeps no array of zeros, and a run registers none.
  const auto no_xsph = test::case_from_text(test::still_water_2d_case(), {"physics.xsph=0"});
  EXPECT_DOUBLE_EQ(estimate_memory(no_xsph).bytes_per_particle - b0, -2 * 8.0);
  EXPECT_EQ(Simulation<2>(no_xsph).particles().registry.find("xsph"), nullptr);
  EXPECT_NE(Simulation<2>(base).particles().registry.find("xsph"), nullptr);
  // Shifting's work space (2D): dr, normal, shift (Dim each) and div; with
  // the Taylor correction also grad rho (Dim), grad v (Dim^2), the velocity
  // and density corrections (Dim + 1).
  const auto shift = test::case_from_text(test::still_water_2d_case(), {"physics.shifting=\"fickian\""});
  const auto taylor = test::case_from_text(
      test::still_water_2d_case(), {"physics.shifting.model=\"fickian\"", "physics.shifting.correct_fields=true"});
  EXPECT_DOUBLE_EQ(estimate_memory(shift).bytes_per_particle - b0, (3 * 2 + 1) * 8.0);
  EXPECT_DOUBLE_EQ(estimate_memory(taylor).bytes_per_particle - b0, (3 * 2 + 1 + 2 + 4 + 2 + 1) * 8.0);
}
