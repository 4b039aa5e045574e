// The pair terms of rates.hpp.
//  - Fourtakas' hydrostatic density difference by its binomial series agrees
//    with rho0 ((1 + k dz)^(1/gamma) - 1) to 1e-12 relative over the whole
//    kernel support, and falls back to that closed form where the series
//    would converge too slowly.
//  - Newton's third law at one evaluation: the wall reactions of
//    boundary_forces() and the fluid's rates come from the same pair
//    evaluation, so sum_fluid m (a + g e_z) + sum_walls F = 0 to round-off
//    (pair terms without kernel correction are antisymmetric), for each wall
//    model, in 2D and 3D; also with the Riemann dissipation.
//  - The Riemann dissipation acts on approaching pairs only, is equal and
//    opposite on the two particles of a pair, dissipates (dv_a . v_ab < 0),
//    grows as eta dU^2 for slow approach and as cbar dU (an acoustic
//    impedance) once eta dU exceeds cbar.
//  - A free-slip mDBC wall: flow along the wall feels no viscous term, an
//    approach along the normal feels the mirrored one (twice the no-slip
//    term of a head-on pair), and the pressure part is the no-slip one; the
//    third law holds with free slip as well.
//  - Monaghan's tensile correction: the third law holds with it; a pair of
//    fluid particles brought to 0.7 dx under tension attracts without it
//    (the tensile instability) and repels with it; a regular lattice under
//    the same tension feels no more than without it.
#include <gtest/gtest.h>

#include <cmath>

#include "damsph/physics/density_diffusion.hpp"
#include "damsph/physics/viscosity.hpp"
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

TEST(ThirdLawFreeSlip, WallReactionsBalanceTheFluidRates2D) {
  expect_third_law<2>(test::case_from_text(test::still_water_2d_case(),
                                           {"boundary.model=mdbc", "boundary.slip=free_slip", "physics.xsph=0.5"}));
}

TEST(ThirdLawRiemann, WallReactionsBalanceTheFluidRates2D) {
  expect_third_law<2>(
      test::case_from_text(test::still_water_2d_case(), {"boundary.model=mdbc", "physics.viscosity.model=riemann"}));
}

TEST(ThirdLawTensile, WallReactionsBalanceTheFluidRates2D) {
  // epsilon_positive too, so that every fluid pair of the settling tank carries the term.
  expect_third_law<2>(test::case_from_text(test::still_water_2d_case(),
                                           {"boundary.model=mdbc", "physics.tensile_correction.model=monaghan",
                                            "physics.tensile_correction.epsilon_positive=0.01"}));
}

// Still water under a uniform tension (rho = 0.998 rho0, at rest, no
// gravity), one interior particle moved `shift` dx towards its neighbour in
// +x. Returns the rate at which the two close in, (a_a - a_b) . e_x (> 0:
// they attract), and the largest |acc| of the fluid otherwise (sanity of
// the regular lattice).
struct TensionPair {
  Real closing = 0;
  Real lattice_acc = 0;
};

TensionPair tension_pair(bool tensile, Real shift) {
  std::vector<std::string> sets = {"physics.gravity=0", "physics.c0=20", "physics.xsph=0", "physics.viscosity.alpha=0"};
  if (tensile) sets.push_back("physics.tensile_correction.model=monaghan");
  Simulation<2> sim(test::case_from_text(test::still_water_2d_case(), sets));
  auto& P = sim.particles();
  const Real dx = 0.01;
  std::size_t a = P.size(), b = P.size();
  for (std::size_t i = 0; i < P.size(); ++i) {
    if (!P.is_fluid(i)) continue;
    P.rho[i] = 0.998 * 1000;
    for (int d = 0; d < 2; ++d) P.v[d][i] = 0;
    if (std::abs(P.x[0][i] - 0.255) < 0.1 * dx && std::abs(P.x[1][i] - 0.105) < 0.1 * dx) a = i;
    if (std::abs(P.x[0][i] - 0.265) < 0.1 * dx && std::abs(P.x[1][i] - 0.105) < 0.1 * dx) b = i;
  }
  EXPECT_LT(a, P.size());
  EXPECT_LT(b, P.size());
  const std::uint32_t ida = P.id[a], idb = P.id[b];
  P.x[0][a] += shift * dx;
  sim.evaluate_rates();
  TensionPair r;
  Real aa = 0, ab = 0;
  for (std::size_t i = 0; i < P.size(); ++i) {
    if (P.id[i] == ida) aa = P.acc[0][i];
    if (P.id[i] == idb) ab = P.acc[0][i];
    // Away from the pair, the walls and the free surface: the regular lattice.
    const bool inside = P.x[0][i] > 0.05 && P.x[0][i] < 0.2 && P.x[1][i] > 0.05 && P.x[1][i] < 0.15;
    if (P.is_fluid(i) && inside) r.lattice_acc = std::max(r.lattice_acc, std::hypot(P.acc[0][i], P.acc[1][i]));
  }
  r.closing = aa - ab;  // a on the left
  return r;
}

