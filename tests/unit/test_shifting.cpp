// Particle shifting: no shift inside an unperturbed lattice (walls seen in
// the sum, the free surface not pushed out), a perturbed lattice gets more
// regular, and the shift is the same for any thread count.
#include <gtest/gtest.h>
#include <omp.h>

#include <random>

#include "damsph/kernels/kernels.hpp"
#include "damsph/physics/shifting.hpp"

using namespace damsph;

namespace {
constexpr double kDx = 0.01, kH = 1.3 * kDx;

// A block of water nx x nz particles in a tank of `layers` wall rows below
// and on both sides, free on top; `jitter` (fraction of dx) perturbs the
// fluid uniformly at random.
struct Tank {
  Particles<2> P;
  CellList<2> cells{Vec<2>{{-0.1, -0.1}}, Vec<2>{{0.5, 0.4}}, 2 * kH};
  Wendland<2> kernel{kH};
  int nx, nz;

  Tank(int nx_, int nz_, double jitter, unsigned seed = 1) : nx(nx_), nz(nz_) {
    const int layers = 3;
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-jitter * kDx, jitter * kDx);
    std::vector<std::array<double, 3>> pts;  // x, z, kind
    for (int j = -layers; j < nz + 2; ++j)
      for (int i = -layers; i < nx + layers; ++i) {
        const bool wall = j < 0 || i < 0 || i >= nx;
        if (!wall && j >= nz) continue;
        if (wall && j >= nz + 2) continue;
        double x = (i + 0.5) * kDx, z = (j + 0.5) * kDx;
        if (!wall) {
          x += u(rng);
          z += u(rng);
        }
        pts.push_back({x, z, wall ? 1.0 : 0.0});
      }
    P.resize(pts.size());
    P.mass = 1000 * kDx * kDx;
    for (std::size_t k = 0; k < pts.size(); ++k) {
      P.x[0][k] = pts[k][0];
      P.x[1][k] = pts[k][1];
      P.rho[k] = 1000;
      P.kind[k] = static_cast<std::uint8_t>(pts[k][2]);
      P.id[k] = static_cast<std::uint32_t>(k);
    }
    sort();
  }
  void sort() {
    std::vector<std::uint32_t> perm, cell;
    PositionsView<2> X{P.x[0], P.x[1]};
    cells.build(X, perm, cell, P.kind);
    P.registry.apply_permutation(perm);
  }
  ShiftStats shift(const ShiftingConfig& s, double D) {
    ShiftScratch<2> w;
    const auto st = shift_particles<2>(P, cells, kernel, s, D, kDx, w);
    sort();
    return st;
  }
  // Spread (standard deviation / dx) of the nearest-neighbour distance of
  // fluid particles at least 3 dx inside the water.
  double nn_spread() const {
    std::vector<double> d;
    for (std::size_t i = 0; i < P.size(); ++i) {
      if (!P.is_fluid(i) || !deep(i)) continue;
      double best = 1e9;
      for (std::size_t j = 0; j < P.size(); ++j)
        if (j != i) best = std::min(best, std::hypot(P.x[0][i] - P.x[0][j], P.x[1][i] - P.x[1][j]));
      d.push_back(best);
    }
    double m = 0, v = 0;
    for (double x : d) m += x;
    m /= static_cast<double>(d.size());
    for (double x : d) v += (x - m) * (x - m);
    return std::sqrt(v / static_cast<double>(d.size())) / kDx;
  }
  bool deep(std::size_t i) const {
    return P.x[0][i] > 3 * kDx && P.x[0][i] < (nx - 3) * kDx && P.x[1][i] > 3 * kDx && P.x[1][i] < (nz - 3) * kDx;
  }
};

// Gives the tank's walls mDBC ghost nodes: each wall particle's mirror
// image through the faces x = 0, x = nx dx and z = 0 (both, at corners).
void add_ghosts(Tank& t) {
  Particles<2>& P = t.P;
  P.enable_ghosts();
  const double right = t.nx * kDx;
  for (std::size_t i = 0; i < P.size(); ++i) {
    if (P.is_fluid(i)) continue;
    const double x = P.x[0][i], z = P.x[1][i];
    P.ghost[0][i] = x < 0 ? -2 * x : (x > right ? 2 * (right - x) : 0);
    P.ghost[1][i] = z < 0 ? -2 * z : 0;
  }
}

