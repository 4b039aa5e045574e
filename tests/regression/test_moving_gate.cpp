// A gate with prescribed motion: it holds the water until it is lifted,
// moves exactly as its motion table says, and the water then runs out.
#include <gtest/gtest.h>

#include "damsph/solver/simulation.hpp"
#include "test_util.hpp"

using namespace damsph;

TEST(MovingObstacle, GateHoldsTheWaterThenLiftsAtItsPrescribedSpeed) {
  const auto c = test::case_from_text(R"([case]
name = "gate"
dimension = 2
[tank]
min = [0.0, 0.0]
max = [1.0, 0.4]
[[fluid]]
min = [0.0, 0.0]
max = [0.3, 0.2]
[[obstacle]]
name = "gate"
shape = "box"
min = [0.3, 0.0]
max = [0.32, 0.4]
motion = [[0.0, 0.0, 0.0], [0.1, 0.0, 0.0], [1.1, 0.0, 1.0]]
[particles]
dx = 0.01
[time]
end = 0.35
)");
  Simulation<2> sim(c);
  const auto& P = sim.particles();
  auto front = [&] {
    double xf = 0;
    for (std::size_t i = 0; i < P.size(); ++i)
      if (P.is_fluid(i)) xf = std::max(xf, P.x[0][i]);
    return xf;
  };
  bool checked_hold = false, checked_lift = false;
  while (sim.time() < c.time.end - 1e-12) {
    const auto info = sim.step();
    ASSERT_FALSE(sim.check_health().has_value());
    if (!checked_hold && sim.time() > 0.09) {
      EXPECT_LT(front(), 0.3) << "water passed a closed gate";
      checked_hold = true;
    }
    if (!checked_lift && sim.time() > 0.2) {
      // Mid-step placement: the gate sits where the table puts it at t - dt/2.
      const double t_mid = sim.time() - 0.5 * info.dt;
      std::size_t n = 0;
      for (std::size_t i = 0; i < P.size(); ++i) {
        if (P.body[i] != 2) continue;
        ++n;
        EXPECT_NEAR(P.v[1][i], 1.0, 1e-12);
        EXPECT_NEAR(P.v[0][i], 0.0, 1e-12);
        EXPECT_NEAR(P.x[1][i] - P.x_ref[1][i], t_mid - 0.1, 1e-12);
      }
      EXPECT_GT(n, 0u);
      checked_lift = true;
    }
  }
  EXPECT_TRUE(checked_hold && checked_lift);
  std::printf("front at t = %.2f s: x = %.3f m (gate at 0.3 m, lifted from t = 0.1 s at 1 m/s)\n", sim.time(), front());
  EXPECT_GT(front(), 0.5);
}
