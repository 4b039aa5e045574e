#include "damsph/solver/run.hpp"

#include <fmt/format.h>
#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <deque>
#include <fstream>
#include <memory>
#include <optional>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "damsph/geometry/setup.hpp"
#include "damsph/io/checkpoint_file.hpp"
#include "damsph/io/files.hpp"
#include "damsph/io/json.hpp"
#include "damsph/io/vtu.hpp"
#include "damsph/output/schedule.hpp"
#include "damsph/output/writers.hpp"
#include "damsph/parallel/ranks.hpp"
#include "damsph/solver/run_folder.hpp"
#include "damsph/solver/simulation.hpp"

namespace damsph {

namespace {

namespace fs = std::filesystem;

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string summary_json(const CaseConfig& c, const RunSummary& s) {
  const double particles = static_cast<double>(s.fluid_particles + s.boundary_particles);
  auto per_second = [&](long n) {
    return s.wall_seconds > 0 ? static_cast<double>(n) * particles / s.wall_seconds : 0.0;
  };
  Json j;
  j["damsph_version"] = damsph_version();
  j["case"] = c.name;
  j["case_file"] = c.file;
  j["dimension"] = c.dimension;
  j["fluid_particles"] = s.fluid_particles;
  j["boundary_particles"] = s.boundary_particles;
  j["steps"] = s.steps;
  j["force_evaluations"] = s.force_evaluations;
  j["simulated_time"] = json_number(s.simulated_time);
  j["end_time"] = json_number(c.time.end);
  j["wall_seconds"] = json_number(s.wall_seconds);
  j["threads"] = s.threads;
  j["ranks"] = s.ranks;
  j["rate_exchange_seconds"] = json_number(s.exchange_seconds);
  j["rate_imbalance"] = json_number(s.rate_imbalance);
  j["rank_split_seconds"] = json_number(s.split_seconds);
  j["rate_pass_seconds"] = json_number(s.rate_pass_seconds);
  j["step_seconds"] = json_number(s.step_seconds);
  j["step_ns_per_particle"] = json_number(
      s.session_steps > 0 && particles > 0 ? 1e9 * s.step_seconds / (static_cast<double>(s.session_steps) * particles)
                                           : 0.0);
  j["particle_steps_per_second"] = json_number(per_second(s.steps));
  j["particle_force_evaluations_per_second"] = json_number(per_second(s.force_evaluations));
  j["bytes_per_particle"] = json_number(s.bytes_per_particle);
  j["relative_mass_change"] = json_number(s.relative_mass_change);
  j["outflow_particles"] = s.outflow;
  j["leaked_particles"] = s.leaked;
  j["density_removed_particles"] = s.density_removed;
  j["close_particle_fraction"] = json_number(s.close_fraction);
  j["checkpoint"] = s.checkpoint;
  j["heartbeat"] = utc_now();
  j["status"] = s.status;
  j["reason"] = s.reason;
  return json_text(j);
}

// SIGINT / SIGTERM: the handler only records the signal; the run loop
// finishes its step, writes a checkpoint and returns "interrupted".
std::atomic<int> stop_signal{0};
extern "C" void on_stop_signal(int sig) { stop_signal.store(sig); }
static_assert(std::atomic<int>::is_always_lock_free);

class StopSignals {
 public:
  StopSignals() {
    stop_signal.store(0);
    struct sigaction sa {};
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~StopSignals() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  struct sigaction old_int_ {
  }, old_term_{};
};

// What a checkpoint holds beside the simulation: the output schedule, the
// files' lengths and frames, and the figures the summary needs.
struct RunState {
  OutputSchedule schedule;
  StepInfo last{};
  FluidTotals e0;
  double wall_before = 0;  // wall seconds of the sessions before this one
  CsvLengths lengths;
  std::vector<double> frame_times;
};

// The resolved case without its end time (and step cap), the only keys a
// resume may change.
std::uint64_t case_hash(CaseConfig c) {
  c.time.end = 0;
  c.time.max_steps = 0;
  return text_hash(resolved_case_toml(c));
}

fs::path checkpoint_dir(const fs::path& out) { return out / "checkpoints"; }

// Checkpoints in step order (oldest first).
std::vector<fs::path> list_checkpoints(const fs::path& out) {
  std::vector<fs::path> v;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(checkpoint_dir(out), ec))
    if (e.path().extension() == ".ckpt") v.push_back(e.path());
  std::sort(v.begin(), v.end());
  return v;
}

template <int Dim>
fs::path write_checkpoint(const fs::path& out, const CaseConfig& c, const Simulation<Dim>& sim, const RunState& st) {
  const auto dir = checkpoint_dir(out);
  fs::create_directories(dir);
  auto path = dir / fmt::format("step_{:012d}.ckpt", sim.steps());
  CheckpointHeader h;
  h.version = damsph_version();
  h.dimension = Dim;
  h.case_hash = case_hash(c);
  h.time = sim.time();
  h.step = sim.steps();
  CheckpointWriter w(path, h);
  sim.save_state(w);
  w.pod(st.schedule);
  w.pod(st.last);
  w.pod(st.e0);
  w.pod(st.wall_before);
  w.pod(st.lengths);
  w.vec(st.frame_times);
  w.commit();
  // Keep the last two: the newest, and one more in case it is unreadable.
  auto all = list_checkpoints(out);
  std::error_code ec;
  for (std::size_t k = 0; k + 2 < all.size(); ++k) fs::remove(all[k], ec);
  return path;
}

template <int Dim>
RunState read_checkpoint(const fs::path& path, Simulation<Dim>& sim) {
  CheckpointReader r(path);
  sim.load_state(r);
  sim.particles().registry.check_lengths(sim.particles().size());
  RunState st;
  st.schedule = r.pod<OutputSchedule>();
  st.last = r.pod<StepInfo>();
  st.e0 = r.pod<FluidTotals>();
  st.wall_before = r.pod<double>();
  st.lengths = r.pod<CsvLengths>();
  r.vec(st.frame_times);
  r.finish();
  return st;
}

// Files a killed run wrote after its checkpoint that the resumed run may
// not write again (it writes the rest anew, with the same names).
void remove_after_checkpoint(const fs::path& out, const RunState& st) {
  std::error_code ec;
  // Both forms (a run on other rank counts), pieces, and parts a kill left half-written.
  for (const auto& f : frame_files_from(out, st.frame_times.size())) fs::remove(f, ec);
  for (std::size_t k = st.schedule.next_profile;; ++k) {
    const auto f = out / "profiles" / fmt::format("profile_{:02d}.csv", k);
    if (!fs::exists(f, ec)) break;
    fs::remove(f, ec);
  }
}

// The progress line: time, share done, dt, max speed, frames, steps/s and
// an ETA from the rate of simulated time over the last minute of wall time
// (the rate changes as the flow develops; the mean since the start lags).
class ProgressMeter {
 public:
  ProgressMeter(double end, double t0, long steps0) : end_(end) { samples_.push_back({0, t0, steps0}); }
  template <int Dim>
  std::string line(const Simulation<Dim>& sim, const StepInfo& last, std::size_t frames, double wall) {
    const double t = sim.time();
    samples_.push_back({wall, t, sim.steps()});
    while (samples_.size() > 2 && wall - samples_.front().wall > 60) samples_.pop_front();
    const auto& old = samples_.front();
    const double span = wall - old.wall;
    const double rate = span > 0 ? (t - old.time) / span : 0;
    const double steps_rate = span > 0 ? static_cast<double>(sim.steps() - old.steps) / span : 0;
    double vmax = 0;
    const auto& P = sim.particles();
    for (std::size_t i = 0; i < P.size(); ++i)
      if (P.is_fluid(i)) vmax = std::max(vmax, static_cast<double>(dot(P.vel(i), P.vel(i))));
    const std::string eta = rate > 0 ? fmt::format("{:.0f} s", (end_ - t) / rate) : std::string("-");
    return fmt::format(
        "t = {:.4f} / {:.4g} s  {:5.1f} %  dt = {:.3g} s  max speed {:.3g} m/s  {} frames  "
        "{:.0f} steps/s  ETA {}",
        t, end_, 100 * t / end_, last.dt, std::sqrt(vmax), frames, steps_rate, eta);
  }