// Lowest fluid height above the floor face z = 0 and smallest distance to a
// side face, m.
std::array<double, 2> closest_to_walls(const Tank& t) {
  double floor = 1e9, side = 1e9;
  for (std::size_t i = 0; i < t.P.size(); ++i) {
    if (!t.P.is_fluid(i)) continue;
    floor = std::min(floor, t.P.x[1][i]);
    side = std::min({side, t.P.x[0][i], t.nx * kDx - t.P.x[0][i]});
  }
  return {floor, side};
}

ShiftingConfig fickian() {
  ShiftingConfig s;
  s.model = ShiftingKind::Fickian;
  s.scaling = ShiftScaling::Fixed;
  return s;
}
}  // namespace

TEST(Shifting, UnperturbedLatticeDoesNotMove) {
  Tank t(20, 15, 0);
  const Particles<2>& P = t.P;
  std::vector<std::array<double, 2>> before(P.size());  // by id
  for (std::size_t i = 0; i < P.size(); ++i) before[P.id[i]] = {P.x[0][i], P.x[1][i]};
  const auto st = t.shift(fickian(), 0.1 * kH * kH);
  double worst_inside = 0, worst_vertical_top = 0;  // m
  for (std::size_t i = 0; i < P.size(); ++i) {
    if (!P.is_fluid(i)) continue;
    const auto& b = before[P.id[i]];
    const double dx = P.x[0][i] - b[0], dz = P.x[1][i] - b[1];
    // Everything below the free-surface region, next to the walls included
    // (they are in the sum), stays put.
    if (b[1] < (t.nz - 3) * kDx) worst_inside = std::max(worst_inside, std::hypot(dx, dz));
    // The surface region's shift, outwards by symmetry away from the side
    // walls, is removed.
    else if (b[0] > 3 * kDx && b[0] < (t.nx - 3) * kDx)
      worst_vertical_top = std::max(worst_vertical_top, std::hypot(dx, dz));
  }
  std::printf(
      "unperturbed: max shift below the surface region %.3g dx, in it (away from the side walls) %.3g dx; %zu in the "
      "region\n",
      worst_inside / kDx, worst_vertical_top / kDx, st.surface);
  EXPECT_LT(worst_inside, 1e-12 * kDx);
  EXPECT_LT(worst_vertical_top, 1e-12 * kDx);
  EXPECT_GE(st.surface, std::size_t(2 * 20));  // at least the top two rows
  EXPECT_LT(st.surface, std::size_t(6 * 20));
}

TEST(Shifting, PerturbedLatticeBecomesRegular) {
  Tank t(24, 20, 0.2, 7);
  const double before = t.nn_spread();
  for (int k = 0; k < 20; ++k) t.shift(fickian(), 0.05 * kH * kH);
  const double after = t.nn_spread();
  std::printf("nearest-neighbour spread: %.4f dx before, %.4f dx after 20 shifts\n", before, after);
  EXPECT_GT(before, 0.05);
  EXPECT_LT(after, 0.5 * before);
  // No fluid particle crossed into the walls.
  for (std::size_t i = 0; i < t.P.size(); ++i)
    if (t.P.is_fluid(i)) {
      EXPECT_GT(t.P.x[0][i], 0.0);
      EXPECT_GT(t.P.x[1][i], 0.0);
      EXPECT_LT(t.P.x[0][i], t.nx * kDx);
    }
}

TEST(Shifting, ShiftIsCappedAndVelocityScaled) {
  Tank t(10, 10, 0.2, 3);
  auto s = fickian();
  s.max_shift = 0.01;
  EXPECT_LE(t.shift(s, 10 * kH * kH).max_shift, 0.01 * kDx * (1 + 1e-12));
  s.scaling = ShiftScaling::Velocity;
  s.coefficient = 1;
  // Sun et al.: (2h)^2 CFL Ma = 4 h U dt.
  EXPECT_DOUBLE_EQ(shifting_strength(s, kH, 2.0, 1e-4), 4 * kH * 2.0 * 1e-4);
  EXPECT_DOUBLE_EQ(shifting_strength(s, kH, 0.0, 1e-4), 0.0);
}

