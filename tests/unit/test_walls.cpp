// The wall models (physics/boundary/walls.hpp) at set-up, on the 2D
// still-water tank (floor at z = 0, walls at x = 0 and x = 0.5):
//  - each model registers only its own optional fields, and only dynamic
//    boundary particles integrate continuity;
//  - mDBC: a floor particle's ghost node is its mirror through the floor,
//    g = (0, -2 z), and every ghost node lies in the tank;
//  - repulsive: surface particles keep rho0 (no pressure), their normals are
//    unit vectors into the tank, and the weighted windows of the floor add up
//    to 1 at any point along it.
#include <gtest/gtest.h>

#include <cmath>

#include "damsph/geometry/setup.hpp"
#include "damsph/physics/boundary/walls.hpp"
#include "test_util.hpp"

using namespace damsph;

namespace {

CaseConfig still_water(const std::string& model) {
  return test::case_from_text(test::still_water_2d_case(), {"boundary.model=" + model});
}

TEST(WallSetUp, EachModelRegistersOnlyItsFields) {
  for (const std::string m : {"dynamic", "mdbc", "repulsive"}) {
    const CaseConfig c = still_water(m);
    const WallModel w = WallModel::from_case<2>(c);
    Particles<2> P;
    build_particles<2>(c, P);
    EXPECT_EQ(P.has_ghosts(), m == "mdbc") << m;
    EXPECT_EQ(P.has_wall_normals(), m == "repulsive") << m;
    EXPECT_EQ(w.wall_continuity(), m == "dynamic") << m;
    EXPECT_EQ(w.surface_particles(), m == "repulsive") << m;
  }
}

TEST(WallSetUp, MdbcGhostsMirrorThroughTheWalls) {
  const CaseConfig c = still_water("mdbc");
  Particles<2> P;
  build_particles<2>(c, P);
  const Real dx = c.particles.dx;
  std::size_t floor = 0;
  for (std::size_t i = 0; i < P.size(); ++i) {
    if (P.is_fluid(i)) continue;
    const Real x = P.x[0][i], z = P.x[1][i], gx = P.ghost[0][i], gz = P.ghost[1][i];
    EXPECT_GE(x + gx, -1e-12);
    EXPECT_LE(x + gx, 0.5 + 1e-12);
    EXPECT_GE(z + gz, -1e-12);
    if (z < 0 && x > dx && x < 0.5 - dx) {
      ++floor;
      EXPECT_NEAR(gx, 0, 1e-12);
      EXPECT_NEAR(gz, -2 * z, 1e-12);
    }
  }
  EXPECT_GT(floor, 40u);
}

TEST(WallSetUp, RepulsiveSurfaceWeightsAddUpAlongTheFloor) {
  const CaseConfig c = still_water("repulsive");
  Particles<2> P;
  build_particles<2>(c, P);
  std::size_t walls = 0;
  for (std::size_t i = 0; i < P.size(); ++i) {
    if (P.is_fluid(i)) continue;
    ++walls;
    EXPECT_EQ(P.rho[i], c.physics.rho0);
    const Vec<2> n{P.wall_normal[0][i], P.wall_normal[1][i]};
    EXPECT_NEAR(norm(n), 1, 1e-12);
    // Towards the middle of the tank (0.25, 0.15) from every face.
    EXPECT_GT(n[0] * (0.25 - P.x[0][i]) + n[1] * (0.15 - P.x[1][i]), 0.1) << "normal out of the tank at " << i;
    EXPECT_GT(P.wall_weight[i], 0);
  }
  EXPECT_GT(walls, 50u);
  for (const Real xs : {0.1, 0.2345, 0.4}) {
    Real sum = 0;
    for (std::size_t i = 0; i < P.size(); ++i) {
      if (P.is_fluid(i) || P.wall_normal[1][i] < 0.99) continue;
      const Vec<2> n{P.wall_normal[0][i], P.wall_normal[1][i]};
      const Vec<2> r{xs - P.x[0][i], 0};
      sum += P.wall_weight[i] * RepulsiveWall::window<2>(n, r, P.wall_spacing[i]);
    }
    EXPECT_NEAR(sum, 1, 1e-9) << "at x = " << xs;
  }
}

}  // namespace
