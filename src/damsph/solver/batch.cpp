#include "damsph/solver/batch.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cstdlib>

#include "damsph/io/files.hpp"

namespace damsph {

namespace fs = std::filesystem;

const char* name_of(RunFolderState s) {
  switch (s) {
    case RunFolderState::Missing: return "missing";
    case RunFolderState::Incomplete: return "incomplete";
    case RunFolderState::Stale: return "stale";
    case RunFolderState::Completed: return "completed";
    case RunFolderState::Unstable: return "unstable";
  }
  return "?";
}

RunFolderState run_folder_state(const fs::path& folder, const std::string& resolved_case) {
  if (!fs::exists(folder)) return RunFolderState::Missing;
  if (!fs::exists(folder / "summary.json")) return RunFolderState::Incomplete;
  const std::string status = summary_field(read_text(folder / "summary.json"), "status");
  if (status != "completed" && status != "unstable") return RunFolderState::Incomplete;
  if (read_text(folder / "case.toml") != resolved_case) return RunFolderState::Stale;
  return status == "completed" ? RunFolderState::Completed : RunFolderState::Unstable;
}

namespace {

bool finished_state(RunFolderState s) { return s == RunFolderState::Completed || s == RunFolderState::Unstable; }

std::string clock(double s) {
  const long t = static_cast<long>(s + 0.5);
  return t >= 3600 ? fmt::format("{}:{:02d}:{:02d}", t / 3600, (t / 60) % 60, t % 60)
                   : fmt::format("{}:{:02d}", t / 60, t % 60);
}

}  // namespace

std::vector<BatchOutcome> run_batch(const std::vector<BatchRun>& runs, const BatchOptions& opt) {
  std::error_code ec;
  fs::create_directories(opt.runs, ec);
  if (ec) throw OutputError(fmt::format("cannot create '{}': {}", opt.runs.string(), ec.message()));
  std::vector<BatchOutcome> done;
  auto say = [&](const std::string& s) {
    if (opt.progress) opt.progress(s);
  };
  auto record = [&] {
    if (opt.record) opt.record(done);
  };
  // The states up front: the estimate of the time left counts the runs still to run.
  std::vector<std::string> resolved;
  std::vector<RunFolderState> before;
  std::size_t to_run = 0;
  for (const auto& r : runs) {
    resolved.push_back(resolved_case_toml(*r.config));
    before.push_back(run_folder_state(opt.runs / r.name, resolved.back()));
    to_run += opt.force || !finished_state(before.back()) ? 1 : 0;
  }
  record();
  const auto t0 = std::chrono::steady_clock::now();
  double run_wall = 0;  // wall time of the runs that ran, s
  std::size_t ran = 0;
  const std::size_t width = fmt::format("{}", runs.size()).size();
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const auto& r = runs[i];
    const fs::path folder = opt.runs / r.name;
    const std::string tag = fmt::format("[{:>{}}/{}] {}", i + 1, width, runs.size(), r.name);
    BatchOutcome o;
    o.name = r.name;
    // Read again: a run may have been finished meanwhile by another call.
    o.before = run_folder_state(folder, resolved[i]);
    if (finished_state(o.before) && !opt.force) {
      const std::string js = read_text(folder / "summary.json");
      o.status = summary_field(js, "status");
      o.wall_seconds = std::atof(summary_field(js, "wall_seconds").c_str());
      say(fmt::format("{}: {} earlier, skipped", tag, o.status));
    } else {
      if (o.before != RunFolderState::Missing)
        say(fmt::format("{}: {} folder, running again", tag, name_of(o.before)));
      else
        say(fmt::format("{}: running", tag));
      RunOptions ro;
      ro.out = folder;
      ro.force = true;  // the folder is this run's own: a stopped or stale attempt
      ro.progress = false;
      ro.console_log = opt.console_log;
      const RunSummary s = run_case(*r.config, ro);
      o.summary = s;
      o.ran = true;
      o.status = s.status;
      o.wall_seconds = s.wall_seconds;
      run_wall += s.wall_seconds;
      ++ran;
      const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const std::size_t left = to_run > ran ? to_run - ran : 0;
      // Estimated from the runs finished in this call: the remaining ones are alike.
      say(fmt::format("{}: {} in {:.1f} s; elapsed {}, about {} left for {} run{}", tag, s.status, s.wall_seconds,
                      clock(elapsed), clock(run_wall / static_cast<double>(ran) * static_cast<double>(left)), left,
                      left == 1 ? "" : "s"));
    }
    done.push_back(o);
    record();
  }
  return done;
}

}  // namespace damsph
