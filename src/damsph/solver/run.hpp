// Runs a validated case into an output folder: frames, time series,
// summary, log and a live progress line. Used by `damsph run` and the tests.
#pragma once

#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "damsph/case/case_config.hpp"
#include "damsph/core/version.hpp"

namespace damsph {

// Where a running run stands, for a caller's own progress line.
struct RunProgress {
  double time = 0, end = 0;  // simulated, s
  long steps = 0;
  double wall_seconds = 0;  // of this session
};

struct RunOptions {
  std::filesystem::path out;
  bool force = false;       // replace an existing output folder
  bool progress = true;     // live progress line when stderr is a terminal
  bool console_log = true;  // log lines on stderr as well as in the log file
  // Called between steps every `report_every` s of wall time, when set.
  std::function<void(const RunProgress&)> report;
  double report_every = 30;
  // On several ranks: keep the first split of the rate pass (a measurement
  // of what rebalancing gains; the same bits; Simulation::freeze_rank_split).
  bool frozen_rank_split = false;
  // On several ranks: domain decomposition (Simulation::decompose()) instead
  // of the replicated store.
  bool decompose = false;
};

struct RunSummary {
  // "completed", "unstable", "interrupted" (SIGINT/SIGTERM: `signal`) or
  // "stopped" (time.max_steps reached before the end time)
  std::string status;
  std::string reason;  // why it stopped early, empty when completed
  int signal = 0;
  std::string checkpoint;  // the last checkpoint written, relative to the run folder
  long steps = 0;
  long force_evaluations = 0;
  double simulated_time = 0;
  double wall_seconds = 0;
  int threads = 1;
  int ranks = 1;                // MPI ranks sharing the rate passes (docs/mpi.md)
  double exchange_seconds = 0;  // wall time this session spent gathering their rates
  // The rate passes' imbalance (slowest rank's time over the ranks' mean,
  // summed over the passes; 1 on one rank) and the time spent splitting them.
  double rate_imbalance = 1;
  double split_seconds = 0;
  double rate_pass_seconds = 0;  // the ranks' mean time in their rate-pass blocks
  // Wall time this session spent in its `session_steps` time steps (rate
  // passes, integration, reorder, health checks): no setup, outputs or
  // checkpoints, so the cost per particle-step of the solver alone.
  double step_seconds = 0;
  long session_steps = 0;
  std::size_t fluid_particles = 0, boundary_particles = 0;
  std::size_t outflow = 0;          // fluid particles removed through open sides
  std::size_t leaked = 0;           // fluid particles removed through closed walls
  std::size_t density_removed = 0;  // fluid particles removed for their density (health.density_out)
  double close_fraction = 0;        // fluid particles with a fluid neighbour closer than dx/2, at the end
  double relative_mass_change = 0;
  double bytes_per_particle = 0;
};

// The output folder exists and --force was not given, or cannot be made.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

RunSummary run_case(const CaseConfig& c, const RunOptions& opt);

// Continues the run in `dir` from its newest checkpoint to the end time of
// DIR/case.toml. `sets` may change only time.end (to extend the run) and
// time.max_steps. Every CSV is cut back to its checkpointed length and
// appended to; the result is bit-identical to the run never stopping.
// Refuses (OutputError) a checkpoint of another damsph version or of a
// case that changed since.
RunSummary resume_run(const std::filesystem::path& dir, const std::vector<std::string>& sets, RunOptions opt);

// Writes the initial particles without running: OUT/case.toml and
// OUT/geometry.vtu (fluid, tank and obstacle particles with their body ids).
// The same no-overwrite rule as run_case. Returns the particle count.
std::size_t write_geometry(const CaseConfig& c, const std::filesystem::path& out, bool force);

// Refuses (CaseError) a [[sensor]] that no wall particle is near, for
// `damsph check`; a run checks the same when it builds its particles.
void check_sensors(const CaseConfig& c);

}  // namespace damsph
