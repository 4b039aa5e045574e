// Studies: several runs of one case that differ in one option, collected
// into a table. `damsph study kernels` reproduces the reference study's
// kernel comparison: the dry-bed dam break with each kernel, water-depth
// profiles at 0.44 s and 0.8 s, and each kernel's run time.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "damsph/solver/run.hpp"

namespace damsph {

struct StudyRow {
  std::string value;  // the option value of this run, e.g. "cubic_spline"
  RunSummary summary;
};

struct StudyOptions {
  std::filesystem::path out;
  bool force = false;
  bool console_log = false;
  std::vector<std::string> sets;  // --set overrides applied to every run
};

// Runs CASE once per kernel into OUT/<kernel>/ (to t = 0.8 s, profiles at
// 0.44 s and 0.8 s) and writes OUT/kernel_study.csv. Throws CaseError or
// OutputError like run_case; an unstable run is recorded, not thrown.
std::vector<StudyRow> kernel_study(const std::string& case_file, const StudyOptions& opt);

}  // namespace damsph
