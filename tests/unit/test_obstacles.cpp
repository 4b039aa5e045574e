// Obstacles: signed distances, the particles of each shape (extent, area
// taken out of the fluid, surface layers), rotation, body ids, and the
// case-file errors for bad shapes.
#include <gtest/gtest.h>

#include <set>

#include "damsph/geometry/setup.hpp"
#include "test_util.hpp"

using namespace damsph;

namespace {
std::string tank2d(const std::string& obstacles, double dx = 0.01) {
  return R"([case]
name = "obst"
dimension = 2
[tank]
min = [0.0, 0.0]
max = [1.0, 0.5]
[[fluid]]
min = [0.0, 0.0]
max = [1.0, 0.3]
[particles]
dx = )" + std::to_string(dx) + "\n" + obstacles;
}

struct Counts {
  std::size_t fluid = 0, obstacle = 0;
};
Counts count(const Particles<2>& P, std::uint8_t body) {
  Counts c;
  for (std::size_t i = 0; i < P.size(); ++i) {
    c.fluid += P.is_fluid(i);
    c.obstacle += P.body[i] == body;
  }
  return c;
}
}  // namespace

TEST(Shapes, PolygonDistanceAreaAndSelfIntersection) {
  const std::vector<std::array<Real, 2>> sq{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  EXPECT_NEAR(polygon_distance(sq, 0.5, 0.5), -0.5, 1e-15);
  EXPECT_NEAR(polygon_distance(sq, 2.0, 0.5), 1.0, 1e-15);
  EXPECT_NEAR(polygon_distance(sq, 2.0, 2.0), std::sqrt(2.0), 1e-15);
  EXPECT_NEAR(0.5 * polygon_area2(sq), 1.0, 1e-15);
  EXPECT_FALSE(polygon_self_intersects(sq));
  const std::vector<std::array<Real, 2>> bowtie{{0, 0}, {1, 1}, {1, 0}, {0, 1}};
  EXPECT_TRUE(polygon_self_intersects(bowtie));
}

TEST(Obstacles, AlignedBoxTakesOutExactlyItsCellsAndCarriesItsId) {
  const double dx = 0.01;
  const auto c = test::case_from_text(tank2d(R"([[obstacle]]
name = "block"
shape = "box"
min = [0.4, 0.0]
max = [0.5, 0.1]
)"));
  Particles<2> P;
  build_particles<2>(c, P);
  const auto n = count(P, 2);
  EXPECT_EQ(n.fluid, 100u * 30u - 10u * 10u);  // the block's 10 x 10 cells
  ASSERT_GT(n.obstacle, 0u);
  for (std::size_t i = 0; i < P.size(); ++i) {
    const Vec<2> x = P.pos(i);
    const Real sd = obstacle_distance<2>(c.obstacles[0], x);
    if (P.is_fluid(i)) EXPECT_GE(sd, 0.5 * dx - 1e-12);
    if (P.body[i] == 2) {
      EXPECT_LT(sd, 0);
      EXPECT_GE(sd, -dx - 1e-12);  // two staggered layers: a band dx deep
    }
  }
}

TEST(Obstacles, AreaTakenOutOfTheFluidConvergesForPolygonsAndRotatedBoxes) {
  // A fluid node goes when it lies within dx/2 of the solid, so the cells
  // removed cover the shape's own area A up to lattice aliasing along the
  // surface, an O(dx) error that shrinks with dx.
  const std::string tri = R"([[obstacle]]
name = "tri"
shape = "polygon"
vertices = [[0.3, 0.0], [0.7, 0.0], [0.5, 0.15]]
)";
  const std::string rot = R"([[obstacle]]
name = "rot"
shape = "box"
min = [0.4, 0.1]
max = [0.6, 0.2]
rotation = 45
)";
  for (const auto& [text, area] : {std::pair{tri, 0.5 * 0.4 * 0.15}, std::pair{rot, 0.02}}) {
    double last = 1e9;
    for (double dx : {0.01, 0.005}) {
      const auto c = test::case_from_text(tank2d(text, dx));
      Particles<2> P;
      build_particles<2>(c, P);
      const double removed = (1.0 * 0.3 / (dx * dx) - static_cast<double>(count(P, 2).fluid)) * dx * dx;
      const double err = std::abs(removed / area - 1);
      std::printf("%s dx = %.3f: removed %.5f m^2 of fluid, shape area %.5f m^2 (%.2f %%)\n",
                  c.obstacles[0].name.c_str(), dx, removed, area, 100 * err);
      EXPECT_LT(err, dx < 0.008 ? 0.05 : 0.10);
      EXPECT_LT(err, last);
      last = err;
    }
  }
}

