// Plain, validated description of a case. Parsed from TOML by read_case();
// nothing here allocates particles. Every field's unit and default is listed
// in docs/case-file.md; keep the two in step.
#pragma once

#include <array>
#include <stdexcept>
#include <string>
#include <vector>

#include "damsph/core/types.hpp"
#include "damsph/geometry/shapes.hpp"

namespace damsph {

// A configuration error: where it is and what is wrong. The CLI maps it to
// exit code 2.
class CaseError : public std::runtime_error {
 public:
  CaseError(std::string file, int line, std::string key, const std::string& what)
      : std::runtime_error(format(file, line, key, what)), file_(std::move(file)), line_(line), key_(std::move(key)) {}
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& key() const { return key_; }

 private:
  static std::string format(const std::string& file, int line, const std::string& key, const std::string& what) {
    std::string s = file;
    if (line > 0) s += ":" + std::to_string(line);
    s += ": ";
    if (!key.empty()) s += "'" + key + "': ";
    return s + what;
  }
  std::string file_;
  int line_;
  std::string key_;
};

// Axis-aligned box; coordinates have `dimension` entries.
struct Box {
  std::array<Real, 3> lo{}, hi{};
};

struct TankConfig {
  Box interior;  // the water-side faces of the walls, m
  // open[axis][0] is the low side, [1] the high side: no wall there.
  std::array<std::array<bool, 2>, 3> open{};
};

struct FluidBlock {
  Box box;
  int line = 0;  // in the case file, for messages
};

enum class Lattice { Cartesian, Staggered };
// A water block whose sides are not whole numbers of spacings: refused with
// the sizes that fit (exact), or filled with the nearest whole number and warned.
enum class FillRule { Exact, Nearest };
// mDBC walls: no-slip (the wall particles' velocity, zero on a fixed wall) or
// free slip (the wall mirrors the fluid's tangential velocity, so viscosity
// acts on the approach along the wall's normal only).
enum class WallSlip { NoSlip, FreeSlip };
// mDBC walls: how a wall particle's ghost density passes from Shepard's mean
// to the corrected extrapolation as the fluid covers more of the ghost's
// kernel, over a ramp of the coverage or at a step (physics/boundary/mdbc.hpp).
enum class GhostTransition { Smooth, Step };
enum class IntegratorKind { PredictorCorrector, Symplectic, Verlet, Beeman };
enum class KernelKind { Wendland, CubicSpline, Quadratic, Gaussian };
enum class ViscosityKind { Artificial, Laminar, LaminarSps, Riemann };
enum class DiffusionKind { None, MolteniColagrossi, Fourtakas };
enum class BoundaryKind { Dynamic, Mdbc, Repulsive };
enum class WallLayout { Staggered, Cartesian };

// Case-file names of the choices (also used in the resolved case).
const char* name_of(Lattice);
const char* name_of(IntegratorKind);
const char* name_of(KernelKind);
const char* name_of(ViscosityKind);
const char* name_of(DiffusionKind);
const char* name_of(BoundaryKind);
const char* name_of(WallLayout);
const char* name_of(WallSlip);
const char* name_of(GhostTransition);

struct ViscosityConfig {
  ViscosityKind model = ViscosityKind::Artificial;
  Real alpha = 0.1;     // artificial viscosity coefficient, -
  Real nu0 = 0.893e-6;  // kinematic viscosity (laminar, laminar_sps), m^2/s
  Real cs = 0.12;       // Smagorinsky constant (laminar_sps), -
  Real ci = 0.0066;     // isotropic SPS constant (laminar_sps), -
  Real eta = 3;         // dissipation limiter (riemann), -
};

struct DiffusionConfig {
  DiffusionKind model = DiffusionKind::None;
  Real delta = 0.1;  // delta-SPH coefficient, -
};

// Particle shifting (physics/shifting.hpp).
enum class ShiftingKind { None, Fickian };
enum class ShiftScaling { Velocity, Fixed };
const char* name_of(ShiftingKind);
const char* name_of(ShiftScaling);

struct ShiftingConfig {
  ShiftingKind model = ShiftingKind::None;
  ShiftScaling scaling = ShiftScaling::Velocity;
  Real coefficient = 1;         // C, -
  Real anticlump = 0.2;         // R, -
  int exponent = 4;             // n, -
  Real surface_ratio = 0.75;    // div r / Dim below which a particle is on the free surface
  Real splash_ratio = 0.5;      // div r / Dim below which a particle does not shift
  Real max_shift = 0.1;         // cap on |dr| / dx
  bool correct_fields = false;  // Taylor-correct rho and v by grad f . dr
};

// Monaghan's tensile correction (physics/tensile.hpp).
enum class TensileKind { None, Monaghan };
const char* name_of(TensileKind);

struct TensileConfig {
  TensileKind model = TensileKind::None;
  Real epsilon = 0.2;           // for P < 0, -
  Real epsilon_positive = 0.0;  // for P > 0, -
  int exponent = 4;             // n in (W_ab / W(dx))^n
};

enum class FilterModel { None, Shepard, Mls };
const char* name_of(FilterModel);

struct FilterConfig {
  FilterModel model = FilterModel::None;
  int every = 30;  // apply every this many steps
};

struct PhysicsConfig {
  Real rho0 = 1000;         // reference density, kg/m^3
  Real gravity = 9.81;      // magnitude, m/s^2, acting along -z
  Real gamma = 7;           // Tait exponent
  Real c0 = 0;              // speed of sound, m/s (resolved)
  Real c0_coefficient = 0;  // if > 0: c0 = coefficient * sqrt(g h_swl)
  Real xsph_epsilon = 0.5;  // XSPH coefficient
  KernelKind kernel = KernelKind::Wendland;
  ViscosityConfig viscosity;
  DiffusionConfig density_diffusion;
  FilterConfig density_filter;
  ShiftingConfig shifting;
  TensileConfig tensile_correction;
  bool kernel_correction = false;  // Bonet & Lok kernel-gradient correction
};

struct ParticlesConfig {
  Real dx = 0;  // particle spacing, m
  Lattice lattice = Lattice::Cartesian;
  Real h_over_dx = 1.3;  // smoothing length coefficient
  FillRule fill = FillRule::Exact;
};

struct BoundaryConfig {
  BoundaryKind model = BoundaryKind::Dynamic;
  int layers = 2;                                            // dynamic, mdbc: wall layers (default 2 dynamic, 3 mdbc)
  WallLayout layout = WallLayout::Staggered;                 // default staggered (dynamic), cartesian (mdbc)
  WallSlip slip = WallSlip::NoSlip;                          // mdbc: the viscous terms' wall velocity
  GhostTransition ghost_transition = GhostTransition::Step;  // mdbc: a ramp or a step in the coverage
  // repulsive: surface particles and the force law (physics/boundary/repulsive.hpp).
  Real spacing_ratio = 0.5;       // surface particle spacing / dx
  Real cutoff_ratio = 1.5;        // y_c / dx
  Real strength = 2e-4;           // eps0: base strength eps0 c0^2 / h, -
  Real depth_coefficient = 1;     // C_d: depth term C_d g (z_swl - z) / h, -
  Real impact_coefficient = 0.4;  // C_u: approach-speed term C_u c0 (-u_n) / h, -
};

struct TimeConfig {
  Real end = 1;  // s
  Real cfl = 0.2;
  IntegratorKind integrator = IntegratorKind::PredictorCorrector;
  int verlet_euler_every = 50;  // Verlet: one Euler step every this many steps
  long max_steps = 0;           // 0 = no limit
};

struct OutputConfig {
  Real frame_interval = 0.05;    // s between VTU frames (0 = first and last only)
  Real series_interval = 0.005;  // s between time-series rows (0 = every step)
  bool frames = true;
  Real force_interval = 0.001;      // s between forces.csv rows (0 = every step)
  Real probe_interval = 0.005;      // s between probes.csv rows (0 = every step)
  Real force_lowpass_hz = 0;        // plots only: low-pass cut-off for force curves (0 = raw)
  Real gauge_interval = 0.005;      // s between gauges.csv rows (default: series_interval)
  Real sensor_interval = 0.001;     // s between sensors.csv rows (0 = every step)
  Real sensor_lowpass_hz = 0;       // > 0: also sensors_filtered.csv, low-passed at this cut-off
  std::vector<Real> profile_times;  // s, increasing: free-surface profiles
  Real profile_spacing = 0;         // m between profile points (default: dx)
  Real profile_y = 0;               // 3D: y of the profile line, m (default: tank centre)
  Real checkpoint_interval = 0;     // simulated s between checkpoints (0 = none on simulated time)
  Real checkpoint_wall = 600;       // wall-clock s between checkpoints (0 = none on wall time)
};

// A water-depth gauge: a vertical line at a horizontal position.
struct GaugeConfig {
  std::string name;
  std::array<Real, 2> at{};  // x (2D); x, y (3D), m
};

// A point where velocity, pressure and fluid fraction are recorded.
struct ProbeConfig {
  std::string name;
  std::array<Real, 3> at{};  // m (dimension entries)
  int line = 0;
};

// A wall pressure sensor: a disc (3D) or segment (2D) of a wall or obstacle
// face, reading the pressure the wall feels there (output/sensors.hpp).
struct SensorConfig {
  std::string name;
  std::array<Real, 3> at{};      // a point on the face, m (dimension entries)
  std::array<Real, 3> normal{};  // unit normal of the face, into the water
  Real diameter = 0;             // m (2D: the segment's length)
  int line = 0;
};

// A fluid particle whose density leaves the health bounds: the run stops
// (stop), or the particle is removed and counted (remove; wall particles and
// non-finite states still stop the run).
enum class DensityOut { Stop, Remove };

struct HealthConfig {
  Real rho_min_ratio = 0.5;  // density below rho_min_ratio * rho0 is unstable
  Real rho_max_ratio = 1.5;
  Real max_lost_fraction = 0.01;  // fluid fraction lost (leaked or removed for density) before stopping
  DensityOut density_out = DensityOut::Stop;
  // The run stops once the fluid's kinetic + potential + thermal energy
  // exceeds its initial value by this fraction of it (0: not checked).
  Real max_energy_gain = 0;
};

struct CaseConfig {
  std::string file;  // where it was read from
  std::string name;
  std::string description;
  int dimension = 2;
  TankConfig tank;
  std::vector<FluidBlock> fluid;
  std::vector<ObstacleConfig> obstacles;  // solid bodies inside the tank
  std::vector<ProbeConfig> probes;
  std::vector<SensorConfig> sensors;
  Real wet_bed_depth = 0;  // m above the tank floor, outside fluid blocks
  int wet_bed_line = 0;    // of [wet_bed], for errors
  ParticlesConfig particles;
  BoundaryConfig boundary;
  PhysicsConfig physics;
  TimeConfig time;
  OutputConfig output;
  std::vector<GaugeConfig> gauges;
  HealthConfig health;
  int sweep_line = 0;  // line of a [sweep] table (a sweep: `damsph sweep`), 0 if none

  // Derived values (filled by read_case).
  Real h = 0;       // smoothing length, m
  Real h_swl = 0;   // highest still-water level above the floor, m
  Real tait_b = 0;  // Tait B = c0^2 rho0 / gamma, Pa
};

// Reads, overrides (key=value with dotted keys, as given to --set) and
// validates a case. Throws CaseError with file, line and key.
CaseConfig read_case(const std::string& path, const std::vector<std::string>& overrides = {});

// The case with every default filled in, as TOML (written to the run folder
// and printed by `damsph check`).
std::string resolved_case_toml(const CaseConfig& c);

}  // namespace damsph
