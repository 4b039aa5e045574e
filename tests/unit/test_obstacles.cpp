// Obstacles: signed distances, the particles of each shape (extent, area
// taken out of the fluid, surface layers), rotation, body ids, and the
// case-file errors for bad shapes.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <set>

#include "damsph/geometry/setup.hpp"
#include "damsph/solver/simulation.hpp"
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
dx = )" + std::to_string(dx) +
         "\n" + obstacles;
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
    if (P.is_fluid(i)) {
      EXPECT_GE(sd, 0.5 * dx - 1e-12);
    }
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
)",
                                             dx));
  const auto c0 = test::case_from_text(tank2d(R"([[obstacle]]
name = "flat"
shape = "box"
min = [0.4, 0.1]
max = [0.6, 0.2]
)",
                                              dx));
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
fill = "nearest"  # the tank's 0.61 m width is 30.5 spacings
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

namespace {
// A 3D tank 0.4 m on each side, full of water, with one obstacle.
std::string full_tank3d(const std::string& obstacle, double dx) {
  return R"([case]
name = "full3d"
dimension = 3
[tank]
min = [0.0, 0.0, 0.0]
max = [0.4, 0.4, 0.4]
[[fluid]]
min = [0.0, 0.0, 0.0]
max = [0.4, 0.4, 0.4]
[particles]
dx = )" + std::to_string(dx) +
         "\n" + obstacle;
}
std::size_t fluid_count3(const CaseConfig& c) {
  Particles<3> P;
  build_particles<3>(c, P);
  std::size_t n = 0;
  for (std::size_t i = 0; i < P.size(); ++i) n += P.is_fluid(i);
  return n;
}
}  // namespace

