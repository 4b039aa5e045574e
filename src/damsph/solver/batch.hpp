// The resumable batch driver behind `damsph sweep`, `damsph validate` and
// `damsph study`: a list of named, already validated cases, each run into
// its own folder RUNS/<name>/. A folder that already holds a finished run of
// the same resolved case is skipped (unless forced), so a stopped batch
// resumes by running the same command again; the caller's report (sweep.json,
// suite.json, a CSV table) is rewritten before the first run and after each.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "damsph/case/case_config.hpp"
#include "damsph/solver/run.hpp"

namespace damsph {

// State of a run folder against the resolved case it should hold.
enum class RunFolderState {
  Missing,     // no folder
  Incomplete,  // no summary, or one saying "running" (a stopped run)
  Stale,       // a finished run of another case (the case or its overrides changed)
  Completed,
  Unstable,    // finished early: the run went unstable
};
const char* name_of(RunFolderState s);
RunFolderState run_folder_state(const std::filesystem::path& folder, const std::string& resolved_case);

struct BatchRun {
  std::string name;  // folder name under the runs folder
  const CaseConfig* config = nullptr;
};

struct BatchOutcome {
  std::string name;
  RunFolderState before = RunFolderState::Missing;  // what was found
  bool ran = false;                                 // run now (else skipped)
  std::string status;                               // "completed" or "unstable"
  double wall_seconds = 0;                          // of the run, also when skipped
  RunSummary summary;                               // in full when it ran now
};

struct BatchOptions {
  std::filesystem::path runs;  // the runs go to RUNS/<name>/
  bool force = false;          // run finished runs again
  bool console_log = false;
  // Called with each progress line (a run starts, ends or is skipped).
  std::function<void(const std::string&)> progress;
  // Rewrites the caller's report from the outcomes so far (the first
  // outcomes.size() runs, in order).
  std::function<void(const std::vector<BatchOutcome>&)> record;
};

// Runs the batch in order, one run at a time with all threads. Throws
// OutputError if the runs folder cannot be made; an unstable run is recorded.
std::vector<BatchOutcome> run_batch(const std::vector<BatchRun>& runs, const BatchOptions& opt);

}  // namespace damsph