 private:
  struct Sample {
    double wall, time;
    long steps;
  };
  double end_;
  std::deque<Sample> samples_;
};

// The run's log (damsph.log, and stderr unless quiet) and its progress
// lines (damsph.log, and stderr when that is not a terminal). On ranks
// other than the first, loggers without sinks: they say nothing.
struct RunLogs {
  RunLogs(const RunOptions& opt, bool resuming, bool root)
      : file(root ? std::make_shared<spdlog::sinks::basic_file_sink_mt>((opt.out / "damsph.log").string(), !resuming)
                  : nullptr),
        sinks(log_sinks(file, opt)),
        progress_sinks(progress_sinks_of(sinks, opt)),
        log("damsph", sinks.begin(), sinks.end()),
        progress("progress", progress_sinks.begin(), progress_sinks.end()) {
    log.set_pattern("[%H:%M:%S] [%l] %v");
    log.flush_on(spdlog::level::info);
    progress.flush_on(spdlog::level::info);
  }
  static std::vector<spdlog::sink_ptr> log_sinks(const spdlog::sink_ptr& file, const RunOptions& opt) {
    if (!file) return {};
    std::vector<spdlog::sink_ptr> s{file};
    if (opt.console_log) s.push_back(std::make_shared<spdlog::sinks::stderr_color_sink_mt>());
    return s;
  }
  static std::vector<spdlog::sink_ptr> progress_sinks_of(const std::vector<spdlog::sink_ptr>& to_log,
                                                         const RunOptions& opt) {
    if (to_log.empty()) return {};
    std::vector<spdlog::sink_ptr> s{to_log.front()};
    if (opt.progress && opt.console_log && !isatty(fileno(stderr))) s.push_back(to_log.back());
    return s;
  }
  spdlog::sink_ptr file;
  std::vector<spdlog::sink_ptr> sinks;
  // (Sinks shared with `log` keep its pattern: a logger's set_pattern would
  // reformat every logger on them.)
  std::vector<spdlog::sink_ptr> progress_sinks;
  spdlog::logger log, progress;
};

// What one session of a run (the first, or a resumed one) works with.
template <int Dim>
struct Session {
  const CaseConfig& c;
  const RunOptions& opt;
  Simulation<Dim>& sim;
  RunState& st;
  // Only the first rank writes (null on the others): the run folder's files
  // and checkpoints. Sampling only reads the state, so skipping it on the
  // other ranks leaves their state the same.
  RunWriters<Dim>* writers;
  RunSummary& s;
  std::chrono::steady_clock::time_point wall0;
  Real eps;                // time tolerance of the schedule
  std::size_t frames = 0;  // frames written so far (the run's, not this session's)