TEST(Obstacles, CylinderOnAnyAxisHasItsSurfaceAtItsRadiusAndTakesOutItsVolume) {
  const double R = 0.05, L = 0.2;
  const double V = pi * R * R * L, A = 2 * pi * R * L + 2 * pi * R * R;
  for (const std::array<double, 3> axis : {std::array<double, 3>{0, 1, 0}, {1, 0, 0}, {1, 1, 1}, {0.3, -0.2, 1}}) {
    SCOPED_TRACE(fmt::format("axis [{}, {}, {}]", axis[0], axis[1], axis[2]));
    const std::string text = fmt::format(R"([[obstacle]]
name = "cyl"
shape = "cylinder"
center = [0.2, 0.2, 0.2]
axis = [{}, {}, {}]
length = {}
radius = {}
)",
                                         axis[0], axis[1], axis[2], L, R);
    // Surface layer: on the mantle, every particle lies within the band
    // below the radius, and in every sector of angle and axial slice the
    // outermost one lies within dx/2 of the radius (no bald patches).
    {
      const double dx = 0.01;
      const auto c = test::case_from_text(full_tank3d(text, dx));
      const auto& o = c.obstacles[0];
      Vec<3> a{{axis[0], axis[1], axis[2]}};
      a = a * (1 / norm(a));
      Vec<3> e1 = std::abs(a[0]) < 0.9 ? Vec<3>{{1, 0, 0}} : Vec<3>{{0, 1, 0}};
      e1 = e1 - a * dot(e1, a);
      e1 = e1 * (1 / norm(e1));
      const Vec<3> e2{{a[1] * e1[2] - a[2] * e1[1], a[2] * e1[0] - a[0] * e1[2], a[0] * e1[1] - a[1] * e1[0]}};
      for (const auto layout : {WallLayout::Staggered, WallLayout::Cartesian}) {
        const double band = layout == WallLayout::Staggered ? dx : 2 * dx;
        const auto pts = obstacle_particles<3>(o, dx, 2, layout);
        constexpr int sectors = 12, slices = 4;
        std::array<double, sectors * slices> outer{};
        std::size_t mantle = 0;
        for (const auto& x : pts) {
          const Vec<3> r = x - Vec<3>{{0.2, 0.2, 0.2}};
          const double t = dot(r, a), u = dot(r, e1), w = dot(r, e2), rho = std::hypot(u, w);
          EXPECT_LE(std::abs(t), L / 2 + 1e-12);
          EXPECT_LT(rho, R + 1e-12);
          if (std::abs(t) > L / 2 - band - 1e-9) continue;  // in a cap
          ++mantle;
          EXPECT_GT(rho, R - band - 1e-12);
          const int s = std::min(sectors - 1, static_cast<int>((std::atan2(w, u) + pi) / (2 * pi) * sectors));
          const int k = std::min(slices - 1, static_cast<int>((t + L / 2 - band) / (L - 2 * band) * slices));
          outer[static_cast<std::size_t>(s * slices + k)] =
              std::max(outer[static_cast<std::size_t>(s * slices + k)], rho);
        }
        const double lowest = *std::min_element(outer.begin(), outer.end());
        std::printf(
            "axis [%g, %g, %g] %s: %zu mantle particles, outermost per patch at r >= %.4f m (R = %.3f, dx = %.2f)\n",
            axis[0], axis[1], axis[2], name_of(layout), mantle, lowest, R, dx);
        EXPECT_GE(lowest, R - 0.5 * dx);
      }
    }
    // Volume: a fluid node goes when it lies within dx/2 of the solid, so
    // the removed volume exceeds pi r^2 L by a surface layer of about A dx/2
    // (less where the surface lies on lattice faces), an O(dx) error.
    double last = 1e9;
    const bool oblique = axis[0] != 0 && axis[1] != 0;
    for (double dx : {0.02, 0.01, 0.005}) {
      if (dx < 0.008 && !oblique) continue;  // one finer spacing, for the generic axis
      const auto c = test::case_from_text(full_tank3d(text, dx));
      const auto empty = test::case_from_text(full_tank3d("", dx));
      const double removed = static_cast<double>(fluid_count3(empty) - fluid_count3(c)) * dx * dx * dx;
      const double err = removed / V - 1;
      std::printf(
          "axis [%g, %g, %g], dx = %.2f: removed %.6f m^3, pi r^2 L = %.6f m^3 (%+.1f %%; A dx/2 / V = %.1f %%)\n",
          axis[0], axis[1], axis[2], dx, removed, V, 100 * err, 100 * A * dx / 2 / V);
      EXPECT_GT(err, 0);
      EXPECT_LT(err, A * dx / V);
      EXPECT_LT(err, last);
      last = err;
    }
  }
}

