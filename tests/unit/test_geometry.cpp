// Case setup: lattice fill counts, wall layers (depths, no gaps at corners,
// open sides), hydrostatic initial density.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <cmath>

#include "damsph/geometry/setup.hpp"
#include "damsph/physics/eos.hpp"
#include "test_util.hpp"

using namespace damsph;

TEST(Lattice, CartesianAndStaggeredFillTheVolume) {
  Box b;
  b.lo = {0, 0, 0};
  b.hi = {0.3, 0.2, 0.1};
  const Real dx = 0.01;
  std::size_t n2 = 0, n3 = 0, s2 = 0, s3 = 0;
  fill_lattice<2>(b, dx, Lattice::Cartesian, [&](const Vec<2>& x) {
    ++n2;
    EXPECT_GT(x[0], 0);
    EXPECT_LT(x[1], 0.2);
  });
  fill_lattice<3>(b, dx, Lattice::Cartesian, [&](const Vec<3>&) { ++n3; });
  fill_lattice<2>(b, dx, Lattice::Staggered, [&](const Vec<2>& x) {
    ++s2;
    EXPECT_TRUE(x[0] > 0 && x[0] < 0.3 && x[1] > 0 && x[1] < 0.2);
  });
  fill_lattice<3>(b, dx, Lattice::Staggered, [&](const Vec<3>&) { ++s3; });
  EXPECT_EQ(n2, 30u * 20u);
  EXPECT_EQ(n3, 30u * 20u * 10u);
  // Staggered: each particle stands for dx^Dim too (to within the boundary rows).
  EXPECT_NEAR(static_cast<double>(s2) / 600.0, 1.0, 0.05);
  EXPECT_NEAR(static_cast<double>(s3) / 6000.0, 1.0, 0.05);
}

TEST(TankWalls, TwoStaggeredLayersCloseFloorSidesAndCorners) {
  TankConfig t;
  t.interior.lo = {0, 0, 0};
  t.interior.hi = {1.0, 0.5, 0};
  t.open[1][1] = true;  // open top
  const Real dx = 0.02;
  const auto w = tank_walls<2>(t, dx, 2);
  ASSERT_FALSE(w.empty());
  for (const auto& x : w) {
    const bool inside = x[0] > 0 && x[0] < 1 && x[1] > 0 && x[1] < 0.5;
    EXPECT_FALSE(inside);
    EXPECT_LE(x[1], 0.5 + 1e-12) << "no wall above an open top";
    const Real depth = std::max({-x[0], x[0] - 1.0, -x[1]});
    EXPECT_TRUE(std::abs(depth - 0.5 * dx) < 1e-12 || std::abs(depth - dx) < 1e-12) << depth;
  }
  // No gaps: every point of the wetted faces has a wall particle within dx.
  auto nearest = [&](Real px, Real pz) {
    Real best = 1e9;
    for (const auto& x : w) best = std::min(best, std::hypot(x[0] - px, x[1] - pz));
    return best;
  };
  for (int i = 0; i <= 200; ++i) {
    EXPECT_LE(nearest(i * 0.005, 0.0), dx * 0.75);   // floor
    EXPECT_LE(nearest(0.0, i * 0.0025), dx * 0.75);  // left wall
    EXPECT_LE(nearest(1.0, i * 0.0025), dx * 0.75);  // right wall
  }
  EXPECT_LE(nearest(0, 0), dx);
  EXPECT_LE(nearest(1, 0), dx);
  // Per unit length of wall: two layers, one particle per dx each.
  EXPECT_NEAR(static_cast<double>(w.size()), 2.0 * (1.0 + 2 * 0.5) / dx, 12);
}

TEST(TankWalls, ThreeDimensionalWallsCoverEdges) {
  TankConfig t;
  t.interior.lo = {0, 0, 0};
  t.interior.hi = {0.2, 0.1, 0.1};
  t.open[2][1] = true;
  const Real dx = 0.01;
  const auto w = tank_walls<3>(t, dx, 2);
  Real worst = 0;
  for (int i = 0; i <= 20; ++i)
    for (int k = 0; k <= 10; ++k) {
      // Points on the bottom edge and the vertical edges.
      const Vec<3> probes[3] = {Vec<3>{{i * 0.01, 0.0, 0.0}}, Vec<3>{{0.0, 0.0, k * 0.01}},
                                Vec<3>{{0.2, 0.1, k * 0.01}}};
      for (const auto& p : probes) {
        Real best = 1e9;
        for (const auto& x : w) best = std::min(best, norm(x - p));
        worst = std::max(worst, best);
      }
    }
  EXPECT_LE(worst, 0.9 * dx);
}

TEST(Setup, HydrostaticDensityAndMass) {
  const auto c = test::case_from_text(R"(
[case]
name = "hs"
dimension = 2
[tank]
min = [0.0, 0.0]
max = [1.0, 0.5]
[[fluid]]
min = [0.0, 0.0]
max = [0.4, 0.3]
[wet_bed]
depth = 0.05
[particles]
dx = 0.01
)");
  Particles<2> P;
  build_particles<2>(c, P);
  const TaitEos eos(c.physics.rho0, c.physics.c0, c.physics.gamma);
  std::size_t fluid = 0;
  for (std::size_t i = 0; i < P.size(); ++i) {
    if (!P.is_fluid(i)) continue;
    ++fluid;
    const Real surface = P.x[0][i] < 0.4 ? 0.3 : 0.05;
    EXPECT_NEAR(eos.pressure(P.rho[i]), c.physics.rho0 * c.physics.gravity * (surface - P.x[1][i]), 1e-6);
  }
  EXPECT_EQ(fluid, 40u * 30u + 60u * 5u);
  EXPECT_DOUBLE_EQ(P.mass, 1000 * 0.01 * 0.01);
  // Ids are unique.
  std::vector<std::uint32_t> ids(P.id);
  std::sort(ids.begin(), ids.end());
  EXPECT_EQ(std::adjacent_find(ids.begin(), ids.end()), ids.end());
}