  double wall() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count(); }

  bool due(const Cadence& k, bool at_end) const {
    return at_end ? k.missing_at_end(sim.time()) : k.due(sim.time(), eps);
  }
  bool frame_due(bool at_end) const { return c.output.frames && due(st.schedule.frames, at_end); }

  // Whether the first rank writes a file now that write_files() writes.
  bool files_due(bool at_end) const {
    if (!writers) return false;
    const auto& sch = st.schedule;
    const Real t = sim.time();
    auto due = [&](const Cadence& k) { return this->due(k, at_end); };
    const auto& profiles = c.output.profile_times;
    return (sch.next_profile < profiles.size() && t >= profiles[sch.next_profile] - 1e-12) ||
           (!c.gauges.empty() && due(sch.gauges)) || due(sch.probes) || (!c.sensors.empty() && due(sch.sensors));
  }

  // Every output due now; `at_end` adds what the last step did not write.
  // Decomposed, each rank writes its part as its piece of a frame, the
  // series and the loads are sums over the parts, and the first rank's other
  // files read the whole store, assembled on it alone; with keep_whole it
  // stays there (for the checkpoint at the end).
  void write_outputs(bool at_end, bool keep_whole = false) {
    if (!sim.holds_part()) {
      write_sums(at_end);
      write_files(at_end);
      write_frame(at_end);
      return;
    }
    write_frame(at_end);
    write_sums(at_end);
    if (!keep_whole && !sim.ranks().any(files_due(at_end))) return;
    sim.assemble(0);
    write_files(at_end);
    if (!keep_whole) sim.disperse();
  }