TEST(Obstacles, CylinderKeysAreCheckedAndReadBack) {
  const std::string tank = R"([case]
name = "cyl"
dimension = 3
[tank]
min = [0.0, 0.0, 0.0]
max = [1.0, 0.6, 0.5]
[[fluid]]
min = [0.0, 0.0, 0.0]
max = [0.3, 0.6, 0.3]
[particles]
dx = 0.02
)";
  // base + length along the axis = the same cylinder as its middle point.
  const auto a = test::case_from_text(tank + R"([[obstacle]]
name = "pipe"
shape = "cylinder"
base = [0.5, 0.1, 0.2]
axis = [0.0, 2.0, 0.0]
length = 0.4
radius = 0.05
rotation = 20
)");
  const auto b = test::case_from_text(resolved_case_toml(a));
  const auto& o = b.obstacles[0];
  EXPECT_NEAR(o.center[1], 0.3, 1e-12);
  EXPECT_NEAR(o.axis[1], 1.0, 1e-15);
  for (int i = 0; i < 40; ++i) {
    const Vec<3> p{{0.4 + 0.2 * std::fmod(i * 0.618, 1.0), 0.05 + 0.5 * std::fmod(i * 0.755, 1.0),
                    0.1 + 0.2 * std::fmod(i * 0.57, 1.0)}};
    EXPECT_NEAR(obstacle_distance<3>(o, p), obstacle_distance<3>(a.obstacles[0], p), 1e-12);
  }
  // Rotated by 20 degrees about the vertical through its centre: the axis
  // end at y = 0.5 moves to x = 0.5 - 0.2 sin 20.
  const double s20 = std::sin(20 * pi / 180), c20 = std::cos(20 * pi / 180);
  EXPECT_NEAR(obstacle_distance<3>(o, Vec<3>{{0.5 - 0.25 * s20, 0.3 + 0.25 * c20, 0.2}}), 0.05, 1e-12);
  // The study's vertical cylinder keeps its form.
  const auto v = test::case_from_text(
      tank + "[[obstacle]]\nname = \"col\"\nshape = \"cylinder\"\ncenter = [0.5, 0.3]\nradius = 0.06\n");
  EXPECT_EQ(v.obstacles[0].length, 0.0);
  EXPECT_NE(resolved_case_toml(v).find("center = [0.5, 0.3]  # m"), std::string::npos);
  auto expect = [&](const std::string& obstacle, const std::string& key, const std::string& words) {
    try {
      test::case_from_text(tank + "[[obstacle]]\nname = \"c\"\nshape = \"cylinder\"\nradius = 0.05\n" + obstacle);
      ADD_FAILURE() << words;
    } catch (const CaseError& e) {
      std::printf("error: %s\n", e.what());
      EXPECT_EQ(e.key(), "obstacle[0]." + key);
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  };
  expect("center = [0.5, 0.3]\naxis = [1.0, 0.0, 0.0]\n", "axis", "is vertical");
  expect("center = [0.5, 0.3, 0.2]\nbase = [0.5, 0.3, 0.1]\nlength = 0.1\n", "center", "not both");
  expect("center = [0.5, 0.3, 0.2]\naxis = [0.0, 0.0, 0.0]\nlength = 0.1\n", "axis", "zero vector");
  expect("center = [0.5, 0.3, 0.2]\n", "length", "required");
}

