// mDBC: wall densities extrapolated from the ghost nodes reproduce a
// hydrostatic (linear) density field at the wall particles.
#include <gtest/gtest.h>

#include "damsph/geometry/setup.hpp"
#include "damsph/kernels/kernels.hpp"
#include "damsph/physics/boundary/mdbc.hpp"
#include "damsph/physics/eos.hpp"
#include "test_util.hpp"

using namespace damsph;

TEST(Mdbc, WallDensityFollowsTheHydrostaticField) {
  const auto c = test::case_from_text(test::still_water_2d_case(), {"boundary.model=mdbc"});
  Particles<2> P;
  build_particles<2>(c, P);
  ASSERT_TRUE(P.has_ghosts());
  const TaitEos eos(c.physics.rho0, c.physics.c0, c.physics.gamma);
  // Forget the wall densities, then rebuild them from the fluid.
  std::vector<double> expected(P.size());
  for (std::size_t i = 0; i < P.size(); ++i) {
    expected[i] = std::max(c.physics.rho0, eos.hydrostatic_density(0.2 - P.x[1][i], c.physics.gravity));
    if (!P.is_fluid(i)) P.rho[i] = 1234;
  }
  const Box dom = particle_domain<2>(c);
  CellList<2> cells(Vec<2>{{dom.lo[0], dom.lo[1]}}, Vec<2>{{dom.hi[0], dom.hi[1]}}, 2 * c.h);
  std::vector<std::uint32_t> perm, cell;
  PositionsView<2> X{P.x[0], P.x[1]};
  cells.build(X, perm, cell, P.kind);
  P.registry.apply_permutation(perm);
  std::vector<double> exp_sorted(P.size());
  for (std::size_t i = 0; i < P.size(); ++i) exp_sorted[i] = expected[perm[i]];
  mdbc_update<2>(P, cells, Wendland<2>(c.h), GhostRule{c.physics.rho0});
  double worst_floor = 0;
  int floor = 0;
  for (std::size_t i = 0; i < P.size(); ++i) {
    if (P.is_fluid(i)) continue;
    // Below the water, away from the free surface corners.
    if (P.x[1][i] < 0 && P.x[0][i] > 0 && P.x[0][i] < 0.5) {
      worst_floor = std::max(worst_floor, std::abs(P.rho[i] - exp_sorted[i]) / (exp_sorted[i] - c.physics.rho0));
      ++floor;
    }
    EXPECT_GE(P.rho[i], c.physics.rho0);
    EXPECT_LT(P.rho[i], eos.hydrostatic_density(0.2 + 3 * c.particles.dx, c.physics.gravity) + 0.5);
  }
  std::printf("floor wall densities: worst error %.3g of the hydrostatic excess over %d particles\n", worst_floor,
              floor);
  EXPECT_GT(floor, 100);
  EXPECT_LT(worst_floor, 0.02);
}

// The water lifted off the floor in steps of dx/200, from full contact to
// dry: the floor's first-layer wall density against the lift. With the
// smooth transition (an option) it passes from the extrapolation to Shepard's value
// without a jump; with the step it jumps where the coverage crosses 0.5. In
// full contact both give the same bits. (Both jump to rho0 where the
// coverage falls below 0.1; that jump is left out.)
TEST(Mdbc, SmoothTransitionHasNoJumpAsTheWaterLeavesTheWall) {
  const auto c = test::case_from_text(test::still_water_2d_case(), {"boundary.model=mdbc"});
  const Real dx = c.particles.dx;
  const Box dom = particle_domain<2>(c);
  const Wendland<2> kernel(c.h);
  const GhostRule smooth{c.physics.rho0, true}, step{c.physics.rho0, false};
  Real prev_smooth = 0, prev_step = 0, prev_cov = 0, jump_smooth = 0, jump_step = 0, min_cov = 1;
  for (int k = 0; k <= 600; ++k) {
    Particles<2> P;
    build_particles<2>(c, P);
    // A density falling 0.2 % a spacing towards the surface (1.04 rho0 at the
    // floor): a steep gradient, as under an impact, where Shepard and the
    // extrapolation differ most.
    for (std::size_t i = 0; i < P.size(); ++i)
      if (P.is_fluid(i)) {
        P.rho[i] = c.physics.rho0 * (1 + 0.002 * (0.2 - P.x[1][i]) / dx);
        P.x[1][i] += k * dx / 200;
      }
    CellList<2> cells(Vec<2>{{dom.lo[0], dom.lo[1]}}, Vec<2>{{dom.hi[0], dom.hi[1] + 0.05}}, 2 * c.h);
    std::vector<std::uint32_t> perm, cell;
    cells.build(PositionsView<2>{P.x[0], P.x[1]}, perm, cell, P.kind);
    P.registry.apply_permutation(perm);
    const PositionsView<2> X{P.x[0], P.x[1]};
    // The floor's first-layer particle nearest the middle, and its ghost's coverage.
    std::size_t b = P.size();
    for (std::size_t i = 0; i < P.size(); ++i)
      if (!P.is_fluid(i) && std::abs(P.x[1][i] + 0.5 * dx) < 1e-9 &&
          (b == P.size() || std::abs(P.x[0][i] - 0.25) < std::abs(P.x[0][b] - 0.25)))
        b = i;
    ASSERT_LT(b, P.size());
    Real cov = 0;
    for (std::size_t f = 0; f < P.size(); ++f)
      if (P.is_fluid(f))
        cov += P.mass / P.rho[f] *
               kernel.W(std::hypot(P.x[0][f] - P.x[0][b] - P.ghost[0][b], P.x[1][f] - P.x[1][b] - P.ghost[1][b]));
    const Real rs = mdbc_density<2>(P, cells, kernel, smooth, X, b);
    const Real rt = mdbc_density<2>(P, cells, kernel, step, X, b);
    if (k == 0) {
      // Full contact: the coverage is above the ramp, the values are the step's.
      for (std::size_t j = 0; j < P.size(); ++j)
        if (!P.is_fluid(j) && P.x[1][j] < 0 && P.x[0][j] > 0 && P.x[0][j] < 0.5)
          EXPECT_EQ(mdbc_density<2>(P, cells, kernel, smooth, X, j), mdbc_density<2>(P, cells, kernel, step, X, j));
    } else if (cov > 0.2 && prev_cov > 0.2) {
      jump_smooth = std::max(jump_smooth, std::abs(rs - prev_smooth));
      jump_step = std::max(jump_step, std::abs(rt - prev_step));
    }
    min_cov = std::min(min_cov, cov);
    prev_smooth = rs, prev_step = rt, prev_cov = cov;
  }
  EXPECT_EQ(min_cov, 0);  // the lift reached a dry wall
  std::printf(
      "largest change of the wall density per dx/200 of lift (coverage above 0.2): smooth %.3g, step %.3g "
      "kg/m^3\n",
      jump_smooth, jump_step);
  EXPECT_GT(jump_step, 1.0);                // the step does jump
  EXPECT_LT(jump_smooth, 0.1 * jump_step);  // the ramp does not
}
