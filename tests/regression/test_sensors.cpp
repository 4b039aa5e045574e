// Wall pressure sensors ([[sensor]]): in still water a sensor on a side wall
// reads the hydrostatic pressure rho0 g (d - z) at its height once settled
// (mDBC also at the start, see expect_hydrostatic), in 2D and 3D; the area average equals the point value on a
// uniform field; bad sensor keys are refused with exit 2 naming the key, and
// nothing is written.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "damsph/solver/simulation.hpp"
#include "test_util.hpp"

using namespace damsph;
namespace fs = std::filesystem;

namespace {
// Sensor heights (m) on the left and right walls of a still-water tank.
const std::vector<double> kHeights{0.03, 0.08, 0.13};

// Side-wall sensors at kHeights, each twice: a disc/segment of 2.5 dx
// (averages wall particles) and a point of 0.1 dx (the kernel interpolation).
std::string side_sensors(int dim, double width, double y_mid) {
  std::string s;
  for (std::size_t k = 0; k < kHeights.size(); ++k)
    for (const auto& [tag, d] : {std::pair<const char*, double>{"area", 0.025}, {"point", 0.001}}) {
      const double z = kHeights[k];
      const std::string at_l = dim == 2 ? fmt::format("[0.0, {}]", z) : fmt::format("[0.0, {}, {}]", y_mid, z);
      const std::string at_r =
          dim == 2 ? fmt::format("[{}, {}]", width, z) : fmt::format("[{}, {}, {}]", width, y_mid, z);
      const std::string n_l = dim == 2 ? "[1, 0]" : "[1, 0, 0]", n_r = dim == 2 ? "[-1, 0]" : "[-1, 0, 0]";
      s += fmt::format("[[sensor]]\nname = \"L{}_{}\"\nat = {}\nnormal = {}\ndiameter = {}\n", k, tag, at_l, n_l, d);
      s += fmt::format("[[sensor]]\nname = \"R{}_{}\"\nat = {}\nnormal = {}\ndiameter = {}\n", k, tag, at_r, n_r, d);
    }
  return s;
}

struct Readings {
  std::vector<double> initial, settled;  // at t = 0; mean over the last half of the run
};

// Runs the case to its end: each sensor at t = 0 and its mean over the last half.
template <int Dim>
Readings readings(const CaseConfig& c) {
  Simulation<Dim> sim(c);
  Readings r;
  r.initial = sim.sensor_pressures();
  r.settled.assign(c.sensors.size(), 0);
  int samples = 0;
  double next = 0.5 * c.time.end;
  while (sim.time() < c.time.end - 1e-12) {
    sim.step();
    EXPECT_FALSE(sim.check_health().has_value()) << "unstable at t = " << sim.time();
    if (sim.time() >= next) {
      const auto p = sim.sensor_pressures();
      for (std::size_t q = 0; q < p.size(); ++q) r.settled[q] += p[q];
      ++samples;
      next += 0.01;
    }
  }
  EXPECT_GT(samples, 10);
  for (auto& s : r.settled) s /= samples;
  return r;
}

// Every sensor against rho0 g (d - z). The wall's first layer sits dx/2
// behind the face and wall pressures are noisier than the fluid's: the
// tolerance is `rel` of the floor pressure rho0 g d plus rho0 g dx / 2.
//
// Both models settled. mDBC also at t = 0 (the ghost nodes read the
// hydrostatic fluid). Dynamic walls read the fluid's force on the wall
// particles over the face (their own pressure settles at about half the
// fluid's, 0.44-0.49 in 2D); at t = 0 that force is not yet in balance
// (the walls start at the hydrostatic density and relax within the first
// few hundredths of a second), so only the settled reading is checked.
template <int Dim>
void expect_hydrostatic(const CaseConfig& c, double depth, double rel) {
  const auto r = readings<Dim>(c);
  const double rho_g = c.physics.rho0 * c.physics.gravity;
  const double tol = rel * rho_g * depth + 0.5 * rho_g * c.particles.dx;
  const bool mdbc = c.boundary.model == BoundaryKind::Mdbc;
  for (std::size_t q = 0; q < c.sensors.size(); ++q) {
    const double z = c.sensors[q].at[Dim - 1];
    const double expected = rho_g * (depth - z);
    std::printf(
        "[%s %dD] sensor %s at z = %.3f m: t = 0 %.1f Pa, settled %.1f Pa (%.3f of rho0 g (d - z) = %.1f Pa; "
        "tolerance %.1f Pa)\n",
        name_of(c.boundary.model), Dim, c.sensors[q].name.c_str(), z, r.initial[q], r.settled[q],
        r.settled[q] / expected, expected, tol);
    if (mdbc) {
      EXPECT_NEAR(r.initial[q], expected, tol) << c.sensors[q].name << " at t = 0";
    }
    EXPECT_NEAR(r.settled[q], expected, tol) << c.sensors[q].name;
    // Deeper sensors of the same wall and kind read more.
    for (std::size_t o = 0; o < c.sensors.size(); ++o) {
      if (c.sensors[o].normal == c.sensors[q].normal && c.sensors[o].diameter == c.sensors[q].diameter &&
          c.sensors[o].at[Dim - 1] < z - 0.02) {
        EXPECT_GT(r.settled[o], r.settled[q]) << c.sensors[o].name << " below " << c.sensors[q].name;
      }
    }
  }
}
}  // namespace