TEST(TensileCorrection, KeepsAClosePairUnderTensionApart) {
  const TensionPair plain = tension_pair(false, 0.3);
  const TensionPair corrected = tension_pair(true, 0.3);
  // Without the correction the pair at 0.7 dx pulls itself closer: the
  // tensile instability, at the order of |P| / (rho dx) (0.998 rho0, c0 20:
  // P = -399 Pa, 40 m/s^2).
  EXPECT_GT(plain.closing, 10);
  // With it the two are pushed apart.
  EXPECT_LT(corrected.closing, -10);
  // The regular lattice stays in balance either way (round-off of the sums).
  EXPECT_LT(plain.lattice_acc, 1e-6);
  EXPECT_LT(corrected.lattice_acc, 1e-6);
}

// A pair (a, b) 2D, b at distance r along +x of a, a moving at u towards b
// (u > 0) and b at rest: dU = u.
PairContext<2> approaching_pair(Real u, Real c) {
  PairContext<2> p{};
  const Real r = 0.01;
  p.a = 0;
  p.b = 1;
  p.dx = {-r, 0};  // x_a - x_b
  p.r2 = r * r;
  p.vab = {u, 0};
  p.vdotr = -u * r;
  p.grad = {0.7 * r, 0};  // grad_a W along dx with a negative factor: -0.7 dx
  p.rho_a = 1010;
  p.rho_b = 990;
  p.inv_rho_b = 1 / p.rho_b;
  p.c_a = p.c_b = c;
  p.mass_b = 0.1;
  return p;
}

// The pair as b sees it: dx, v_ab and grad_b W change sign, the densities swap.
PairContext<2> swapped(const PairContext<2>& p) {
  PairContext<2> q = p;
  q.dx = p.dx * Real(-1);
  q.vab = p.vab * Real(-1);
  q.grad = p.grad * Real(-1);
  q.rho_a = p.rho_b;
  q.rho_b = p.rho_a;
  q.inv_rho_b = 1 / q.rho_b;
  return q;
}

TEST(RiemannDissipation, ActsOnApproachingPairsOnly) {
  const RiemannDissipation r(3, 0, 0.013);
  Vec<2> acc{};
  PairContext<2> away = approaching_pair(-0.5, 20);
  r.accumulate(away, acc);
  EXPECT_EQ(acc[0], 0);
  PairContext<2> same = approaching_pair(0, 20);
  r.accumulate(same, acc);
  EXPECT_EQ(acc[0], 0);
  PairContext<2> toward = approaching_pair(0.5, 20);
  r.accumulate(toward, acc);
  EXPECT_LT(acc[0], 0);                // slows a down
  EXPECT_LT(dot(acc, toward.vab), 0);  // dissipates
}

TEST(RiemannDissipation, EqualAndOppositeForEqualMasses) {
  const RiemannDissipation r(3, 0, 0.013);
  for (const Real u : {0.1, 2.0, 40.0}) {
    const PairContext<2> p = approaching_pair(u, 20);
    Vec<2> fa{}, fb{};
    r.accumulate(p, fa);
    r.accumulate(swapped(p), fb);
    EXPECT_NEAR(fa[0] + fb[0], 0, 1e-14 * std::abs(fa[0])) << "u " << u;
    EXPECT_EQ(fa[1] + fb[1], 0);
  }
}

TEST(RiemannDissipation, QuadraticWhenSlowThenAcousticImpedance) {
  const Real eta = 3, c = 20;
  const RiemannDissipation r(eta, 0, 0.013);
  auto magnitude = [&](Real u) {
    Vec<2> acc{};
    r.accumulate(approaching_pair(u, c), acc);
    return -acc[0];
  };
  const PairContext<2> p = approaching_pair(1, c);
  // |dv_a/dt| = m_b beta dU rhobar / (rho_a rho_b) |grad|
  const Real scale = p.mass_b * 0.5 * (1 / p.rho_a + 1 / p.rho_b) * p.grad[0];
  for (const Real u : {0.01, 0.1, 1.0}) EXPECT_NEAR(magnitude(u), scale * eta * u * u, 1e-12 * scale * eta * u * u);
  // Past eta dU = c the limiter holds beta at c: linear in dU.
  for (const Real u : {10.0, 40.0}) EXPECT_NEAR(magnitude(u), scale * c * u, 1e-12 * scale * c * u);
  EXPECT_NEAR(magnitude(40.0) / magnitude(10.0), 4, 1e-12);
}