TEST(Obstacles, RotatingPlateMovesWithOmegaCrossR) {
  // 2D: a plate turning about its left end at 90 degrees/s while its pivot
  // moves at (0.1, 0.05) m/s. Checked in the running simulation, where the
  // particles sit at the pose of the mid-step time.
  const auto c = test::case_from_text(tank2d(R"([[obstacle]]
name = "plate"
shape = "box"
min = [0.5, 0.35]
max = [0.7, 0.37]
pivot = [0.5, 0.36]
motion = [[0.0, 0.0, 0.0, 0.0], [1.0, 0.1, 0.05, 90.0]]
[time]
end = 0.1
)"));
  ASSERT_TRUE(c.obstacles[0].motion_rotates);
  Simulation<2> sim(c);
  const auto& P = sim.particles();
  const double w = 0.5 * pi;
  for (int step = 0; step < 3; ++step) {
    const auto info = sim.step();
    const double t = sim.time() - 0.5 * info.dt, th = w * t;
    const Vec<2> p{{0.5 + 0.1 * t, 0.36 + 0.05 * t}};
    std::size_t n = 0;
    double worst_v = 0, worst_x = 0;
    for (std::size_t i = 0; i < P.size(); ++i) {
      if (P.body[i] != 2) continue;
      ++n;
      const Vec<2> r = P.pos(i) - p;
      const Vec<2> v_expected{{0.1 - w * r[1], 0.05 + w * r[0]}};
      worst_v = std::max(worst_v, norm(P.vel(i) - v_expected));
      // Turned back by -th about the moved pivot, it lies in the plate's band.
      const Vec<2> back{
          {0.5 + std::cos(th) * r[0] + std::sin(th) * r[1], 0.36 - std::sin(th) * r[0] + std::cos(th) * r[1]}};
      const Real sd = obstacle_distance<2>(c.obstacles[0], back);
      EXPECT_LT(sd, 1e-12);
      EXPECT_GT(sd, -0.01 - 1e-9);
      const Vec<2> ref{{P.x_ref[0][i] - 0.5, P.x_ref[1][i] - 0.36}};
      const Vec<2> rotated{
          {std::cos(th) * ref[0] - std::sin(th) * ref[1], std::sin(th) * ref[0] + std::cos(th) * ref[1]}};
      worst_x = std::max(worst_x, norm(r - rotated));
    }
    EXPECT_GT(n, 20u);
    EXPECT_LT(worst_v, 1e-12);
    EXPECT_LT(worst_x, 1e-12);
    if (step == 2)
      std::printf("plate at t = %.4f s, angle %.3f degrees: %zu particles, |v - (V + w x r)| <= %.1e m/s\n", t,
                  th * 180 / pi, n, worst_v);
  }
}

TEST(Obstacles, RotatingPlateIn3DTurnsAboutItsMotionAxis) {
  const auto c = test::case_from_text(R"([case]
name = "flap"
dimension = 3
[tank]
min = [0.0, 0.0, 0.0]
max = [1.0, 0.6, 0.5]
[[fluid]]
min = [0.0, 0.0, 0.0]
max = [0.3, 0.6, 0.3]
[[obstacle]]
name = "flap"
shape = "box"
min = [0.6, 0.1, 0.0]
max = [0.62, 0.5, 0.3]
pivot = [0.61, 0.3, 0.0]
rotation = 10
motion = [[0.0, 0.0, 0.0, 0.0, 0.0], [0.5, 0.0, 0.0, 0.0, 30.0], [1.0, 0.0, 0.0, 0.0, 30.0]]
motion_axis = [0.0, 1.0, 0.0]
[particles]
dx = 0.02
)");
  const auto again = test::case_from_text(resolved_case_toml(c));
  const auto& o = again.obstacles[0];
  ASSERT_TRUE(o.motion_rotates);
  Particles<3> P;
  build_particles<3>(c, P);
  const Vec<3> p{{0.61, 0.3, 0.0}};
  const double w = 30 * pi / 180 / 0.5;  // rad/s while turning
  for (double t : {0.25, 0.75}) {
    const auto pose = obstacle_pose<3>(o, t);
    const double th = std::min(t, 0.5) * w, om = t < 0.5 ? w : 0;
    std::size_t n = 0;
    for (std::size_t i = 0; i < P.size(); ++i) {
      if (P.body[i] != 2) continue;
      ++n;
      Vec<3> x, v;
      pose.place(P.pos(i), x, v);
      // About +y (right-handed): z turns towards x.
      const Vec<3> r0 = P.pos(i) - p;
      const Vec<3> r{
          {std::cos(th) * r0[0] + std::sin(th) * r0[2], r0[1], -std::sin(th) * r0[0] + std::cos(th) * r0[2]}};
      EXPECT_LT(norm(x - p - r), 1e-12);
      const Vec<3> v_expected{{om * r[2], 0, -om * r[0]}};
      EXPECT_LT(norm(v - v_expected), 1e-12);
    }
    EXPECT_GT(n, 100u);
  }
}

TEST(Obstacles, MotionTableErrors) {
  auto expect = [](const std::string& text, const std::string& key, const std::string& words) {
    try {
      test::case_from_text(text);
      ADD_FAILURE() << words;
    } catch (const CaseError& e) {
      std::printf("error: %s\n", e.what());
      EXPECT_EQ(e.key(), key);
      EXPECT_GT(e.line(), 0);
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  };
  const std::string plate = "[[obstacle]]\nname = \"p\"\nshape = \"box\"\nmin = [0.5, 0.35]\nmax = [0.7, 0.37]\n";
  expect(tank2d(plate + "motion = [[0.0, 0.0, 0.0, 0.0], [1.0, 0.0, 0.0]]\n"), "obstacle[0].motion", "in every row");
  expect(tank2d(plate + "motion = [[0.0, 0.0, 0.0, 0.0], [1.0, 0.0, 0.0, 9.0]]\nmotion_axis = [0.0, 1.0, 0.0]\n"),
         "obstacle[0].motion_axis", "for 3D cases");
  expect(tank2d(plate + "motion = [[0.0, 0.0, 0.0, 0.0], [1.0, 0.0, 0.0, 9.0]]\n[boundary]\nmodel = \"mdbc\"\n"),
         "boundary.model", "obstacle 'p' rotates");
}