class SensorStillWater : public ::testing::TestWithParam<std::string> {};

// Tank 0.5 m x 0.3 m, water 0.2 m deep, dx = 0.01 m, 1 s.
TEST_P(SensorStillWater, SideWallReadsHydrostaticPressure2D) {
  const auto c = test::case_from_text(std::string(test::still_water_2d_case()) + side_sensors(2, 0.5, 0),
                                      {"boundary.model=" + GetParam()});
  expect_hydrostatic<2>(c, 0.2, 0.06);
}

// Tank 0.15 m cube, water 0.1 m deep, dx = 0.0125 m (8 particles deep), 1 s.
TEST_P(SensorStillWater, SideWallReadsHydrostaticPressure3D) {
  auto text = std::string(R"(
[case]
name = "still3d"
dimension = 3
[tank]
min = [0.0, 0.0, 0.0]
max = [0.15, 0.15, 0.15]
[[fluid]]
min = [0.0, 0.0, 0.0]
max = [0.15, 0.15, 0.1]
[particles]
dx = 0.0125
[time]
end = 1.0
)");
  // The sensors below 0.1 m only; 3D discs of 2.5 dx.
  std::string s;
  for (const double z : {0.03, 0.06}) {
    s += fmt::format("[[sensor]]\nname = \"L{0:.0f}\"\nat = [0.0, 0.075, {1}]\nnormal = [2, 0, 0]\ndiameter = 0.03\n",
                     z * 100, z);
    s +=
        fmt::format("[[sensor]]\nname = \"Y{0:.0f}\"\nat = [0.075, 0.15, {1}]\nnormal = [0, -1, 0]\ndiameter = 0.002\n",
                    z * 100, z);
  }
  const auto c = test::case_from_text(text + s, {"boundary.model=" + GetParam()});
  EXPECT_DOUBLE_EQ(c.sensors[0].normal[0], 1.0) << "the normal is normalised";
  expect_hydrostatic<3>(c, 0.1, 0.06);
}

INSTANTIATE_TEST_SUITE_P(WallModels, SensorStillWater, ::testing::Values("dynamic", "mdbc"));

// A uniform field (every density the same): for mDBC (ghost nodes) and
// repulsive walls (the fluid side) the area average and the kernel
// interpolation both give the field's pressure. Dynamic walls read the
// fluid's force on the face's wall particles, which on a wall at the
// fluid's own pressure is the same everywhere along the wall (area and
// point sensors, every height, both walls) but not p: the pair sum of a
// truncated kernel against a wall at the fluid's pressure pushes harder
// (measured 1.28 p at dx = 0.01 m); settled walls relax to the force that
// balances the fluid (SensorStillWater).
TEST(Sensor, AreaAverageEqualsPointValueOnUniformField) {
  for (const std::string walls : {"dynamic", "mdbc", "repulsive"}) {
    const auto c = test::case_from_text(std::string(test::still_water_2d_case()) + side_sensors(2, 0.5, 0),
                                        {"boundary.model=" + walls});
    Simulation<2> sim(c);
    auto& P = sim.particles();
    const double rho = 1.004 * c.physics.rho0;
    for (auto& r : P.rho) r = rho;
    const TaitEos eos(c.physics.rho0, c.physics.c0, c.physics.gamma);
    const auto p = sim.sensor_pressures();
    ASSERT_EQ(p.size(), c.sensors.size());
    for (std::size_t q = 0; q < p.size(); ++q) {
      if (walls == "dynamic") {
        EXPECT_NEAR(p[q], p[0], 1e-3 * p[0]) << c.sensors[q].name << " against " << c.sensors[0].name;
        EXPECT_GT(p[q], eos.pressure(rho)) << c.sensors[q].name;
        EXPECT_LT(p[q], 1.4 * eos.pressure(rho)) << c.sensors[q].name;
      } else {
        EXPECT_NEAR(p[q], eos.pressure(rho), 1e-9 * eos.pressure(rho)) << walls << " " << c.sensors[q].name;
      }
    }
  }
}

namespace {
damsph::test::ShellResult run_cli(const std::string& args) {
  return damsph::test::shell("", std::string(DAMSPH_EXE) + " " + args);
}
}  // namespace