// A fluid particle 0 at height r above wall particle 1 of a floor (ghost
// offset +z: the normal into the fluid), moving with velocity v.
PairContext<2> floor_pair(const Particles<2>& P, const Vec<2>& v, Real h) {
  PairContext<2> p{};
  const Real r = P.x[1][0] - P.x[1][1];
  p.a = 0;
  p.b = 1;
  p.dx = {0, r};
  p.r2 = r * r;
  p.vab = v;
  p.vdotr = dot(v, p.dx);
  p.grad = {0, -0.7 * r};
  p.rho_a = 1010;
  p.rho_b = 1000;
  p.inv_rho_b = 1 / p.rho_b;
  p.inv_rho_sum = 1 / (p.rho_a + p.rho_b);
  p.inv_r2_eta2 = 1 / (p.r2 + 0.01 * h * h);
  p.mu = h * p.vdotr * p.inv_r2_eta2;
  p.c_a = p.c_b = 20;
  p.mass_b = 0.1;
  return p;
}

TEST(FreeSlipWall, ViscosityActsOnTheApproachAlongTheNormalOnly) {
  const Real h = 0.013, r = 0.008;
  Particles<2> P;
  P.enable_ghosts();
  P.resize(2);
  P.x[1][0] = r;
  P.ghost[1][1] = 0.004;  // wall particle 1's ghost lies above it
  const ArtificialViscosity artificial(0.1, h);
  const LaminarViscosity laminar(1e-3, h);
  const Real pa = 2e-3, pb = 1e-3;
  auto wall = [&](const auto& visc, const Vec<2>& v, bool free_slip) {
    return momentum_wall_pair(floor_pair(P, v, h), pa, pb, visc, P, free_slip, h);
  };
  const Vec<2> still = wall(artificial, Vec<2>{0, 0}, false);
  // Gliding along the floor and drifting down onto it: the no-slip wall
  // drags both components (the artificial viscosity, along the pair line,
  // pushes back on the approach; the laminar one on all of v), the
  // free-slip wall only the approach. Gliding alone: nothing beyond the
  // pressure part.
  const Vec<2> glide{1.5, 0}, glide_down{1.5, -0.2}, down{0, -0.2};
  for (int d = 0; d < 2; ++d) {
    EXPECT_EQ(wall(artificial, glide, true)[d], still[d]);
    EXPECT_EQ(wall(laminar, glide, true)[d], still[d]);
  }
  EXPECT_LT(wall(laminar, glide, false)[0], 0);  // no-slip: dragged back
  EXPECT_EQ(wall(laminar, glide_down, true)[0], 0);
  EXPECT_LT(wall(laminar, glide_down, false)[0], 0);
  // Head on, the mirrored wall approaches at twice the fluid's speed: the
  // free-slip viscous term is the no-slip one for twice the speed.
  for (int d = 0; d < 2; ++d) {
    const Real no_slip_twice = wall(artificial, down * Real(2), false)[d] - still[d];
    EXPECT_NEAR(wall(artificial, down, true)[d] - still[d], no_slip_twice, 1e-12 * std::abs(no_slip_twice) + 1e-300);
    const Real lam_twice = wall(laminar, down * Real(2), false)[d] - still[d];
    EXPECT_NEAR(wall(laminar, down, true)[d] - still[d], lam_twice, 1e-12 * std::abs(lam_twice) + 1e-300);
  }
  EXPECT_GT(wall(artificial, down, true)[1], still[1]);  // pushes the approaching particle back up
  // The slip treatment needs the wall's normal: without ghosts (dynamic
  // walls) the pair keeps the no-slip form.
  Particles<2> Q;
  Q.resize(2);
  Q.x[1][0] = r;
  const Vec<2> q = momentum_wall_pair(floor_pair(Q, glide, h), pa, pb, laminar, Q, true, h);
  EXPECT_EQ(q[0], wall(laminar, glide, false)[0]);
}

}  // namespace
