// Martin & Moyce (1952), n^2 = 2 column collapse: the surge front
// Z = x_front / a against T = t sqrt(2 g / a), at the shipped resolution
// (a/dx = 40). The front is the furthest fluid particle plus half a spacing.
//
// The experiment's front lags any instantaneous-release model at first,
// because its retaining wall took time to remove. Following the usual
// practice (the Lethe comparison of these data), the model's time is shifted
// by the release lag dT = 0.175; the shifted front must agree within 5 % for
// 0.8 <= T <= 2.5. The unshifted errors are printed too (about +10-15 %).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "damsph/solver/simulation.hpp"
#include "test_util.hpp"

using namespace damsph;

namespace {
std::vector<std::pair<double, double>> read_tz(const std::filesystem::path& p) {
  std::ifstream f(p);
  std::string line;
  std::getline(f, line);  // header T,Z
  std::vector<std::pair<double, double>> v;
  while (std::getline(f, line)) {
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream s(line);
    double t, z;
    if (s >> t >> z) v.emplace_back(t, z);
  }
  return v;
}

double interpolate(const std::vector<std::pair<double, double>>& v, double t) {
  for (std::size_t i = 1; i < v.size(); ++i)
    if (v[i].first >= t) {
      const double w = (t - v[i - 1].first) / (v[i].first - v[i - 1].first);
      return v[i - 1].second + w * (v[i].second - v[i - 1].second);
    }
  return v.back().second;
}

// The quick tier runs the shipped a/dx = 40 with a 5 % bound. The full tier
// (label validation_full) doubles the resolution: the front then runs a
// little further ahead of the experiment (5.9 % at a/dx = 80), because less
// numerical dissipation is left to stand in for the experiment's gate and
// friction; its bound is 7.5 %.
#ifndef DAMSPH_FULL_VALIDATION
#define MM_TEST_NAME FrontWithinFivePercentUpToT2_5
constexpr double kRefine = 1, kBound = 0.05;
#else
#define MM_TEST_NAME FrontWithinSevenAndAHalfPercentAtTwiceTheResolution
constexpr double kRefine = 2, kBound = 0.075;
#endif

struct FrontResult {
  double worst;  // with the release lag
  double worst_unshifted;
};

// Runs the shipped case with `sets` and compares the front with both data sets.
FrontResult front_errors(const std::vector<std::string>& sets, bool print) {
  const auto dir = test::source_dir();
  auto c = read_case((dir / "cases/2d/collapse_martin_moyce.toml").string(), sets);
  const double a = c.fluid[0].box.hi[0];
  const double tscale = std::sqrt(2 * c.physics.gravity / a);
  Simulation<2> sim(c);
  std::vector<std::pair<double, double>> model{{0.0, 1.0}};
  while (sim.time() < c.time.end - 1e-12) {
    sim.step();
    const auto bad = sim.check_health();
    EXPECT_FALSE(bad.has_value()) << (bad ? bad->reason : "");
    if (bad) break;
    const auto& P = sim.particles();
    double xf = 0;
    for (std::size_t i = 0; i < P.size(); ++i)
      if (P.is_fluid(i)) xf = std::max(xf, P.x[0][i]);
    model.emplace_back(sim.time() * tscale, (xf + 0.5 * c.particles.dx) / a);
  }
  const auto data = read_tz(dir / "data/validation/martin_moyce_1952/mm_n2_a2.25in_front_pysph.csv");
  const auto lethe = read_tz(dir / "data/validation/martin_moyce_1952/mm_n2_front_lethe.csv");
  const double lag = 0.175;
  FrontResult r{0, 0};
  for (const auto& set : {data, lethe}) {
    for (const auto& [T, Z] : set) {
      if (T > 2.5 || T < 0.8) continue;
      const double zm = interpolate(model, T - lag);
      const double err = (zm - Z) / Z;
      const double err0 = (interpolate(model, T) - Z) / Z;
      if (print)
        std::printf("T = %.3f  Z_exp = %.3f  Z_sph(T - %.3f) = %.3f  error = %+.2f %%  (unshifted %+.2f %%)\n", T, Z,
                    lag, zm, 100 * err, 100 * err0);
      r.worst = std::max(r.worst, std::abs(err));
      r.worst_unshifted = std::max(r.worst_unshifted, std::abs(err0));
    }
  }
  return r;
}
}  // namespace

TEST(MartinMoyce, MM_TEST_NAME) {
  auto c0 = read_case((test::source_dir() / "cases/2d/collapse_martin_moyce.toml").string());
  const auto r = front_errors({"time.end=0.16", fmt::format("particles.dx={:.17g}", c0.particles.dx / kRefine)}, true);
  std::printf("worst front error for 0.8 <= T <= 2.5: %.2f %% with the release lag, %.2f %% without\n", 100 * r.worst,
              100 * r.worst_unshifted);
  EXPECT_LT(r.worst, kBound);
}

#ifndef DAMSPH_FULL_VALIDATION
// Every numerics option on the same collapse, at a/dx = 30: each keeps the
// lag-corrected front within 7.5 % of the experiment for 0.8 <= T <= 2.5.
// Repulsive walls are free-slip (the force is along the wall normal only):
// without the floor's friction the front runs ahead (measured 11.0 %, 21.7 %
// unshifted), so their bound is 12.5 %.
class MartinMoyceOptions : public ::testing::TestWithParam<std::string> {};

TEST_P(MartinMoyceOptions, FrontWithinTolerance) {
  const double dx = 0.05715 / 30;
  std::vector<std::string> sets{"time.end=0.16", "particles.dx=" + std::to_string(dx), GetParam()};
  // The staggered lattice's cells, dx sqrt(2) wide, fit the column in no whole number.
  if (GetParam() == "particles.lattice=staggered") sets.emplace_back("particles.fill=nearest");
  const auto r = front_errors(sets, false);
  std::printf("%-45s worst front error %.2f %% (unshifted %.2f %%)\n", GetParam().c_str(), 100 * r.worst,
              100 * r.worst_unshifted);
  EXPECT_LT(r.worst, GetParam() == "boundary.model=repulsive" ? 0.125 : 0.075);
}

INSTANTIATE_TEST_SUITE_P(EveryOption, MartinMoyceOptions,
                         ::testing::Values("physics.kernel=wendland", "physics.kernel=cubic_spline",
                                           "physics.kernel=quadratic", "physics.kernel=gaussian",
                                           "physics.viscosity.model=laminar", "physics.viscosity.model=laminar_sps",
                                           "physics.density_diffusion.model=molteni_colagrossi",
                                           "physics.density_diffusion.model=fourtakas", "time.integrator=symplectic",
                                           "time.integrator=verlet", "time.integrator=beeman",
                                           "particles.lattice=staggered", "physics.density_filter.model=shepard",
                                           "physics.density_filter.model=mls", "boundary.model=mdbc",
                                           "boundary.model=repulsive", "physics.kernel_correction=true"));
#endif
