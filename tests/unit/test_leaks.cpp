// Leak detection: fluid inside a tank wall or an obstacle is counted as
// leaked and removed, for every wall model, even where it is still inside
// the particle domain. Clumping: the share of the fluid closer than dx/2 to
// another fluid particle.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include <omp.h>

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

// health.density_out: a fluid particle whose density left the bounds stops
// the run by default; with "remove" it is removed and counted instead, a
// wall particle out of bounds still stops it, and the removals count
// towards max_lost_fraction.
TEST(Leaks, DensityOutOfBoundsStopsOrRemovesTheFluidParticle) {
  auto spoil_fluid = [](Simulation<2>& sim, std::size_t count, Real rho) {
    auto& P = sim.particles();
    std::size_t done = 0;
    for (std::size_t i = 0; i < P.size() && done < count; ++i)
      if (P.is_fluid(i)) {
        P.rho[i] = rho;
        ++done;
      }
  };
  const std::string text = test::still_water_2d_case();
  {
    Simulation<2> sim(test::case_from_text(text));
    spoil_fluid(sim, 1, 400.0);
    const auto bad = sim.check_health();
    ASSERT_TRUE(bad);
    EXPECT_NE(bad->reason.find("density 400"), std::string::npos) << bad->reason;
  }
  {
    Simulation<2> sim(test::case_from_text(text, {"health.density_out=remove"}));
    const std::size_t fluid0 = fluid_of(sim.particles());
    spoil_fluid(sim, 2, 400.0);
    auto& P = sim.particles();
    for (std::size_t i = P.size(); i-- > 0;)
      if (P.is_fluid(i)) {
        P.rho[i] = 1600.0;  // above the default 1.5 rho0
        break;
      }
    EXPECT_FALSE(sim.check_health());
    EXPECT_EQ(sim.density_removed_count(), 3u);
    EXPECT_EQ(sim.leaked_count(), 0u);
    EXPECT_EQ(fluid_of(sim.particles()), fluid0 - 3);
    for (std::size_t i = 0; i < sim.particles().size(); ++i) EXPECT_NEAR(sim.particles().rho[i], 1000.0, 50.0);
    EXPECT_FALSE(sim.check_health());  // nothing more to remove
    EXPECT_EQ(sim.density_removed_count(), 3u);
  }
  {
    // A wall particle out of bounds, and a non-finite fluid density, still stop.
    Simulation<2> sim(test::case_from_text(text, {"health.density_out=remove"}));
    auto& P = sim.particles();
    for (std::size_t i = 0; i < P.size(); ++i)
      if (!P.is_fluid(i)) {
        P.rho[i] = 300.0;
        break;
      }
    ASSERT_TRUE(sim.check_health());
    EXPECT_EQ(sim.density_removed_count(), 0u);
    Simulation<2> nan_sim(test::case_from_text(text, {"health.density_out=remove"}));
    spoil_fluid(nan_sim, 1, std::numeric_limits<Real>::quiet_NaN());
    const auto bad = nan_sim.check_health();
    ASSERT_TRUE(bad);
    EXPECT_NE(bad->reason.find("non-finite"), std::string::npos) << bad->reason;
  }
  {
    // More removals than max_lost_fraction allows: the run stops and says why.
    Simulation<2> sim(test::case_from_text(text, {"health.density_out=remove", "health.max_lost_fraction=0.01"}));
    const std::size_t many = sim.initial_fluid_count() / 50 + 1;  // 2 % of the fluid
    spoil_fluid(sim, many, 400.0);
    const auto bad = sim.check_health();
    ASSERT_TRUE(bad);
    EXPECT_NE(bad->reason.find(fmt::format("{} were removed for their density", many)), std::string::npos)
        << bad->reason;
  }
}

// health.max_energy_gain: energy put into the fluid (here one particle given
// the kinetic energy of 6 % of the initial total) stops the run at the
// fastest particle; within the limit, or with the check off (the default),
// it does not.
TEST(Leaks, EnergyGainAboveTheLimitStopsTheRun) {
  const std::string text = test::still_water_2d_case();
  auto kick = [](Simulation<2>& sim, double fraction) {
    const double e0 = fluid_totals(sim).kinetic + fluid_totals(sim).potential;
    auto& P = sim.particles();
    for (std::size_t i = 0; i < P.size(); ++i)
      if (P.is_fluid(i)) {
        P.v[0][i] = std::sqrt(2 * fraction * e0 / P.mass);
        return P.id[i];
      }
    return std::uint32_t{0};
  };
  {
    Simulation<2> sim(test::case_from_text(text, {"health.max_energy_gain=0.05"}));
    EXPECT_FALSE(sim.check_health());
    const auto id = kick(sim, 0.06);
    const auto bad = sim.check_health();
    ASSERT_TRUE(bad);
    EXPECT_EQ(bad->particle_id, id);
    EXPECT_NE(bad->reason.find("total energy"), std::string::npos) << bad->reason;
    EXPECT_NE(bad->reason.find("limit 5 %"), std::string::npos) << bad->reason;
  }
  {
    Simulation<2> sim(test::case_from_text(text, {"health.max_energy_gain=0.05"}));
    kick(sim, 0.04);
    EXPECT_FALSE(sim.check_health());
  }
  {
    Simulation<2> sim(test::case_from_text(text));
    kick(sim, 0.5);
    EXPECT_FALSE(sim.check_health());
  }
}

// Clumping: the share of the fluid particles with another fluid particle
// closer than dx/2. The initial lattice has none (its pairs are dx apart);
// one particle moved onto its neighbour makes two, for any thread count;
// a wall particle that close is not counted.
TEST(Clumping, CloseFluidFractionCountsParticlesWithAFluidNeighbourWithinTheDistance) {
  const auto c = test::case_from_text(test::still_water_2d_case(), {"boundary.model=mdbc"});
  const Real dx = c.particles.dx;
  Simulation<2> sim(c);
  auto& P = sim.particles();
  const auto n = static_cast<Real>(fluid_of(P));
  EXPECT_EQ(sim.close_fluid_fraction(dx / 2), 0);
  EXPECT_EQ(sim.close_fluid_fraction(1.01 * dx), 1);  // every lattice particle has a neighbour dx away
  // A fluid particle in the middle of the block, moved 0.7 dx towards its
  // neighbour along x: 0.3 dx apart.
  std::size_t a = 0;
  for (std::size_t i = 0; i < P.size(); ++i)
    if (P.is_fluid(i) && std::abs(P.x[0][i] - 0.1 - dx / 2) < 0.1 * dx &&
        std::abs(P.x[1][i] - 0.05 - dx / 2) < 0.1 * dx)
      a = i;
  ASSERT_TRUE(P.is_fluid(a));
  P.x[0][a] += 0.7 * dx;
  const int saved = omp_get_max_threads();
  for (const int threads : {1, 2}) {
    omp_set_num_threads(threads);
    EXPECT_DOUBLE_EQ(sim.close_fluid_fraction(dx / 2), 2 / n) << threads << " threads";
  }
  omp_set_num_threads(saved);
  // The same particle next to a wall particle instead: not clumping.
  P.x[0][a] -= 0.7 * dx;
  std::size_t w = 0;
  for (std::size_t i = 0; i < P.size(); ++i)
    if (!P.is_fluid(i)) w = i;
  for (int d = 0; d < 2; ++d) P.x[d][w] = P.x[d][a] + (d == 0 ? 0.3 * dx : 0);
  EXPECT_EQ(sim.close_fluid_fraction(dx / 2), 0);
}