TEST(TankWalls, CartesianLayoutMatchesTheFluidLattice) {
  TankConfig t;
  t.interior.lo = {0, 0, 0};
  t.interior.hi = {0.5, 0.3, 0};
  t.open[1][1] = true;
  const Real dx = 0.01;
  const auto w = tank_walls<2>(t, dx, 3, WallLayout::Cartesian);
  for (const auto& x : w) {
    const Real depth = std::max({-x[0], x[0] - 0.5, -x[1]});
    // Depths (k + 1/2) dx and coordinates on the fluid's (i + 1/2) dx lattice.
    EXPECT_NEAR(std::fmod(depth / dx + 1e-9, 1.0), 0.5, 1e-6) << depth;
    EXPECT_NEAR(std::fmod(x[0] / dx + 100.5 + 1e-9, 1.0), 0.0, 1e-6);
  }
  // Floor 50 + 2*3 corner columns wide, 3 deep; side walls 30 high, 3 deep each.
  EXPECT_EQ(w.size(), static_cast<std::size_t>(3 * (50 + 6) + 2 * 3 * 30));
}

TEST(TankWalls, GhostNodesMirrorThroughFacesAndCorners) {
  TankConfig t;
  t.interior.lo = {0, 0, 0};
  t.interior.hi = {1.0, 0.5, 0};
  const Vec<2> floor_p{{0.3, -0.015}}, corner{{-0.005, -0.025}};
  const auto g1 = ghost_offset<2>(t, floor_p), g2 = ghost_offset<2>(t, corner);
  EXPECT_DOUBLE_EQ(g1[0], 0.0);
  EXPECT_DOUBLE_EQ(floor_p[1] + g1[1], 0.015);  // mirrored through z = 0
  EXPECT_DOUBLE_EQ(corner[0] + g2[0], 0.005);   // through the corner point
  EXPECT_DOUBLE_EQ(corner[1] + g2[1], 0.025);
}

// With particles of one mass, a block holds the case's water only when each
// side is a whole number of lattice spacings: then the fluid's mass is
// rho0 x the blocks' volume exactly; every other depth is refused, so no case
// runs with another amount of water than it says.
TEST(Setup, WaterBlocksHoldExactlyTheCasesMassOrAreRefused) {
  const std::string head = R"(
[case]
name = "fill"
dimension = 2
[tank]
min = [0.0, 0.0]
max = [1.0, 0.5]
[[fluid]]
min = [0.0, 0.0]
max = [0.3, DEPTH]
[particles]
dx = 0.01
lattice = "LATTICE"
)";
  for (const std::string lattice : {"cartesian", "staggered"}) {
    // The staggered lattice's cells are a = dx sqrt(2) wide: 0.01 sqrt(2) fits 0.3 m nowhere,
    // so its spacing is chosen to make a = 0.01 m.
    const Real a = 0.01;
    int accepted = 0, refused = 0;
    for (int k = 50; k <= 150; k += 3) {
      const Real depth = 0.001 * k;
      std::string text = head;
      text.replace(text.find("DEPTH"), 5, fmt::format("{}", depth));
      text.replace(text.find("LATTICE"), 7, lattice);
      if (lattice == "staggered")
        text.replace(text.find("dx = 0.01"), 9, fmt::format("dx = {:.17g}", a / std::sqrt(2.0)));
      CaseConfig c;
      try {
        c = test::case_from_text(text);
      } catch (const CaseError& e) {
        ++refused;
        EXPECT_EQ(e.key(), "fluid[0]") << e.what();
        EXPECT_NE(std::string(e.what()).find("particles.fill = \"nearest\""), std::string::npos) << e.what();
        EXPECT_GT(std::abs(depth / a - std::round(depth / a)), 1e-6) << "a whole number of layers is refused";
        continue;
      }
      ++accepted;
      Particles<2> P;
      build_particles<2>(c, P);
      std::size_t fluid = 0;
      Real top = 0;
      for (std::size_t i = 0; i < P.size(); ++i)
        if (P.is_fluid(i)) {
          ++fluid;
          top = std::max(top, P.x[1][i]);
        }
      EXPECT_NEAR(static_cast<double>(fluid) * P.mass, c.physics.rho0 * 0.3 * depth,
                  1e-9 * c.physics.rho0 * 0.3 * depth)
          << lattice << " depth " << depth;
      // The top row lies half a row spacing below the surface: a/2 (Cartesian), a/4 (staggered).
      EXPECT_NEAR(depth - top, lattice == "cartesian" ? a / 2 : a / 4, 1e-9) << lattice << " depth " << depth;
    }
    EXPECT_EQ(accepted, 4) << lattice;  // 0.05 (k = 50), 0.08, 0.11, 0.14
    EXPECT_EQ(refused, 30) << lattice;
  }
}
