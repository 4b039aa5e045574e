// The pair terms of rates.hpp.
//  - Fourtakas' hydrostatic density difference by its binomial series agrees
//    with rho0 ((1 + k dz)^(1/gamma) - 1) to 1e-12 relative over the whole
//    kernel support, and falls back to that closed form where the series
//    would converge too slowly.
//  - Newton's third law at one evaluation: the wall reactions of
//    boundary_forces() and the fluid's rates come from the same pair
//    evaluation, so sum_fluid m (a + g e_z) + sum_walls F = 0 to round-off
//    (pair terms without kernel correction are antisymmetric), for each wall
//    model, in 2D and 3D.
#include <gtest/gtest.h>

#include <cmath>

#include "damsph/physics/density_diffusion.hpp"
#include "damsph/solver/simulation.hpp"
#include "test_util.hpp"

using namespace damsph;

namespace {

TEST(FourtakasSeries, MatchesClosedFormOverTheSupport) {
  const Real rho0 = 1000, g = 9.81, gamma = 7;
  // (c0, h): the peer dam breaks in 2D and 3D, and a coarse case with a low c0.
  for (const auto& [c0, h] : {std::pair{88.3672, 0.0141}, std::pair{33.6755, 0.0147}, std::pair{20.0, 0.02}}) {
    const Real B = c0 * c0 * rho0 / gamma;
    const Fourtakas f(0.1, h, c0, rho0, g, B, gamma);
    EXPECT_GT(f.series_terms(), 2);
    const Real k = rho0 * g / B;
    for (int i = -100; i <= 100; ++i) {
      const Real dz = 2 * h * i / 100.0;
      const Real exact = rho0 * std::expm1(std::log1p(k * dz) / gamma);
      const Real s = f.hydrostatic_difference(dz);
      if (i == 0) {
        EXPECT_EQ(s, 0);
        continue;
      }
      EXPECT_NEAR(s, exact, 1e-12 * std::abs(exact)) << "c0 " << c0 << " dz " << dz;
      // rho^H_b - rho^H_a: b below a (dz = z_a - z_b > 0) is denser.
      EXPECT_GT(s * dz, 0);
    }
  }
}

TEST(FourtakasSeries, SlowSeriesKeepsTheClosedForm) {
  const Real rho0 = 1000, g = 9.81, gamma = 7, c0 = 1.0, h = 0.1;  // k 2h = 1.4
  const Real B = c0 * c0 * rho0 / gamma;
  const Fourtakas f(0.1, h, c0, rho0, g, B, gamma);
  EXPECT_EQ(f.series_terms(), 0);
  const Real dz = 0.05;
  EXPECT_EQ(f.hydrostatic_difference(dz), rho0 * (std::pow(1 + rho0 * g / B * dz, 1 / gamma) - 1));
}

template <int Dim>
void expect_third_law(const CaseConfig& c) {
  Simulation<Dim> sim(c);
  for (int s = 0; s < 30; ++s) sim.step();  // moving water, so viscosity acts too
  sim.evaluate_rates();
  const auto& P = sim.particles();
  Vec<Dim> fluid{}, scale{};
  for (std::size_t i = 0; i < P.size(); ++i) {
    if (!P.is_fluid(i)) continue;
    for (int d = 0; d < Dim; ++d) {
      const Real a = P.acc[d][i] + (d == Dim - 1 ? c.physics.gravity : 0);
      fluid[d] += P.mass * a;
      scale[d] += std::abs(P.mass * a);
    }
  }
  const auto f = sim.boundary_forces();
  Vec<Dim> walls{};
  for (std::size_t i = 0; i < P.size(); ++i)
    if (!P.is_fluid(i)) walls += f[i];
  for (int d = 0; d < Dim; ++d) {
    ASSERT_GT(scale[d], 0);
    EXPECT_NEAR(fluid[d] + walls[d], 0, 1e-10 * scale[d]) << "axis " << d;
  }
  // The walls push the settling water up with a good part of its weight.
  EXPECT_GT(-walls[Dim - 1], 0.25 * c.physics.gravity * P.mass * static_cast<Real>(sim.fluid_count()));
}

class ThirdLaw : public ::testing::TestWithParam<std::string> {};

TEST_P(ThirdLaw, WallReactionsBalanceTheFluidRates2D) {
  expect_third_law<2>(
      test::case_from_text(test::still_water_2d_case(), {"boundary.model=" + GetParam(), "physics.xsph=0.5"}));
}

TEST_P(ThirdLaw, WallReactionsBalanceTheFluidRates3D) {
  expect_third_law<3>(test::case_from_text(R"(
[case]
name = "still3d"
dimension = 3
[tank]
min = [0.0, 0.0, 0.0]
max = [0.2, 0.1, 0.15]
[[fluid]]
min = [0.0, 0.0, 0.0]
max = [0.1, 0.1, 0.1]
[particles]
dx = 0.01
[time]
end = 1.0
)",
                                           {"boundary.model=" + GetParam()}));
}

INSTANTIATE_TEST_SUITE_P(WallModels, ThirdLaw, ::testing::Values("dynamic", "mdbc", "repulsive"));

}  // namespace