// Each bad [[sensor]] or sensor key: exit 2, the message names the file,
// line and key (or the sensor), and `run` writes nothing.
TEST(Sensor, BadKeysAreRefusedWithExitTwoNamingTheKey) {
  const std::string base = std::string(test::still_water_2d_case()) + "[output]\nframe_interval = 0.01\n";
  const std::string good = "[[sensor]]\nname = \"s1\"\nat = [0.5, 0.05]\nnormal = [-1, 0]\ndiameter = 0.005\n";
  struct Bad {
    std::string text, key, message;
  };
  const std::vector<Bad> bad{
      {"[[sensor]]\nname = \"s1\"\nat = [0.5, 0.05]\nnormal = [0, 0]\ndiameter = 0.005\n", "sensor[0].normal",
       "non-zero"},
      {"[[sensor]]\nname = \"s1\"\nat = [0.5, 0.05]\nnormal = [-1, 0]\ndiameter = 0\n", "sensor[0].diameter",
       "out of range"},
      {"[[sensor]]\nname = \"s1\"\nat = [0.5, 0.05]\nnormal = [-1, 0]\n", "sensor[0].diameter", "missing"},
      {"[[sensor]]\nname = \"s1\"\nat = [0.5, 0.05, 0.1]\nnormal = [-1, 0]\ndiameter = 0.005\n", "sensor[0].at",
       "2 numbers"},
      {"[[sensor]]\nname = \"s1\"\nat = [0.7, 0.05]\nnormal = [-1, 0]\ndiameter = 0.005\n", "sensor[0].at",
       "outside the tank"},
      {good + good, "sensor[1].name", "exists already"},
      {"[[sensor]]\nname = \"s 1\"\nat = [0.5, 0.05]\nnormal = [-1, 0]\ndiameter = 0.005\n", "sensor[0].name",
       "without commas"},
      {"[[sensor]]\nname = \"s1\"\nat = [0.5, 0.05]\nnormal = [-1, 0]\ndiameter = 0.005\nradius = 1\n",
       "sensor[0].radius", "unknown"},
      // A point in the water, far from every wall.
      {"[[sensor]]\nname = \"mid\"\nat = [0.25, 0.1]\nnormal = [-1, 0]\ndiameter = 0.005\n", "sensor.at",
       "sensor 'mid' is not on a wall"},
  };
  const auto dir = test::temp_dir("sensor_bad");
  for (std::size_t k = 0; k < bad.size(); ++k) {
    const auto file = test::write_text(dir / fmt::format("bad{}.toml", k), base + bad[k].text);
    for (const std::string cmd : {"check", "run"}) {
      const auto out = dir / fmt::format("out{}", k);
      const auto r = run_cli(cmd + " " + file.string() + (cmd == "run" ? " --quiet --out " + out.string() : ""));
      EXPECT_EQ(r.code, 2) << cmd << " " << bad[k].key << ": " << r.output;
      EXPECT_NE(r.output.find(file.string() + ":"), std::string::npos) << r.output;
      EXPECT_NE(r.output.find("'" + bad[k].key + "'"), std::string::npos) << bad[k].key << ": " << r.output;
      EXPECT_NE(r.output.find(bad[k].message), std::string::npos) << bad[k].key << ": " << r.output;
      EXPECT_FALSE(fs::exists(out)) << "nothing is written";
    }
  }
  // The interval's own checks.
  const auto file = test::write_text(dir / "interval.toml", base + "sensor_interval = -1\n" + good);
  const auto r = run_cli("check " + file.string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("'output.sensor_interval'"), std::string::npos) << r.output;
}

// sensors.csv: its header, one row per sensor_interval, raw pressures; with
// sensor_lowpass_hz, sensors_filtered.csv with the filter in its column names.
TEST(Sensor, CsvFilesHaveTheirHeadersAndRows) {
  const auto dir = test::temp_dir("sensor_csv");
  std::string text = std::string(test::still_water_2d_case()) + "[boundary]\nmodel = \"mdbc\"\n" +
                     "[output]\nframes = false\nsensor_interval = 0.01\nsensor_lowpass_hz = 50\n" +
                     "[[sensor]]\nname = \"s1\"\nat = [0.5, 0.05]\nnormal = [-1, 0]\ndiameter = 0.005\n" +
                     "[[sensor]]\nname = \"floor\"\nat = [0.25, 0.0]\nnormal = [0, 1]\ndiameter = 0.02\n";
  const auto file = test::write_text(dir / "c.toml", text);
  const auto r =
      run_cli("run " + file.string() + " --quiet --threads 1 --out " + (dir / "run").string() + " --set time.end=0.2");
  ASSERT_EQ(r.code, 0) << r.output;
  std::ifstream raw(dir / "run" / "sensors.csv"), filt(dir / "run" / "sensors_filtered.csv");
  std::string line;
  std::getline(raw, line);
  EXPECT_EQ(line, "time_s,s1_Pa,floor_Pa");
  int rows = 0;
  double last_floor = 0;
  while (std::getline(raw, line)) {
    ++rows;
    last_floor = std::stod(line.substr(line.rfind(',') + 1));
  }
  EXPECT_EQ(rows, 21);  // t = 0, 0.01, ..., 0.2
  // The floor under 0.2 m of water (mDBC): rho0 g d within 10 % (the column still rings at 0.2 s).
  EXPECT_NEAR(last_floor, 1000 * 9.81 * 0.2, 0.1 * 1000 * 9.81 * 0.2);
  std::getline(filt, line);
  EXPECT_EQ(line, "time_s,s1_Pa_lowpass_50Hz,floor_Pa_lowpass_50Hz");
  int frows = 0;
  while (std::getline(filt, line)) ++frows;
  EXPECT_EQ(frows, rows);
}