TEST(Shifting, SameBitsForAnyThreadCount) {
  const int saved = omp_get_max_threads();
  auto run = [](int threads) {
    omp_set_num_threads(threads);
    Tank t(24, 20, 0.2, 11);
    auto s = fickian();
    s.correct_fields = true;
    for (std::size_t i = 0; i < t.P.size(); ++i) {
      t.P.rho[i] = 1000 + 3 * t.P.x[1][i];
      t.P.v[0][i] = t.P.x[1][i];
    }
    for (int k = 0; k < 5; ++k) t.shift(s, 0.05 * kH * kH);
    return std::array<std::vector<double>, 4>{t.P.x[0], t.P.x[1], t.P.rho, t.P.v[0]};
  };
  const auto a = run(1), b = run(2);
  omp_set_num_threads(saved);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(a[static_cast<std::size_t>(k)], b[static_cast<std::size_t>(k)]);
}

TEST(Shifting, TaylorCorrectionKeepsALinearField) {
  Tank t(24, 20, 0.2, 5);
  auto s = fickian();
  s.correct_fields = true;
  // rho and u linear in z: after a shift they are that of the new place
  // (inside the water, where the gradient estimate is whole).
  for (std::size_t i = 0; i < t.P.size(); ++i) {
    t.P.rho[i] = 1000 + 50 * t.P.x[1][i];
    t.P.v[0][i] = 2 * t.P.x[1][i];
  }
  t.shift(s, 0.05 * kH * kH);
  double worst_rho = 0, worst_u = 0, plain_rho = 0;
  for (std::size_t i = 0; i < t.P.size(); ++i) {
    if (!t.P.is_fluid(i) || !t.deep(i)) continue;
    worst_rho = std::max(worst_rho, std::abs(t.P.rho[i] - (1000 + 50 * t.P.x[1][i])));
    worst_u = std::max(worst_u, std::abs(t.P.v[0][i] - 2 * t.P.x[1][i]));
  }
  Tank u(24, 20, 0.2, 5);
  for (std::size_t i = 0; i < u.P.size(); ++i) u.P.rho[i] = 1000 + 50 * u.P.x[1][i];
  u.shift(fickian(), 0.05 * kH * kH);
  for (std::size_t i = 0; i < u.P.size(); ++i)
    if (u.P.is_fluid(i) && u.deep(i)) plain_rho = std::max(plain_rho, std::abs(u.P.rho[i] - (1000 + 50 * u.P.x[1][i])));
  std::printf("linear field after a shift: |rho error| %.3g corrected, %.3g uncorrected; |u error| %.3g\n", worst_rho,
              plain_rho, worst_u);
  EXPECT_LT(worst_rho, 0.2 * plain_rho);
  EXPECT_LT(worst_u, 0.2 * plain_rho / 25);
}

// A light wall side of the sum (wall densities doubled: an impact, exaggerated)
// makes the shift push the first rows into the walls step after step; walls
// that know their faces (ghost nodes) stop that at dx/4 (half the first
// row's distance), and the shift still evens out the water.
TEST(Shifting, WallsWithGhostNodesKeepTheShiftOffTheirFaces) {
  auto heavy_walls = [](Tank& t) {
    for (std::size_t i = 0; i < t.P.size(); ++i)
      if (!t.P.is_fluid(i)) t.P.rho[i] = 2000;
  };
  Tank bare(20, 15, 0.1, 4), faced(20, 15, 0.1, 4);
  heavy_walls(bare);
  heavy_walls(faced);
  add_ghosts(faced);
  const double before = faced.nn_spread();
  std::size_t cut = 0;
  for (int k = 0; k < 100; ++k) {
    bare.shift(fickian(), 0.05 * kH * kH);
    heavy_walls(bare);
    cut += faced.shift(fickian(), 0.05 * kH * kH).wall;
    heavy_walls(faced);
  }
  const auto b = closest_to_walls(bare), f = closest_to_walls(faced);
  std::printf(
      "after 100 shifts with heavy walls: nearest fluid to the floor %.3f dx, to a side %.3f dx without faces; %.3f "
      "and "
      "%.3f dx with them (%zu shifts cut); spread %.4f -> %.4f dx\n",
      b[0] / kDx, b[1] / kDx, f[0] / kDx, f[1] / kDx, cut, before, faced.nn_spread());
  // Without faces the walls' light side lets the first rows sink below dx/4
  // (the check can fail); with them none does.
  EXPECT_LT(std::min(b[0], b[1]), 0.2 * kDx);
  EXPECT_GE(std::min(f[0], f[1]), 0.25 * kDx - 1e-12);
  EXPECT_GT(cut, 0u);
  EXPECT_LT(faced.nn_spread(), before);
}
