// Kernel properties: normalisation in 2D and 3D, compact support,
// positivity, gradient consistent with W, zeroth and first moments.
#include <gtest/gtest.h>

#include "damsph/kernels/wendland.hpp"

using namespace damsph;


template <int D>
struct WendlandD : Wendland<D> {
  static constexpr int dimension = D;
  using Wendland<D>::Wendland;
};

template <class T>
class KernelTest : public ::testing::Test {};
using Kernels = ::testing::Types<WendlandD<2>, WendlandD<3>>;
TYPED_TEST_SUITE(KernelTest, Kernels);

// Radial quadrature of W over the support: 2 pi int W r dr (2D), 4 pi int W r^2 dr (3D).
TYPED_TEST(KernelTest, IntegratesToOne) {
  const double h = 0.37;
  TypeParam k(h);
  const int n = 200000;
  const double R = k.support();
  double s = 0;
  for (int i = 0; i < n; ++i) {
    const double r = (i + 0.5) * R / n;
    s += k.W(r) * (TypeParam::dimension == 2 ? 2 * pi * r : 4 * pi * r * r) * R / n;
  }
  EXPECT_NEAR(s, 1.0, 1e-9);
}

// Sums over a lattice of spacing dx = h/2 about an off-lattice point:
// sum_b W_ab V_b = 1, sum_b grad_a W_ab V_b = 0 and the first moment
// sum_b (x_a - x_b) (x) grad_a W_ab V_b = -I, with grad_a W = F (x_a - x_b).
TYPED_TEST(KernelTest, LatticeMomentsAreExactEnough) {
  constexpr int D = TypeParam::dimension;
  const double dx = 0.01, h = 2.0 * dx;
  TypeParam k(h);
  const int m = 5;  // covers the 2h support
  const double V = std::pow(dx, D);
  const double shift[3] = {0.123 * dx, -0.311 * dx, 0.217 * dx};  // off-lattice evaluation point
  double sumW = 0, grad[3] = {0, 0, 0}, moment[3][3] = {};
  for (int i = -m; i <= m; ++i)
    for (int j = -m; j <= m; ++j)
      for (int l = (D == 3 ? -m : 0); l <= (D == 3 ? m : 0); ++l) {
        const int idx[3] = {i, j, l};
        double dxv[3] = {0, 0, 0}, r2 = 0;
        for (int d = 0; d < D; ++d) {
          dxv[d] = shift[d] - idx[d] * dx;  // x_a - x_b
          r2 += dxv[d] * dxv[d];
        }
        const double r = std::sqrt(r2);
        sumW += k.W(r) * V;
        const double F = k.grad_factor(r);
        for (int a = 0; a < D; ++a) {
          grad[a] += F * dxv[a] * V;
          for (int b = 0; b < D; ++b) moment[a][b] += dxv[a] * F * dxv[b] * V;
        }
      }
  EXPECT_NEAR(sumW, 1.0, 5e-3);
  for (int a = 0; a < D; ++a) {
    EXPECT_NEAR(grad[a] * h, 0.0, 1e-2);
    for (int b = 0; b < D; ++b) EXPECT_NEAR(moment[a][b], a == b ? -1.0 : 0.0, 5e-3);
  }
}

TYPED_TEST(KernelTest, CompactSupportAndPositive) {
  TypeParam k(0.02);
  EXPECT_GT(k.W(0.0), 0.0);
  for (int i = 0; i < 1000; ++i) {
    const double r = i * k.support() / 1000;
    EXPECT_GE(k.W(r), 0.0);
    EXPECT_LE(k.grad_factor(r), 0.0);  // W decreases monotonically
  }
  EXPECT_EQ(k.W(k.support()), 0.0);
  EXPECT_EQ(k.W(1.5 * k.support()), 0.0);
  EXPECT_EQ(k.grad_factor(k.support()), 0.0);
  EXPECT_NEAR(k.W(0.999999 * k.support()) / k.W(0.0), 0.0, 1e-12);  // continuous at the edge
}

TYPED_TEST(KernelTest, GradientMatchesFiniteDifference) {
  TypeParam k(0.05);
  for (int i = 1; i < 100; ++i) {
    const double r = i * k.support() / 100, e = 1e-7;
    const double fd = (k.W(r + e) - k.W(r - e)) / (2 * e);
    EXPECT_NEAR(k.dW_dr(r), fd, 1e-6 * std::abs(k.W(0.0)) / k.h());
  }
}

TEST(Wendland, ThreeDimensionalConstantIsTwentyOneOverSixteenPi) {
  // The normalised 3D constant; 7/(8 pi) (a published misprint) would integrate to 2/3.
  EXPECT_DOUBLE_EQ(Wendland<3>::normalisation_q(), 21.0 / (16.0 * pi));
  EXPECT_DOUBLE_EQ(Wendland<2>::normalisation_q(), 7.0 / (4.0 * pi));
}
