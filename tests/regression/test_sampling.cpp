// Output only reads the state: sampling forces, loads, probes, wall
// pressure sensors and the pressure at any cadence leaves every field, the time and the count of force
// evaluations bit-identical, for every integrator, with a moving gate and a
// floating body.
#include <gtest/gtest.h>

#include <cstring>

#include "damsph/solver/simulation.hpp"
#include "test_util.hpp"

using namespace damsph;

namespace {
// Every registered field, bit for bit.
template <int Dim>
void expect_same_fields(const Particles<Dim>& a, const Particles<Dim>& b, const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  const auto& fa = a.registry.fields();
  const auto& fb = b.registry.fields();
  ASSERT_EQ(fa.size(), fb.size());
  for (std::size_t k = 0; k < fa.size(); ++k) {
    if (fa[k].role == FieldRole::Transient && fa[k].name == "pressure") continue;  // output-only
    std::visit(
        [&](const auto& ca) {
          using T = std::decay_t<decltype(ca)>;
          const auto& cb = std::get<T>(fb[k].components);
          for (std::size_t c = 0; c < ca.size(); ++c)
            EXPECT_EQ(0, std::memcmp(ca[c]->data(), cb[c]->data(), ca[c]->size() * sizeof((*ca[c])[0])))
                << what << ": field " << fa[k].name << " component " << c << " differs";
        },
        fa[k].components);
  }
}
}  // namespace

class SamplingReadsOnly : public ::testing::TestWithParam<std::string> {};

TEST_P(SamplingReadsOnly, AnyCadenceGivesTheSameBits) {
  // Sensors on the far wall: an area one (wall particles averaged) and a
  // point one (kernel interpolation), both hit by the released column.
  const auto c = test::case_from_text(test::gate_case("sampling", GetParam(), "dynamic", 1.0, true, R"([[sensor]]
name = "wall_area"
at = [0.6, 0.02]
normal = [-1, 0]
diameter = 0.03
[[sensor]]
name = "gate_point"
at = [0.17, 0.01]
normal = [1, 0]
diameter = 0.002
)"));
  const std::vector<Vec<2>> probes{Vec<2>{0.1, 0.02}, Vec<2>{0.3, 0.03}};
  Simulation<2> quiet(c), busy(c), sparse(c);
  ASSERT_EQ(busy.floating_bodies().size(), 1u);
  const int steps = 120;
  for (int n = 1; n <= steps; ++n) {
    quiet.step();
    busy.step();
    sparse.step();
    ASSERT_FALSE(quiet.check_health().has_value());
    ASSERT_FALSE(busy.check_health().has_value());
    ASSERT_FALSE(sparse.check_health().has_value());
    // Every step: loads, probes, pressure (as frames do).
    const auto loads = busy.body_loads();
    busy.probe(probes);
    const auto sensed = busy.sensor_pressures();
    busy.refresh_pressure();
    if (n == steps / 2) {
      EXPECT_GT(sensed[0], 0.0) << "the far wall sensor is under water";
    }
    if (n == steps / 2) {
      EXPECT_NE(loads[1].force[0], 0.0) << "the gate sees the water";
    }
    if (n % 7 == 0) sparse.probe(probes);
    if (n % 11 == 0) sparse.body_loads();
    if (n % 5 == 0) sparse.sensor_pressures();
  }
  EXPECT_EQ(quiet.force_evaluations(), busy.force_evaluations());
  EXPECT_EQ(quiet.force_evaluations(), sparse.force_evaluations());
  EXPECT_EQ(quiet.time(), busy.time());
  EXPECT_EQ(quiet.time(), sparse.time());
  EXPECT_EQ(quiet.thermal_energy(), busy.thermal_energy());
  expect_same_fields(quiet.particles(), busy.particles(), "sampled every step");
  expect_same_fields(quiet.particles(), sparse.particles(), "sampled now and then");
  const auto& a = quiet.floating_bodies()[0];
  const auto& b = busy.floating_bodies()[0];
  EXPECT_EQ(0, std::memcmp(&a.com, &b.com, sizeof(a.com)));
  EXPECT_EQ(0, std::memcmp(&a.vel, &b.vel, sizeof(a.vel)));
  EXPECT_GT(a.vel[0] * a.vel[0] + a.vel[1] * a.vel[1], 0.0) << "the block moves";
}

INSTANTIATE_TEST_SUITE_P(EveryIntegrator, SamplingReadsOnly,
                         ::testing::Values("predictor_corrector", "symplectic", "verlet", "beeman"));