  // series.csv and forces.csv (bodies.csv): the first rank writes them; on
  // parts every rank takes part in the sums, so every rank keeps their
  // schedule.
  void write_sums(bool at_end) {
    auto& sch = st.schedule;
    const Real t = sim.time();
    const bool sums = writers || sim.holds_part();
    if (due(sch.series, at_end)) {
      if (sums) {
        const auto e = fluid_totals(sim);
        if (writers) writers->series(sim, st.last, e);
      }
      sch.series.written(t, eps);
    }
    if (due(sch.forces, at_end)) {
      if (sums) {
        const auto loads = sim.body_loads();
        if (writers) writers->loads(sim, loads);
      }
      sch.forces.written(t, eps);
    }
  }

  // The first rank's other files (none on the others).
  void write_files(bool at_end) {
    if (!writers) return;
    auto& sch = st.schedule;
    const Real t = sim.time();
    auto due = [&](const Cadence& k) { return this->due(k, at_end); };
    sch.next_profile = writers->profiles(sim, sch.next_profile);
    if (!c.gauges.empty() && due(sch.gauges)) {
      writers->gauges(sim);
      sch.gauges.written(t, eps);
    }
    if (due(sch.probes)) {
      writers->probes(sim);
      sch.probes.written(t, eps);
    }
    if (!c.sensors.empty() && due(sch.sensors)) {
      writers->sensors(sim);
      sch.sensors.written(t, eps);
    }
  }

  void write_frame(bool at_end) {
    if (!frame_due(at_end)) return;
    frame();
    st.schedule.frames.written(sim.time(), eps);
  }

  // One frame; on several ranks every rank writes its piece of it.
  void frame() {
    const Ranks& ranks = sim.ranks();
    ++frames;
    if (ranks.size == 1) {
      writers->frame(sim);
      return;
    }
    // The folder is ready (made, or cleared of a killed run's later frames)
    // before a rank writes into it, and every piece is there before the
    // .pvtu names it.
    (void)ranks.any(false);
    write_frame_pieces(sim, opt.out, frames - 1,
                       {static_cast<std::size_t>(ranks.rank), static_cast<std::size_t>(ranks.size)});
    (void)ranks.any(false);
    if (writers) writers->frame(sim, static_cast<std::size_t>(ranks.size));
  }

