// damsph command line: arguments -> case -> library. Exit codes:
// 0 success, 1 internal error, 2 bad input (case file, options, output
// folder), 3 the run went unstable.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <iostream>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "damsph/case/case_config.hpp"
#include "damsph/solver/run.hpp"

int main(int argc, char** argv) {
  CLI::App app{"damsph: weakly-compressible SPH for dam-break floods and the forces on structures"};
  app.set_version_flag("--version", damsph::damsph_version());
  app.require_subcommand(1);

  std::string case_file, out_dir;
  std::vector<std::string> sets;
  int threads = 0;
  bool force = false, quiet = false;

  auto* check = app.add_subcommand("check", "validate a case file and print the resolved case");
  check->add_option("CASE", case_file, "case file (TOML)")->required();
  check->add_option("--set", sets, "override a key, e.g. --set particles.dx=0.005 (repeatable)");

  auto* run = app.add_subcommand("run", "run a case into an output folder");
  run->add_option("CASE", case_file, "case file (TOML)")->required();
  run->add_option("--out", out_dir, "output folder")->required();
  run->add_option("--set", sets, "override a key, e.g. --set particles.dx=0.005 (repeatable)");
  run->add_option("--threads", threads, "OpenMP threads (default: all cores)")->check(CLI::Range(1, 4096));
  run->add_flag("--force", force, "replace an existing output folder");
  run->add_flag("--quiet", quiet, "no log lines or progress on the terminal");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }

  try {
    const damsph::CaseConfig cfg = damsph::read_case(case_file, sets);
    if (*check) {
      std::cout << damsph::resolved_case_toml(cfg);
      return 0;
    }
#ifdef _OPENMP
    if (threads > 0) omp_set_num_threads(threads);
#endif
    damsph::RunOptions opt;
    opt.out = out_dir;
    opt.force = force;
    opt.progress = !quiet;
    opt.console_log = !quiet;
    const auto s = damsph::run_case(cfg, opt);
    if (s.status != "completed") {
      std::cerr << "damsph: run unstable: " << s.reason << "\n";
      return 3;
    }
    return 0;
  } catch (const damsph::CaseError& e) {
    std::cerr << "damsph: error: " << e.what() << "\n";
    return 2;
  } catch (const damsph::OutputError& e) {
    std::cerr << "damsph: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "damsph: internal error: " << e.what() << "\n";
    return 1;
  }
}
