#include "damsph/solver/run.hpp"

#include <fmt/format.h>
#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "damsph/geometry/setup.hpp"
#include "damsph/io/files.hpp"
#include "damsph/io/vtu.hpp"
#include "damsph/output/water_level.hpp"
#include "damsph/solver/run_folder.hpp"
#include "damsph/solver/simulation.hpp"

#ifndef DAMSPH_VERSION
#define DAMSPH_VERSION "0.0.0"
#endif

namespace damsph {

std::string damsph_version() { return DAMSPH_VERSION; }

namespace {

namespace fs = std::filesystem;

// Writes the JSON number for finite values, null otherwise.
std::string json_number(double v) { return std::isfinite(v) ? fmt::format("{:.10g}", v) : "null"; }

std::string summary_json(const CaseConfig& c, const RunSummary& s) {
  const double ps = s.wall_seconds > 0 ? static_cast<double>(s.steps) * static_cast<double>(s.fluid_particles + s.boundary_particles) / s.wall_seconds : 0;
  const double fe = s.wall_seconds > 0 ? static_cast<double>(s.force_evaluations) * static_cast<double>(s.fluid_particles + s.boundary_particles) / s.wall_seconds : 0;
  std::string j = "{\n";
  j += fmt::format("  \"damsph_version\": {},\n", json_string(damsph_version()));
  j += fmt::format("  \"case\": {},\n", json_string(c.name));
  j += fmt::format("  \"case_file\": {},\n", json_string(c.file));
  j += fmt::format("  \"dimension\": {},\n", c.dimension);
  j += fmt::format("  \"fluid_particles\": {},\n", s.fluid_particles);
  j += fmt::format("  \"boundary_particles\": {},\n", s.boundary_particles);
  j += fmt::format("  \"steps\": {},\n", s.steps);
  j += fmt::format("  \"force_evaluations\": {},\n", s.force_evaluations);
  j += fmt::format("  \"simulated_time\": {},\n", json_number(s.simulated_time));
  j += fmt::format("  \"end_time\": {},\n", json_number(c.time.end));
  j += fmt::format("  \"wall_seconds\": {},\n", json_number(s.wall_seconds));
  j += fmt::format("  \"threads\": {},\n", s.threads);
  j += fmt::format("  \"particle_steps_per_second\": {},\n", json_number(ps));
  j += fmt::format("  \"particle_force_evaluations_per_second\": {},\n", json_number(fe));
  j += fmt::format("  \"bytes_per_particle\": {},\n", json_number(s.bytes_per_particle));
  j += fmt::format("  \"relative_mass_change\": {},\n", json_number(s.relative_mass_change));
  j += fmt::format("  \"outflow_particles\": {},\n", s.outflow);
  j += fmt::format("  \"leaked_particles\": {},\n", s.leaked);
  j += fmt::format("  \"status\": {},\n", json_string(s.status));
  j += fmt::format("  \"reason\": {}\n", json_string(s.reason));
  return j + "}\n";
}

template <int Dim>
struct Energies {
  double kinetic = 0, potential = 0, mass = 0, max_speed = 0;
  std::size_t fluid = 0, boundary = 0;
};

// Serial sums: the order is fixed, so the series is reproducible.
template <int Dim>
Energies<Dim> energies(const Simulation<Dim>& sim) {
  const auto& P = sim.particles();
  const auto& c = sim.config();
  const Real floor_z = c.tank.interior.lo[Dim - 1];
  Energies<Dim> e;
  for (std::size_t i = 0; i < P.size(); ++i) {
    if (!P.is_fluid(i)) {
      ++e.boundary;
      continue;
    }
    ++e.fluid;
    const Real v2 = dot(P.vel(i), P.vel(i));
    e.kinetic += 0.5 * P.mass * v2;
    e.potential += P.mass * c.physics.gravity * (P.x[Dim - 1][i] - floor_z);
    e.mass += P.mass;
    e.max_speed = std::max(e.max_speed, std::sqrt(v2));
  }
  return e;
}

template <int Dim>
RunSummary run_dim(const CaseConfig& c, const RunOptions& opt) {
  // Everything that can fail on bad input (the particles, the memory) comes
  // before the output folder is touched.
  const auto wall0 = std::chrono::steady_clock::now();
  check_output_folder(opt.out, opt.force, c.file);
  Simulation<Dim> sim(c);
  prepare_output_folder(opt.out, opt.force, c.file);
  fs::create_directories(opt.out / "frames");

  auto file_sink = std::make_shared<spdlog::sinks::basic_file_sink_mt>((opt.out / "damsph.log").string(), true);
  std::vector<spdlog::sink_ptr> sinks{file_sink};
  if (opt.console_log) sinks.push_back(std::make_shared<spdlog::sinks::stderr_color_sink_mt>());
  spdlog::logger log("damsph", sinks.begin(), sinks.end());
  log.set_pattern("[%H:%M:%S] [%l] %v");
  log.flush_on(spdlog::level::info);

  write_file_atomic(opt.out / "case.toml", resolved_case_toml(c));
  RunSummary s;
#ifdef _OPENMP
  s.threads = omp_get_max_threads();
#endif
  s.status = "running";
  const auto e0 = energies(sim);
  s.fluid_particles = e0.fluid;
  s.boundary_particles = e0.boundary;
  log.info("damsph {} case '{}' ({}D): {} fluid + {} boundary particles, dx = {} m, h = {} m, c0 = {:.4g} m/s, "
           "{} threads",
           damsph_version(), c.name, Dim, e0.fluid, e0.boundary, c.particles.dx, c.h, c.physics.c0, s.threads);
  for (const auto& w : case_warnings(c)) log.warn("{}", w);
  write_file_atomic(opt.out / "summary.json", summary_json(c, s));

  std::ofstream series(opt.out / "series.csv");
  series << "time,dt,kinetic_energy,potential_energy,thermal_energy,total_energy,total_mass,fluid_particles,"
            "boundary_particles,outflow,leaked,max_speed,dt_limit\n";
  PvdSeries pvd(opt.out / "frames.pvd");
  int frame = 0;
  Real last_frame_time = -1;
  auto write_frame = [&] {
    const std::string name = fmt::format("frames/frame_{:05d}.vtu", frame++);
    sim.refresh_pressure();
    write_file_atomic(opt.out / name, vtu_document<Dim>(sim.particles(), sim.time()));
    pvd.add(sim.time(), name);
    last_frame_time = sim.time();
  };
  StepInfo last{};
  Real last_row_time = -1;
  auto write_row = [&] {
    last_row_time = sim.time();
    const auto e = energies(sim);
    const double th = sim.thermal_energy();
    series << fmt::format("{:.9g},{:.6g},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{},{},{},{},{:.6g},{}\n", sim.time(),
                          last.dt, e.kinetic, e.potential, th, e.kinetic + e.potential + th, e.mass, e.fluid,
                          e.boundary, sim.outflow_count(),
                          sim.leaked_count(), e.max_speed, last.limit == DtLimit::Force ? "force" : "viscous");
    series.flush();
  };
  // Floating bodies' motion, sampled with the forces.
  std::ofstream bodies;
  if (!sim.floating_bodies().empty()) {
    bodies.open(opt.out / "bodies.csv");
    bodies << "time,obstacle,x,y,z,vx,vy,vz,wx,wy,wz,angle_deg\n";
  }
  auto write_bodies = [&] {
    for (const auto& B : sim.floating_bodies()) {
      std::array<double, 3> x{}, v{}, w{};
      x[0] = B.com[0];
      x[2] = B.com[Dim - 1];
      v[0] = B.vel[0];
      v[2] = B.vel[Dim - 1];
      double angle = 0;
      if constexpr (Dim == 3) {
        x[1] = B.com[1];
        v[1] = B.vel[1];
        w = B.omega;
        angle = std::acos(std::clamp((B.rot[0] + B.rot[4] + B.rot[8] - 1) / 2, -1.0, 1.0));
      } else {
        w[1] = B.omega[0];
        angle = B.angle;
      }
      bodies << fmt::format("{:.9g},{},{:.9g},{:.9g},{:.9g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g}\n",
                            sim.time(), c.obstacles[B.obstacle].name, x[0], x[1], x[2], v[0], v[1], v[2], w[0], w[1],
                            w[2], angle * 180 / pi);
    }
    if (bodies.is_open()) bodies.flush();
  };
  // Forces on the tank and every obstacle; velocity and pressure at probes.
  std::ofstream forces(opt.out / "forces.csv");
  forces << "time,obstacle,Fx,Fy,Fz,Mx,My,Mz\n";
  Real last_force_time = -1;
  auto write_forces = [&] {
    last_force_time = sim.time();
    const auto loads = sim.body_loads();
    for (std::size_t k = 0; k < loads.size(); ++k) {
      const auto& L = loads[k];
      forces << fmt::format("{:.9g},{},{:.8g},{:.8g},{:.8g},{:.8g},{:.8g},{:.8g}\n", sim.time(),
                            k == 0 ? std::string("tank") : c.obstacles[k - 1].name, L.force[0], L.force[1],
                            L.force[2], L.moment[0], L.moment[1], L.moment[2]);
    }
    forces.flush();
    write_bodies();
  };
  std::ofstream probes;
  std::vector<Vec<Dim>> probe_points;
  for (const auto& pc : c.probes) {
    Vec<Dim> x;
    for (int d = 0; d < Dim; ++d) x[d] = pc.at[static_cast<std::size_t>(d)];
    probe_points.push_back(x);
  }
  if (!c.probes.empty()) {
    probes.open(opt.out / "probes.csv");
    probes << "time,probe,vx,vy,vz,pressure,fraction,wet\n";
  }
  Real last_probe_time = -1;
  auto write_probes = [&] {
    last_probe_time = sim.time();
    if (probe_points.empty()) return;
    const auto samples = sim.probe(probe_points);
    for (std::size_t q = 0; q < samples.size(); ++q) {
      const auto& S = samples[q];
      // Dry: too little water around the point for an interpolated value.
      const bool wet = S.fraction >= 0.5;
      probes << fmt::format("{:.9g},{},{:.6g},{:.6g},{:.6g},{:.8g},{:.4f},{}\n", sim.time(), c.probes[q].name,
                            S.velocity[0], Dim == 3 ? S.velocity[1] : 0.0, S.velocity[Dim - 1], S.pressure,
                            S.fraction, wet ? 1 : 0);
    }
    probes.flush();
  };
  if (c.output.frames) write_frame();
  write_row();
  write_forces();
  write_probes();
  // Water-level outputs: one snapshot of the fluid per step that needs one.
  WaterLevel<Dim> level(c);
  long level_step = -1;
  auto level_now = [&]() -> const WaterLevel<Dim>& {
    if (level_step != sim.steps()) level.update(sim.particles());
    level_step = sim.steps();
    return level;
  };
  std::size_t next_profile = 0;
  const auto& ptimes = c.output.profile_times;
  auto write_profiles = [&] {
    while (next_profile < ptimes.size() && sim.time() >= ptimes[next_profile] - 1e-12) {
      fs::create_directories(opt.out / "profiles");
      write_file_atomic(opt.out / "profiles" / fmt::format("profile_{:02d}.csv", next_profile),
                        profile_csv(level_now(), c, sim.time()));
      ++next_profile;
    }
  };
  std::ofstream gauges;
  Real next_gauge = 0, last_gauge_time = -1;
  auto write_gauges = [&](bool final_row) {
    if (c.gauges.empty() || (!final_row && sim.time() < next_gauge - 1e-12 * c.time.end)) return;
    if (!gauges.is_open()) {
      gauges.open(opt.out / "gauges.csv");
      gauges << gauge_header(c);
    }
    gauges << gauge_row(level_now(), c, sim.time());
    gauges.flush();
    last_gauge_time = sim.time();
    while (next_gauge <= sim.time() + 1e-12 * c.time.end)
      next_gauge += c.output.gauge_interval > 0 ? c.output.gauge_interval : 1e300;
  };
  write_profiles();
  write_gauges(false);

  const bool tty = opt.progress && isatty(fileno(stderr));
  auto last_progress = std::chrono::steady_clock::now();
  const Real eps = 1e-12 * c.time.end;
  Real next_row = c.output.series_interval;
  Real next_frame = c.output.frame_interval > 0 ? c.output.frame_interval : c.time.end;
  // Row cadences; 0 = every step.
  auto advance = [&](Real& next, Real interval) {
    if (interval <= 0) return;
    while (next <= sim.time() + eps) next += interval;
  };
  Real next_force = c.output.force_interval, next_probe = c.output.probe_interval;
  std::optional<Instability> bad;
  while (sim.time() < c.time.end - eps && (c.time.max_steps == 0 || sim.steps() < c.time.max_steps)) {
    last = sim.step();
    if ((bad = sim.check_health())) break;
    write_profiles();
    write_gauges(false);
    if (sim.time() >= next_row - eps) {
      write_row();
      advance(next_row, c.output.series_interval);
    }
    if (sim.time() >= next_force - eps) {
      write_forces();
      advance(next_force, c.output.force_interval);
    }
    if (sim.time() >= next_probe - eps) {
      write_probes();
      advance(next_probe, c.output.probe_interval);
    }
    if (c.output.frames && sim.time() >= next_frame - eps) {
      write_frame();
      if (c.output.frame_interval > 0) advance(next_frame, c.output.frame_interval);
      else next_frame = 1e300;  // 0: first and last frames only
    }
    const auto now = std::chrono::steady_clock::now();
    if (tty && now - last_progress > std::chrono::milliseconds(500)) {
      last_progress = now;
      const double wall = std::chrono::duration<double>(now - wall0).count();
      const double frac = sim.time() / c.time.end;
      const double eta = frac > 0 ? wall * (1 - frac) / frac : 0;
      std::fprintf(stderr, "\r  t = %.4f / %.4g s  %5.1f %%  %8.0f steps/s  ETA %6.0f s   ", sim.time(), c.time.end,
                   100 * frac, static_cast<double>(sim.steps()) / wall, eta);
      std::fflush(stderr);
    }
  }
  if (tty) std::fprintf(stderr, "\n");

  if (!bad) {
    if (sim.time() > last_frame_time && c.output.frames) write_frame();
    if (sim.time() > last_row_time) write_row();
    if (sim.time() > last_force_time) write_forces();
    if (sim.time() > last_probe_time) write_probes();
    if (sim.time() > last_gauge_time) write_gauges(true);
  }
  s.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  s.steps = sim.steps();
  s.force_evaluations = sim.force_evaluations();
  s.simulated_time = sim.time();
  const auto e1 = energies(sim);
  s.relative_mass_change = e0.mass > 0 ? (e1.mass - e0.mass) / e0.mass : 0;
  s.bytes_per_particle = sim.bytes_per_particle();
  s.outflow = sim.outflow_count();
  s.leaked = sim.leaked_count();
  if (bad) {
    s.status = "unstable";
    s.reason = fmt::format("at t = {:.6g} s, step {}, particle {}: {}", bad->time, bad->step, bad->particle_id,
                           bad->reason);
    log.error("run stopped: {}", s.reason);
  } else {
    s.status = "completed";
    log.info("completed {} steps to t = {:.6g} s in {:.2f} s wall ({:.3g} particle-steps/s); outflow {}, leaked {}",
             s.steps, s.simulated_time, s.wall_seconds,
             s.wall_seconds > 0 ? static_cast<double>(s.steps * static_cast<long>(e0.fluid + e0.boundary)) / s.wall_seconds : 0.0,
             sim.outflow_count(), sim.leaked_count());
  }
  write_file_atomic(opt.out / "summary.json", summary_json(c, s));
  return s;
}

template <int Dim>
std::size_t geometry_dim(const CaseConfig& c, const fs::path& out, bool force) {
  check_output_folder(out, force, c.file);
  Simulation<Dim> sim(c);  // builds and validates the particles before anything is written
  prepare_output_folder(out, force, c.file);
  write_file_atomic(out / "case.toml", resolved_case_toml(c));
  write_file_atomic(out / "geometry.vtu", vtu_document<Dim>(sim.particles(), 0.0));
  return sim.particles().size();
}

}  // namespace

std::size_t write_geometry(const CaseConfig& c, const std::filesystem::path& out, bool force) {
  return c.dimension == 2 ? geometry_dim<2>(c, out, force) : geometry_dim<3>(c, out, force);
}

RunSummary run_case(const CaseConfig& c, const RunOptions& opt) {
  return c.dimension == 2 ? run_dim<2>(c, opt) : run_dim<3>(c, opt);
}

}  // namespace damsph