  void checkpoint() {
    if (!writers) return;
    st.lengths = writers->lengths();
    st.frame_times = writers->frame_times();
    const double w = wall();
    st.wall_before += w;  // the figure saved is the total so far
    const auto path = write_checkpoint(opt.out, c, sim, st);
    st.wall_before -= w;
    s.checkpoint = fs::relative(path, opt.out).string();
  }
};

// The summary a session starts with, and its first log lines.
template <int Dim>
RunSummary begin_summary(const CaseConfig& c, const RunOptions& opt, const Simulation<Dim>& sim, const RunState& st,
                         const fs::path& resume_from, spdlog::logger& log) {
  RunSummary s;
#ifdef _OPENMP
  s.threads = omp_get_max_threads();
#endif
  s.ranks = sim.ranks().size;
  const std::string ranks = s.ranks > 1 ? fmt::format(" on each of {} ranks", s.ranks) : "";
  s.status = "running";
  s.fluid_particles = st.e0.fluid;
  s.boundary_particles = st.e0.boundary;
  s.simulated_time = sim.time();
  s.steps = sim.steps();
  if (!resume_from.empty()) {
    s.checkpoint = fs::relative(resume_from, opt.out).string();
    log.info("damsph {} resuming case '{}' from {} (t = {:.6g} s, step {}) to t = {} s, {} threads{}", damsph_version(),
             c.name, s.checkpoint, sim.time(), sim.steps(), c.time.end, s.threads, ranks);
  } else {
    log.info(
        "damsph {} case '{}' ({}D): {} fluid + {} boundary particles, dx = {} m, h = {:.15g} m, c0 = {:.4g} m/s, "
        "{} threads{}",
        damsph_version(), c.name, Dim, st.e0.fluid, st.e0.boundary, c.particles.dx, c.h, c.physics.c0, s.threads,
        ranks);
    for (const auto& w : case_warnings(c)) log.warn("{}", w);
  }
  return s;
}

// Steps to the end time (or the step cap, a signal, an instability),
// writing the outputs and checkpoints as they fall due, the heartbeat and
// the progress lines. Returns the instability, if one stopped it.
template <int Dim>
std::optional<Instability> step_to_end(Session<Dim>& r, spdlog::logger& progress_log) {
  const auto& c = r.c;
  const auto& opt = r.opt;
  auto& sim = r.sim;
  auto& sch = r.st.schedule;
  const bool tty = opt.progress && isatty(fileno(stderr));
  auto last_progress = std::chrono::steady_clock::now();
  auto last_heartbeat = last_progress, last_checkpoint = last_progress, last_logged = last_progress,
       last_report = last_progress;
  ProgressMeter progress(c.time.end, sim.time(), sim.steps());
  std::optional<Instability> bad;
  const long steps0 = sim.steps();
  while (sim.time() < c.time.end - r.eps && (c.time.max_steps == 0 || sim.steps() < c.time.max_steps)) {
    const auto t0 = std::chrono::steady_clock::now();
    r.st.last = sim.step();
    bad = sim.check_health();
    r.s.step_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    r.s.session_steps = sim.steps() - steps0;
    if (bad) break;
    r.write_outputs(false);
    const auto now = std::chrono::steady_clock::now();
    // Every rank stops after the same step (the others would wait for it).
    if (sim.ranks().any(stop_signal.load() != 0)) break;
    // The first rank decides on a checkpoint; decomposed, every rank gives
    // it its part for the whole store it writes.
    bool checkpoint_due = false;
    if (r.writers) {
      const bool wall_due = c.output.checkpoint_wall > 0 &&
                            std::chrono::duration<double>(now - last_checkpoint).count() >= c.output.checkpoint_wall;
      checkpoint_due = sch.checkpoints.due(sim.time(), r.eps) || wall_due;
    }
    if (sim.holds_part()) checkpoint_due = sim.ranks().any(checkpoint_due);
    if (checkpoint_due) {
      const bool part = sim.holds_part();
      if (part) sim.assemble(0);
      if (r.writers && sim.time() < c.time.end - r.eps) r.checkpoint();  // the end writes its own
      if (part) sim.disperse();
      if (r.writers) {
        sch.checkpoints.written(sim.time(), r.eps);
        last_checkpoint = now;
      }
    }
    if (!r.writers) continue;  // the rest writes files and lines
    // A live run says so at least every 10 s: status "running" with a
    // stale heartbeat is a run that died.
    if (now - last_heartbeat > std::chrono::seconds(10)) {
      last_heartbeat = now;
      r.s.simulated_time = sim.time();
      r.s.steps = sim.steps();
      r.s.force_evaluations = sim.force_evaluations();
      r.s.wall_seconds = r.st.wall_before + r.wall();
      write_file_atomic(opt.out / "summary.json", summary_json(c, r.s));
    }
    // Progress: live on a terminal, and a line every 30 s in damsph.log
    // (and on stderr when it is not a terminal).
    const bool live = tty && now - last_progress > std::chrono::seconds(1);
    const bool logged = now - last_logged > std::chrono::seconds(30);
    if (live || logged) {
      const auto line = progress.line(sim, r.st.last, r.writers->frame_times().size(), r.wall());
      if (live) {
        last_progress = now;
        std::fprintf(stderr, "\r  %s   ", line.c_str());
        std::fflush(stderr);
      }
      if (logged) {
        last_logged = now;
        progress_log.info("progress: {}", line);
      }
    }
    if (opt.report && std::chrono::duration<double>(now - last_report).count() >= opt.report_every) {
      last_report = now;
      opt.report({sim.time(), c.time.end, sim.steps(), r.wall()});
    }
  }
  if (tty) std::fprintf(stderr, "\n");
  return bad;
}

// The session's end: the last outputs and checkpoint, the status and its
// reason, the final summary.json.
template <int Dim>
void finish_run(Session<Dim>& r, const std::optional<Instability>& bad, spdlog::logger& log) {
  const auto& c = r.c;
  auto& sim = r.sim;
  auto& s = r.s;
  const int sig = stop_signal.load();
  const bool reached_end = !bad && sim.time() >= c.time.end - r.eps;
  const double part_bytes = sim.bytes_per_particle();
  const std::size_t halo = sim.last_halo_count(), migrated = sim.migrated_count();
  // Decomposed, the figures come from the parts (sums over the ranks), then
  // the first rank keeps the whole store for the last outputs and checkpoint.
  const auto e1 = fluid_totals(sim);
  // An unstable state may not be finite: no neighbour search over it.
  s.close_fraction = bad ? 0 : sim.close_fluid_fraction(c.particles.dx / 2);
  if (reached_end)
    r.write_outputs(true, !bad);
  else if (!bad)
    sim.assemble(0);
  s.steps = sim.steps();
  s.force_evaluations = sim.force_evaluations();
  s.simulated_time = sim.time();
  const auto& e0 = r.st.e0;
  s.relative_mass_change = e0.mass > 0 ? (e1.mass - e0.mass) / e0.mass : 0;
  s.bytes_per_particle = sim.bytes_per_particle();
  s.outflow = sim.outflow_count();
  s.leaked = sim.leaked_count();
  s.density_removed = sim.density_removed_count();
  // A finished, stopped or interrupted run ends with a checkpoint: it can be
  // resumed, or extended with `damsph resume DIR --set time.end=T`.
  if (!bad) r.checkpoint();
  if (r.writers) r.writers->filtered_sensors();
  s.wall_seconds = r.st.wall_before + r.wall();
  s.exchange_seconds = sim.exchange_seconds();
  s.rate_imbalance = sim.rate_imbalance();
  s.split_seconds = sim.split_seconds();
  s.rate_pass_seconds = sim.rate_pass_seconds();
  if (s.ranks > 1) {
    log.info("rate exchange between {} ranks: {:.3g} s ({:.1f} % of the wall time)", s.ranks, s.exchange_seconds,
             r.wall() > 0 ? 100 * s.exchange_seconds / r.wall() : 0.0);
    log.info("rate passes: the slowest rank took {:.3f} x the ranks' mean; splitting them {:.3g} s ({})",
             s.rate_imbalance, s.split_seconds, r.opt.frozen_rank_split ? "the first split kept" : "every pass");
    if (sim.decomposed())
      log.info(
          "domain decomposition: a recursive bisection of the cell grid (its last cuts across {}); the first "
          "rank's part {:.0f} B a particle, {} halo particles at its last pass, {} particles moved in or out over "
          "the run",
          sim.partition().cuts(), part_bytes, halo, migrated);
  }
  if (bad) {
    s.status = "unstable";
    s.reason =
        fmt::format("at t = {:.6g} s, step {}, particle {}: {}", bad->time, bad->step, bad->particle_id, bad->reason);
    log.error("run stopped: {}", s.reason);
  } else if (reached_end) {
    s.status = "completed";
    log.info(
        "completed {} steps to t = {:.6g} s in {:.2f} s wall ({:.3g} particle-steps/s); outflow {}, leaked {}, "
        "removed for density {}; {:.2f} % of the water closer than dx/2 to a neighbour",
        s.steps, s.simulated_time, s.wall_seconds,
        s.wall_seconds > 0 ? static_cast<double>(s.steps) * static_cast<double>(e0.fluid + e0.boundary) / s.wall_seconds
                           : 0.0,
        sim.outflow_count(), sim.leaked_count(), sim.density_removed_count(), 100 * s.close_fraction);
  } else if (sig != 0) {
    s.status = "interrupted";
    s.signal = sig;
    s.reason = fmt::format("signal {} at t = {:.6g} s, step {}; resume with `damsph resume {}`", sig, s.simulated_time,
                           s.steps, r.opt.out.string());
    log.warn("interrupted: {}", s.reason);
  } else {
    s.status = "stopped";
    s.reason = fmt::format("time.max_steps = {} reached at t = {:.6g} s", c.time.max_steps, s.simulated_time);
    log.info("stopped: {}; checkpoint {}", s.reason, s.checkpoint);
  }
  if (r.writers) write_file_atomic(r.opt.out / "summary.json", summary_json(c, s));
}

template <int Dim>
RunSummary run_dim(const CaseConfig& c, const RunOptions& opt, const fs::path& resume_from) {
  const bool resuming = !resume_from.empty();
  // From here on SIGINT/SIGTERM only set the flag; the loop checks it after
  // its first step at the latest.
  const StopSignals signals;
  // Everything that can fail on bad input (the particles, the memory) comes
  // before the output folder is touched.
  // With several ranks (every one steps the whole state) only the first
  // touches the run folder; every rank reads the checkpoint it resumes from.
  const bool root = Ranks::world().root();
  const auto wall0 = std::chrono::steady_clock::now();
  if (!resuming && root) check_output_folder(opt.out, opt.force, c.file);
  Simulation<Dim> sim(c);
  sim.freeze_rank_split(opt.frozen_rank_split);
  if (!resuming && root) {
    prepare_output_folder(opt.out, opt.force, c.file);
    fs::create_directories(opt.out / "frames");
  }
  RunLogs logs(opt, resuming, root);

  if (!resuming && root) write_file_atomic(opt.out / "case.toml", resolved_case_toml(c));
  RunState st;
  if (resuming) {
    st = read_checkpoint(resume_from, sim);
    if (root) remove_after_checkpoint(opt.out, st);
    if (opt.decompose) sim.decompose();
  } else {
    st.schedule = OutputSchedule::of(c);
    st.e0 = fluid_totals(sim);
  }
  std::optional<RunWriters<Dim>> writers;
  if (root) writers.emplace(c, opt.out, resuming ? &st.lengths : nullptr, st.frame_times);
  RunSummary s = begin_summary(c, opt, sim, st, resume_from, logs.log);
  if (root) write_file_atomic(opt.out / "summary.json", summary_json(c, s));

  Session<Dim> session{
      c, opt, sim, st, writers ? &*writers : nullptr, s, wall0, 1e-12 * c.time.end, st.frame_times.size()};
  // The first outputs read the whole store every rank has built, so a
  // decomposed run splits it only after them (no assembly).
  if (!resuming) {
    session.write_outputs(false);
    if (opt.decompose) sim.decompose();
  }
  const auto bad = step_to_end(session, logs.progress);
  finish_run(session, bad, logs.log);
  return s;
}

template <int Dim>
std::size_t geometry_dim(const CaseConfig& c, const fs::path& out, bool force) {
  check_output_folder(out, force, c.file);
  Simulation<Dim> sim(c);  // builds and validates the particles before anything is written
  prepare_output_folder(out, force, c.file);
  write_file_atomic(out / "case.toml", resolved_case_toml(c));
  write_vtu<Dim>(out / "geometry.vtu", sim.particles(), 0.0);
  return sim.particles().size();
}

}  // namespace