TEST(Obstacles, RotatedBoxIsTheBoxRotated) {
  const double dx = 0.005;
  const auto c = test::case_from_text(tank2d(R"([[obstacle]]
name = "rot"
shape = "box"
min = [0.4, 0.1]
max = [0.6, 0.2]
rotation = 45
)", dx));
  const auto c0 = test::case_from_text(tank2d(R"([[obstacle]]
name = "flat"
shape = "box"
min = [0.4, 0.1]
max = [0.6, 0.2]
)", dx));
  const auto rotated = obstacle_particles<2>(c.obstacles[0], dx, 2, WallLayout::Staggered);
  const auto flat = obstacle_particles<2>(c0.obstacles[0], dx, 2, WallLayout::Staggered);
  // Rotated back by -45 degrees about the centre, every particle lies in the
  // flat box's surface band, and the counts agree.
  const double s = std::sqrt(0.5);
  for (const auto& x : rotated) {
    const double u = x[0] - 0.5, w = x[1] - 0.15;
    const Vec<2> back{{0.5 + s * u + s * w, 0.15 - s * u + s * w}};
    const Real sd = obstacle_distance<2>(c0.obstacles[0], back);
    EXPECT_LT(sd, 1e-12);
    EXPECT_GT(sd, -dx - 1e-9);
  }
  // The staggered pair of lattices samples a band that is not aligned with
  // it more densely (23 % here); the Cartesian layout stays within 7 %.
  EXPECT_NEAR(static_cast<double>(rotated.size()) / static_cast<double>(flat.size()), 1.0, 0.25);
  const auto rc = obstacle_particles<2>(c.obstacles[0], dx, 2, WallLayout::Cartesian);
  const auto fc = obstacle_particles<2>(c0.obstacles[0], dx, 2, WallLayout::Cartesian);
  std::printf("rotated/aligned particle count: staggered %.3f, cartesian %.3f\n",
              static_cast<double>(rotated.size()) / static_cast<double>(flat.size()),
              static_cast<double>(rc.size()) / static_cast<double>(fc.size()));
  EXPECT_NEAR(static_cast<double>(rc.size()) / static_cast<double>(fc.size()), 1.0, 0.10);
}

TEST(Obstacles, CylinderSurfaceParticlesLieAtItsRadius) {
  ObstacleConfig o;
  o.name = "cyl";
  o.shape = ShapeKind::Cylinder;
  o.center = {0.5, 0.3, 0};
  o.radius = 0.06;
  o.lo[2] = 0;
  o.hi[2] = 0.2;
  const double dx = 0.01;
  const auto pts = obstacle_particles<3>(o, dx, 2, WallLayout::Cartesian);
  ASSERT_FALSE(pts.empty());
  double outer_min = 1, outer_max = 0;
  for (const auto& x : pts) {
    const double r = std::hypot(x[0] - 0.5, x[1] - 0.3);
    EXPECT_LT(r, o.radius);
    EXPECT_GT(r, o.radius - 2 * dx - 1e-12);
    if (r > o.radius - dx) outer_min = std::min(outer_min, r), outer_max = std::max(outer_max, r);
  }
  EXPECT_GT(outer_min, o.radius - dx);
  std::printf("outer layer radius %.4f-%.4f m for R = %.3f m\n", outer_min, outer_max, o.radius);
}

TEST(Obstacles, BadShapesAreCaseErrors) {
  auto expect = [](const std::string& text, const std::string& words) {
    try {
      test::case_from_text(text);
      FAIL() << words;
    } catch (const CaseError& e) {
      std::printf("error: %s\n", e.what());
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
      EXPECT_GT(e.line(), 0) << e.what();
    }
  };
  expect(tank2d(R"([[obstacle]]
name = "bow"
shape = "polygon"
vertices = [[0.1, 0.0], [0.3, 0.2], [0.3, 0.0], [0.1, 0.2]]
)"),
         "intersects itself");
  expect(tank2d(R"([[obstacle]]
name = "far"
shape = "box"
min = [0.9, 0.0]
max = [1.2, 0.1]
)"),
         "reaches outside the tank");
  expect(tank2d(R"([[obstacle]]
name = "a"
shape = "box"
min = [0.1, 0.0]
max = [0.3, 0.1]
[[obstacle]]
name = "b"
shape = "box"
min = [0.25, 0.0]
max = [0.4, 0.1]
)"),
         "overlaps obstacle 'a'");
  expect(tank2d(R"([[obstacle]]
name = "c"
shape = "cylinder"
)"),
         "unknown shape");
}

TEST(Obstacles, ArraysExpandIntoNamedCopiesAtTheStudysArrangementAngle) {
  const auto c = test::case_from_text(R"([case]
name = "arr"
dimension = 3
[tank]
min = [0.0, 0.0, 0.0]
max = [1.6, 0.61, 0.75]
[[fluid]]
min = [0.0, 0.0, 0.0]
max = [0.4, 0.61, 0.3]
[[obstacle]]
name = "col"
shape = "box"
min = [0.9, 0.28, 0.0]
max = [0.95, 0.33, 0.75]
array = { count = 3, spacing = 0.1, angle = 45 }
[[obstacle]]
name = "ball"
shape = "sphere"
center = [1.3, 0.3, 0.2]
radius = 0.05
[particles]
dx = 0.02
)");
  ASSERT_EQ(c.obstacles.size(), 4u);
  EXPECT_EQ(c.obstacles[0].name, "col_1");
  EXPECT_EQ(c.obstacles[2].name, "col_3");
  // Centres 0.1 m apart along a line 45 degrees clockwise from the flow (+x).
  auto centre = [&](const ObstacleConfig& o) {
    Vec<3> lo, hi;
    obstacle_bounds<3>(o, lo, hi);
    return (lo + hi) * 0.5;
  };
  const Vec<3> c1 = centre(c.obstacles[0]), c3 = centre(c.obstacles[2]);
  EXPECT_NEAR(c3[0] - c1[0], 0.2 * std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(c3[1] - c1[1], -0.2 * std::sqrt(0.5), 1e-12);
  // A point inside the third copy, and the sphere.
  EXPECT_LT(obstacle_distance<3>(c.obstacles[2], c3), 0);
  EXPECT_NEAR(obstacle_distance<3>(c.obstacles[3], Vec<3>{{1.3, 0.3, 0.3}}), 0.05, 1e-12);
  // The resolved case reads back to the same obstacles.
  const auto again = test::case_from_text(resolved_case_toml(c));
  ASSERT_EQ(again.obstacles.size(), 4u);
  EXPECT_EQ(again.obstacles[2].name, "col_3");
  for (double z : {0.1, 0.5}) {
    const Vec<3> p{{c3[0] + 0.01, c3[1] - 0.02, z}};
    EXPECT_NEAR(obstacle_distance<3>(again.obstacles[2], p), obstacle_distance<3>(c.obstacles[2], p), 1e-12);
  }
  Particles<3> P;
  build_particles<3>(c, P);
  std::set<int> bodies(P.body.begin(), P.body.end());
  EXPECT_EQ(bodies, (std::set<int>{0, 1, 2, 3, 4, 5}));
}

TEST(Obstacles, OverlappingArrayCopiesAreAnError) {
  try {
    test::case_from_text(tank2d(R"([[obstacle]]
name = "sill"
shape = "box"
min = [0.1, 0.0]
max = [0.2, 0.05]
array = { count = 3, spacing = 0.05 }
)"));
    FAIL();
  } catch (const CaseError& e) {
    EXPECT_NE(std::string(e.what()).find("overlaps obstacle 'sill_1'"), std::string::npos) << e.what();
  }
}
