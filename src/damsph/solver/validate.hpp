// Validation suites: a manifest (TOML) lists runs of the shipped study cases,
// each with its overrides and whether it belongs to the quick tier; the
// suite runs them (skipping runs already completed with the same resolved
// case, so an interrupted suite resumes) and hands the folder to a report
// script that compares the results with references and experiments.
//
//   [suite]
//   name = "2d"
//   report = "validate_2d_report.py"   # in tools/
//   [[run]]
//   name = "run1a_dx0.01"               # folder OUT/runs/<name>
//   case = "run1a_dry_bed.toml"         # relative to the manifest
//   set = ["particles.dx=0.01"]         # overrides (full and quick)
//   quick = true                        # part of --quick (default false)
//   quick_set = ["particles.dx=0.02"]   # extra overrides with --quick
//   [run.meta]                          # free key = value strings for the report
//   resolution = "0.01"
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "damsph/case/case_config.hpp"

namespace damsph {

struct SuiteRun {
  std::string name;
  std::filesystem::path case_file;  // absolute
  std::vector<std::string> sets, quick_sets;
  bool quick = false;
  std::vector<std::pair<std::string, std::string>> meta;
  int line = 0;
};

struct Suite {
  std::filesystem::path file;
  std::string name;
  std::string report;  // script name in the tools folder ("" = none)
  std::vector<SuiteRun> runs;
};

// Reads and checks a manifest. Throws CaseError (file, line, key).
Suite read_suite(const std::filesystem::path& manifest);

struct SuiteOptions {
  std::filesystem::path out;
  bool quick = false;
  bool force = false;             // run completed runs again
  std::vector<std::string> sets;  // for every run, after the run's own
  std::function<void(const std::string&)> progress;
};

struct SuiteOutcome {
  std::string name;
  std::string status;  // "completed" or "unstable" (now or, for a skipped run, earlier)
  double wall_seconds = 0;
};

// Validates every run's case first (nothing is written if one is bad), then
// runs what is not complete into OUT/runs/<name>/ (run_batch) and keeps OUT/suite.json
// (the runs, their overrides, meta and status) current for the report.
std::vector<SuiteOutcome> run_suite(const Suite& suite, const SuiteOptions& opt);

}  // namespace damsph
