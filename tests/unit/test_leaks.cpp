// Leak detection: fluid inside a tank wall or an obstacle is counted as
// leaked and removed, for every wall model, even where it is still inside
// the particle domain.
#include <gtest/gtest.h>

#include "damsph/solver/simulation.hpp"
#include "test_util.hpp"

using namespace damsph;

namespace {
std::size_t fluid_of(const Particles<2>& P) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < P.size(); ++i) n += P.is_fluid(i);
  return n;
}
}  // namespace

TEST(Leaks, FluidInsideTheFloorOrAnObstacleIsCountedForEveryWallModel) {
  const std::string text = std::string(test::still_water_2d_case()) +
                           "[[obstacle]]\nname = \"block\"\nshape = \"box\"\nmin = [0.3, 0.0]\nmax = [0.4, 0.1]\n";
  for (const std::string model : {"dynamic", "mdbc", "repulsive"}) {
    const auto c = test::case_from_text(text, {"boundary.model=" + model});
    Simulation<2> sim(c);
    auto& P = sim.particles();
    const std::size_t fluid0 = fluid_of(P);
    std::size_t moved = 0;
    for (std::size_t i = 0; i < P.size() && moved < 3; ++i) {
      if (!P.is_fluid(i)) continue;
      // 8 mm under the floor (inside the wall: the particle domain reaches further),
      // in the middle of the block, and one just above the water (open top: not a leak).
      const Real at[3][2] = {{0.1, -0.008}, {0.35, 0.05}, {0.2, 0.25}};
      P.x[0][i] = at[moved][0];
      P.x[1][i] = at[moved][1];
      ++moved;
    }
    ASSERT_EQ(moved, 3u);
    EXPECT_FALSE(sim.check_health()) << model;
    EXPECT_EQ(sim.leaked_count(), 2u) << model;
    EXPECT_EQ(fluid_of(sim.particles()), fluid0 - 2) << model;
  }
}

// Fluid at rest in its initial place (dx/2 from every face) is never a leak.
TEST(Leaks, TheInitialStateHasNone) {
  const auto c = test::case_from_text(std::string(test::still_water_2d_case()) +
                                      "[[obstacle]]\nname = \"tri\"\nshape = \"polygon\"\n"
                                      "vertices = [[0.2, 0.0], [0.4, 0.0], [0.3, 0.1]]\n");
  Simulation<2> sim(c);
  EXPECT_FALSE(sim.check_health());
  EXPECT_EQ(sim.leaked_count(), 0u);
}
