// Integrators on problems with known solutions: free fall (exact for every
// second-order scheme), the harmonic oscillator (second-order convergence),
// and bounded energy of the symplectic scheme over many periods.
#include <gtest/gtest.h>

#include <cmath>

#include "damsph/integrate/integrators.hpp"

using namespace damsph;

namespace {
// One fluid particle; `force(x, v)` gives its acceleration (1D motion along z).
template <class Integrator, class Force>
std::pair<double, double> integrate(Integrator integ, double x0, double v0, double dt, long steps, Force force,
                                    double* energy_dev = nullptr, double omega = 0) {
  Particles<2> P;
  P.resize(1);
  P.enable_history();
  P.kind[0] = 0;
  P.x[1][0] = x0;
  P.v[1][0] = v0;
  P.rho[0] = 1000;
  auto rates = [&] {
    P.acc[0][0] = 0;
    P.acc[1][0] = force(P.x[1][0], P.v[1][0]);
    P.drho[0] = 0;
  };
  const double e0 = 0.5 * v0 * v0 + 0.5 * omega * omega * x0 * x0;
  double dev = 0;
  bool have_rates = false;
  for (long s = 0; s < steps; ++s) {
    if (Integrator::fresh_rates || !have_rates) rates();
    have_rates = true;
    integ.step(P, dt, rates);
    if (energy_dev) {
      const double e = 0.5 * P.v[1][0] * P.v[1][0] + 0.5 * omega * omega * P.x[1][0] * P.x[1][0];
      dev = std::max(dev, std::abs(e / e0 - 1));
    }
  }
  if (energy_dev) *energy_dev = dev;
  return {P.x[1][0], P.v[1][0]};
}

template <class I>
I make(int euler_every = 50) {
  if constexpr (std::is_same_v<I, Verlet>)
    return Verlet(0, euler_every);
  else
    return I(0);
}
}  // namespace

template <class T>
class IntegratorTest : public ::testing::Test {};
using Integrators = ::testing::Types<PredictorCorrector, Symplectic, Verlet, Beeman>;
TYPED_TEST_SUITE(IntegratorTest, Integrators);

TYPED_TEST(IntegratorTest, FreeFallIsExact) {
  const double g = 9.81, dt = 1e-3;
  const long n = 1000;
  const auto [x, v] = integrate(make<TypeParam>(1 << 30), 1.0, 0.0, dt, n, [&](double, double) { return -g; });
  const double t = n * dt;
  EXPECT_NEAR(x, 1.0 - 0.5 * g * t * t, 1e-9);
  EXPECT_NEAR(v, -g * t, 1e-9);
}

TYPED_TEST(IntegratorTest, HarmonicOscillatorConvergesAtLeastAtSecondOrder) {
  const double w = 2 * pi, T = 1.0;  // one period: x returns to 1
  auto error = [&](long n) {
    const auto [x, v] =
        integrate(make<TypeParam>(1 << 30), 1.0, 0.0, T / n, n, [&](double xx, double) { return -w * w * xx; });
    return std::hypot(x - 1.0, v / w);
  };
  const double e1 = error(200), e2 = error(400), e3 = error(800);
  const double order = std::log2(e2 / e3);
  std::printf("%s: errors %.3g %.3g %.3g, observed order %.3f\n", TypeParam::name, e1, e2, e3, order);
  EXPECT_GT(order, 1.85);  // Beeman reaches third order for a velocity-free force
  EXPECT_LT(e3, 1e-3);
}

TEST(Integrators, VerletWithPeriodicEulerStepsStaysSecondOrder) {
  // The Euler step every M = 50 steps (as SPHysics does) costs accuracy only
  // through its O(dt^2) local error, so the scheme stays close to second order.
  const double w = 2 * pi;
  auto error = [&](long n) {
    const auto [x, v] = integrate(Verlet(0, 50), 1.0, 0.0, 1.0 / n, n, [&](double xx, double) { return -w * w * xx; });
    return std::hypot(x - 1.0, v / w);
  };
  const double e2 = error(400), e3 = error(800);
  std::printf("verlet M=50: errors %.3g %.3g, observed order %.3f\n", e2, e3, std::log2(e2 / e3));
  EXPECT_LT(e3, 2e-2);
  EXPECT_GT(std::log2(e2 / e3), 1.7);
}

TEST(Integrators, SymplecticKeepsEnergyBoundedOverManyPeriods) {
  const double w = 2 * pi, dt = 0.02;  // 50 steps per period, 2000 periods
  double dev_s = 0, dev_pc = 0;
  integrate(
      Symplectic(0), 1.0, 0.0, dt, 100000, [&](double x, double) { return -w * w * x; }, &dev_s, w);
  integrate(
      PredictorCorrector(0), 1.0, 0.0, dt, 100000, [&](double x, double) { return -w * w * x; }, &dev_pc, w);
  std::printf("max relative energy deviation over 2000 periods: symplectic %.3g, predictor-corrector %.3g\n", dev_s,
              dev_pc);
  EXPECT_LT(dev_s, 0.01);         // bounded oscillation, no drift
  EXPECT_GT(dev_pc, 10 * dev_s);  // the non-symplectic scheme drifts
}