std::size_t write_geometry(const CaseConfig& c, const std::filesystem::path& out, bool force) {
  return c.dimension == 2 ? geometry_dim<2>(c, out, force) : geometry_dim<3>(c, out, force);
}

void check_sensors(const CaseConfig& c) {
  if (c.sensors.empty()) return;
  if (c.dimension == 2)
    Simulation<2>{c};
  else
    Simulation<3>{c};
}

RunSummary run_case(const CaseConfig& c, const RunOptions& opt) {
  return c.dimension == 2 ? run_dim<2>(c, opt, {}) : run_dim<3>(c, opt, {});
}

RunSummary resume_run(const std::filesystem::path& dir, const std::vector<std::string>& sets, RunOptions opt) {
  const auto case_file = dir / "case.toml";
  if (!fs::is_regular_file(case_file))
    throw OutputError(fmt::format("'{}' is not a run folder (no case.toml)", dir.string()));
  for (const auto& spec : sets) {
    const auto key = spec.substr(0, spec.find('='));
    if (key != "time.end" && key != "time.max_steps")
      throw CaseError(
          "--set", 0, key,
          "resume changes only time.end (or time.max_steps); the rest of the case is fixed by its checkpoint");
  }
  CaseConfig c = read_case(case_file.string(), sets);
  // The summary names the case file the run started from, not its copy.
  if (const auto first = summary_field(read_text(dir / "summary.json"), "case_file"); !first.empty()) c.file = first;
  const auto all = list_checkpoints(dir);
  if (all.empty())
    throw OutputError(fmt::format("no checkpoint in '{}' (see output.checkpoint_interval and checkpoint_wall)",
                                  checkpoint_dir(dir).string()));
  // The newest checkpoint whose header reads; the older one if it does not.
  std::optional<CheckpointHeader> h;
  fs::path chosen;
  std::string why;
  for (auto it = all.rbegin(); it != all.rend() && !h; ++it) {
    try {
      h = read_checkpoint_header(*it);
      chosen = *it;
    } catch (const OutputError& e) {
      why += std::string(e.what()) + "; ";
    }
  }
  if (!h) throw OutputError("no readable checkpoint: " + why);
  if (h->version != damsph_version())
    throw OutputError(fmt::format("checkpoint '{}' was written by damsph {}; this is damsph {} (results would differ)",
                                  chosen.string(), h->version, damsph_version()));
  if (h->dimension != c.dimension)
    throw OutputError(fmt::format("checkpoint '{}' is of a {}D run; '{}' is {}D", chosen.string(), h->dimension,
                                  case_file.string(), c.dimension));
  if (h->case_hash != case_hash(c))
    throw OutputError(
        fmt::format("'{}' changed since checkpoint '{}' was written (only time.end may change, with "
                    "--set time.end=T)",
                    case_file.string(), chosen.string()));
  if (c.time.end < h->time)
    throw CaseError("--set", 0, "time.end",
                    fmt::format("{} s is before the checkpoint's time {} s", c.time.end, h->time));
  if (!sets.empty() && Ranks::world().root()) write_file_atomic(case_file, resolved_case_toml(c));
  opt.out = dir;
  opt.force = false;
  return c.dimension == 2 ? run_dim<2>(c, opt, chosen) : run_dim<3>(c, opt, chosen);
}

}  // namespace damsph
