// damsph command line: arguments -> case -> library. Exit codes:
// 0 success, 1 internal error, 2 bad input (case file, options, output
// folder, checkpoint), 3 the run went unstable, 130 / 143 interrupted by
// SIGINT / SIGTERM (after writing a checkpoint).
#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <unistd.h>
#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <iostream>
#include <thread>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "damsph/case/case_config.hpp"
#include "damsph/geometry/setup.hpp"
#include "damsph/nsearch/near_batch.hpp"
#include "damsph/parallel/ranks.hpp"
#include "damsph/solver/memory.hpp"
#include "damsph/solver/run.hpp"
#include "damsph/solver/study.hpp"
#include "damsph/solver/sweep.hpp"
#include "damsph/solver/validate.hpp"

namespace {
namespace fs = std::filesystem;

// The folder of the plotting scripts ("tools") or of the shipped cases
// ("cases"). An installed binary PREFIX/bin/damsph finds them in
// PREFIX/share/damsph/; a binary in its build tree, which has no such
// folder beside it, uses the source tree it was built from.
fs::path resource_dir(const char* name) {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    fs::path installed = exe.parent_path().parent_path() / "share" / "damsph" / name;
    if (fs::is_directory(installed, ec)) return installed;
  }
  return fs::path(DAMSPH_SOURCE_DIR) / name;
}

const fs::path& tools_dir() {
  static const fs::path dir = resource_dir("tools");
  return dir;
}

// Runs the kernel study, then its plotting script for the PNGs and the table.
int study_kernels(const std::string& case_file, const std::string& out, const std::vector<std::string>& sets,
                  bool force) {
  damsph::StudyOptions so;
  so.out = out;
  so.force = force;
  so.sets = sets;
  const auto rows = damsph::kernel_study(case_file, so);
  bool all_ok = true;
  for (const auto& r : rows) {
    std::cerr << fmt::format("  {:<13} {:>6} steps {:8.2f} s  {}\n", r.value, r.summary.steps, r.summary.wall_seconds,
                             r.summary.status);
    all_ok = all_ok && r.summary.status == "completed";
  }
  const std::string cmd = fmt::format("/usr/bin/python3 '{}/plot_kernel_study.py' '{}'", tools_dir().string(), out);
  if (std::system(cmd.c_str()) != 0) {
    std::cerr << "damsph: the runs are in " << out << " but the plots failed (" << cmd << ")\n";
    return 1;
  }
  return all_ok ? 0 : 3;
}

// Runs (or resumes) a sweep, then its report script for the tables and plots.
int sweep(const std::string& case_file, const std::string& out, const std::vector<std::string>& sets, bool quick,
          bool force) {
  damsph::SweepOptions so;
  so.out = out;
  so.quick = quick;
  so.force = force;
  so.sets = sets;
  so.progress = [](const std::string& line) { std::cerr << "damsph sweep " << line << "\n"; };
  const auto outcomes = damsph::run_sweep(case_file, so);
  bool all_ok = true;
  for (const auto& o : outcomes) all_ok = all_ok && o.status == "completed";
  const std::string cmd = fmt::format("/usr/bin/python3 '{}/sweep_report.py' '{}'", tools_dir().string(), out);
  const bool report_ok = std::system(cmd.c_str()) == 0;
  if (!report_ok)
    std::cerr << "damsph: the runs are in " << out << "/runs but the report is incomplete (" << cmd << ")\n";
  else
    std::cerr << "damsph: report in " << out << "/report.html\n";
  // An unstable run says more than the incomplete report it causes.
  return !all_ok ? 3 : report_ok ? 0 : 1;
}
// Runs (or resumes) a validation suite, then its report script. SUITE is
// "2d", "3d" (the shipped manifests cases/study/<SUITE>/validate.toml) or a
// manifest path.
int validate(const std::string& suite_name, const std::string& out, const std::vector<std::string>& sets, bool quick,
             bool force) {
  std::filesystem::path manifest = suite_name;
  if (suite_name == "2d" || suite_name == "3d")
    manifest = resource_dir("cases") / "study" / suite_name / "validate.toml";
  const auto suite = damsph::read_suite(manifest);
  damsph::SuiteOptions so;
  so.out = out;
  so.quick = quick;
  so.force = force;
  so.sets = sets;
  so.progress = [&](const std::string& line) { std::cerr << "damsph validate " << suite.name << " " << line << "\n"; };
  const auto outcomes = damsph::run_suite(suite, so);
  bool all_ok = true;
  for (const auto& o : outcomes) all_ok = all_ok && o.status == "completed";
  if (!suite.report.empty()) {
    const std::string cmd = fmt::format("/usr/bin/python3 '{}/{}' '{}'", tools_dir().string(), suite.report, out);
    if (std::system(cmd.c_str()) != 0) {
      std::cerr << "damsph: the runs are in " << out << "/runs but the report failed (" << cmd << ")\n";
      return 1;
    }
    std::cerr << "damsph: report in " << out << "/report.html\n";
  }
  return all_ok ? 0 : 3;
}
// 0 completed (or stopped at time.max_steps), 3 unstable, 128 + signal
// when interrupted (the run wrote a checkpoint: `damsph resume DIR`).
int run_exit_code(const damsph::RunSummary& s) {
  if (!damsph::Ranks::world().root())
    return s.status == "interrupted" ? 128 + s.signal : s.status == "unstable" ? 3 : 0;
  if (s.status == "unstable") {
    std::cerr << "damsph: run unstable: " << s.reason << "\n";
    return 3;
  }
  if (s.status == "interrupted") {
    std::cerr << "damsph: interrupted: " << s.reason << "\n";
    return 128 + s.signal;
  }
  return 0;
}
// The command line's values and commands, filled by parsing.
struct Args {
  std::string case_file, out_dir, suite_name;
  std::vector<std::string> sets;
  int threads = 0;
  bool frozen_split = false;
  std::string decomposition = "replicated";
  bool force = false, quiet = false, quick = false;
  CLI::App *check = nullptr, *run = nullptr, *resume = nullptr, *geometry = nullptr, *kernels = nullptr,
           *sweep = nullptr, *validate = nullptr;
};

// The options several commands share, each written once.
void case_arg(CLI::App* c, Args& a, const std::string& what = "case file (TOML)") {
  c->add_option("CASE", a.case_file, what)->required();
}
void out_option(CLI::App* c, Args& a, const std::string& what = "output folder") {
  c->add_option("--out", a.out_dir, what)->required();
}
void set_option(CLI::App* c, Args& a, const std::string& what = "override a key in every run (repeatable)") {
  c->add_option("--set", a.sets, what);
}
void threads_option(CLI::App* c, Args& a) {
  c->add_option("--threads", a.threads, "OpenMP threads (default: all cores)")->check(CLI::Range(1, 4096));
}
void force_flag(CLI::App* c, Args& a, const std::string& what = "replace an existing output folder") {
  c->add_flag("--force", a.force, what);
}
void quiet_flag(CLI::App* c, Args& a) { c->add_flag("--quiet", a.quiet, "no log lines or progress on the terminal"); }
void frozen_split_flag(CLI::App* c, Args& a) {
  c->add_flag("--frozen-rank-split", a.frozen_split,
              "on several MPI ranks, keep the first split of the rate pass instead of rebalancing every pass "
              "(to measure the rebalancing; the same results)");
  c->add_option("--decomposition", a.decomposition,
                "on several MPI ranks: 'replicated' (every rank holds the whole store and computes its share of "
                "the rate pass) or 'space' (each rank holds the particles of its slab of space and a halo; the "
                "same results)")
      ->check(CLI::IsMember({"replicated", "space"}));
}

void add_commands(CLI::App& app, Args& a) {
  const std::string set_example = "override a key, e.g. --set particles.dx=0.005 (repeatable)";
  auto* check = a.check = app.add_subcommand("check", "validate a case file and print the resolved case");
  case_arg(check, a);
  set_option(check, a, set_example);

  auto* run = a.run = app.add_subcommand("run", "run a case into an output folder");
  case_arg(run, a);
  out_option(run, a);
  set_option(run, a, set_example);
  threads_option(run, a);
  force_flag(run, a);
  quiet_flag(run, a);
  frozen_split_flag(run, a);

  auto* resume = a.resume =
      app.add_subcommand("resume", "continue a stopped or interrupted run from its last checkpoint");
  resume->add_option("DIR", a.out_dir, "run folder")->required();
  set_option(resume, a, "time.end=T extends the run (the only change allowed; repeatable)");
  threads_option(resume, a);
  quiet_flag(resume, a);
  frozen_split_flag(resume, a);

  auto* geometry = a.geometry =
      app.add_subcommand("geometry", "write the initial particles (VTU) and a preview PNG, without running");
  case_arg(geometry, a);
  out_option(geometry, a);
  set_option(geometry, a, "override a key (repeatable)");
  force_flag(geometry, a);

  auto* study = app.add_subcommand("study", "reproduce a comparison of the reference study");
  study->require_subcommand(1);
  auto* kernels = a.kernels =
      study->add_subcommand("kernels", "the dry-bed dam break with each kernel: profiles and run times");
  case_arg(kernels, a, "case file (TOML), e.g. cases/2d/dam_break_1a.toml");
  out_option(kernels, a);
  set_option(kernels, a);
  threads_option(kernels, a);
  force_flag(kernels, a);

  auto* sweep_cmd = a.sweep =
      app.add_subcommand("sweep", "run every run of a case's [sweep] (resumable) and report the peak forces");
  case_arg(sweep_cmd, a, "case file (TOML) with a [sweep] table");
  out_option(sweep_cmd, a, "sweep folder (runs in DIR/runs/<name>/)");
  set_option(sweep_cmd, a);
  threads_option(sweep_cmd, a);
  sweep_cmd->add_flag("--quick", a.quick, "the coarse subset of [sweep.quick]");
  force_flag(sweep_cmd, a, "run completed runs again");

  auto* validate_cmd = a.validate =
      app.add_subcommand("validate", "run a validation suite and write its report (DIR/report.html)");
  validate_cmd->add_option("SUITE", a.suite_name, "2d, 3d, or a suite manifest (TOML)")->required();
  out_option(validate_cmd, a, "output folder (runs in DIR/runs/<name>/)");
  set_option(validate_cmd, a);
  threads_option(validate_cmd, a);
  validate_cmd->add_flag("--quick", a.quick, "the quick tier: coarse spacings (CI)");
  force_flag(validate_cmd, a, "run completed runs again");
}

// Edit distance, small words: the plain dynamic programme.
std::size_t edit_distance(const std::string& word, const std::string& n) {
  std::vector<std::size_t> row(n.size() + 1);
  for (std::size_t j = 0; j <= n.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= word.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= n.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (word[i - 1] == n[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[n.size()];
}

// A first word that is no command: name it as such, with the closest
// command. True when it said so.
bool unknown_command(CLI::App& app, int argc, char** argv) {
  if (argc <= 1 || argv[1][0] == '-') return false;
  const std::string word = argv[1];
  std::string names, best;
  std::size_t best_d = 3;
  for (const auto* sub : app.get_subcommands({})) {
    const std::string& n = sub->get_name();
    if (n == word) return false;
    names += (names.empty() ? "" : ", ") + n;
    const std::size_t d = edit_distance(word, n);
    if (d < best_d) best_d = d, best = n;
  }
  std::cerr << "damsph: error: unknown command '" << word << "'"
            << (best.empty() ? "" : " (did you mean '" + best + "'?)") << "; the commands are " << names
            << " (damsph --help)\n";
  return true;
}

void set_threads([[maybe_unused]] int threads) {
#ifdef _OPENMP
  if (threads > 0) omp_set_num_threads(threads);
#endif
}

// `damsph check`: the resolved case, the memory estimate, the warnings and
// (for a sweep) every run's plan.
int check_case(const damsph::CaseConfig& cfg, const Args& a) {
  damsph::check_sensors(cfg);
  std::cout << damsph::resolved_case_toml(cfg);
  std::cout << "\n# memory estimate: " << damsph::describe(damsph::estimate_memory(cfg)) << "\n";
  damsph::require_memory(cfg);
  for (const auto& w : damsph::case_warnings(cfg)) std::cerr << "damsph: warning: " << w << "\n";
  if (cfg.sweep_line > 0) {
    // Every run of the sweep is validated too, and listed.
    const auto plan = damsph::sweep_plan_listing(a.case_file, a.sets);
    std::cout << plan;
  }
  return 0;
}

// `damsph geometry`: the particles, then the preview script.
int geometry(const damsph::CaseConfig& cfg, const Args& a) {
  const auto n = damsph::write_geometry(cfg, a.out_dir, a.force);
  std::cerr << fmt::format("damsph: {} particles written to {}/geometry.vtu\n", n, a.out_dir);
  const std::string cmd = fmt::format("/usr/bin/python3 '{}/plot_geometry.py' '{}'", tools_dir().string(), a.out_dir);
  if (std::system(cmd.c_str()) != 0) {
    std::cerr << "damsph: the preview failed (" << cmd << ")\n";
    return 1;
  }
  return 0;
}

// Only `run` and `resume` share one case between MPI ranks; the rest would
// repeat their work (and their files) on every rank.
void refuse_several_ranks(const Args& a) {
  const int n = damsph::Ranks::world().size;
  if (n == 1 || *a.run || *a.resume) return;
  throw damsph::CaseError("mpirun", 0, "",
                          fmt::format("only `damsph run` and `damsph resume` run on several MPI ranks ({} here); "
                                      "start this command without mpirun (or with -np 1)",
                                      n));
}

// The chosen command; library errors propagate to main.
int dispatch(const Args& a) {
  refuse_several_ranks(a);
  if (*a.validate) {
    set_threads(a.threads);
    return validate(a.suite_name, a.out_dir, a.sets, a.quick, a.force);
  }
  if (*a.resume) {
    set_threads(a.threads);
    damsph::RunOptions opt;
    opt.progress = !a.quiet;
    opt.console_log = !a.quiet;
    opt.frozen_rank_split = a.frozen_split;
    opt.decompose = a.decomposition == "space";
    return run_exit_code(damsph::resume_run(a.out_dir, a.sets, opt));
  }
  const damsph::CaseConfig cfg = damsph::read_case(a.case_file, a.sets);
  if (*a.check) return check_case(cfg, a);
  set_threads(a.threads);
  if (*a.kernels) return study_kernels(a.case_file, a.out_dir, a.sets, a.force);
  if (*a.sweep) return sweep(a.case_file, a.out_dir, a.sets, a.quick, a.force);
  if (*a.run && cfg.sweep_line > 0)
    throw damsph::CaseError(a.case_file, cfg.sweep_line, "sweep",
                            fmt::format("this case is a sweep; run it with `damsph sweep {} --out DIR`", a.case_file));
  if (*a.geometry) return geometry(cfg, a);
  damsph::RunOptions opt;
  opt.out = a.out_dir;
  opt.force = a.force;
  opt.progress = !a.quiet;
  opt.console_log = !a.quiet;
  opt.frozen_rank_split = a.frozen_split;
  opt.decompose = a.decomposition == "space";
  return run_exit_code(damsph::run_case(cfg, opt));
}

// An error's message and exit code. On one rank, returned. On several, the
// ranks may have diverged (only the first writes files, so an output error
// is its own): the job ends with MPI_Abort, so no rank waits for another
// forever. A case error is the same on every rank, so only the first says it,
// and the others give it a moment to.
int failed(int code, const std::string& message, bool same_on_every_rank) {
  const auto ranks = damsph::Ranks::world();
  if (ranks.root())
    std::cerr << message << std::endl;
  else if (!same_on_every_rank)
    std::cerr << "rank " << ranks.rank << ": " << message << std::endl;
  if (ranks.size == 1) return code;
  if (!ranks.root() && same_on_every_rank) std::this_thread::sleep_for(std::chrono::seconds(2));
  ranks.abort(code);
}
}  // namespace

// Anything not a case or output error is a bug: reported as such, exit 1.
int main(int argc, char** argv) try {
  // libgomp's threads spin for about 3 ms at every barrier by default: on a
  // loaded machine that takes the cores the working threads need (2 threads
  // ran 4-6x slower than with passive waiting). Sleeping at once costs the
  // wake-up at each of a step's waits instead (4 % of a 20 000-particle 2D
  // step on 2 threads). A spin of 300 (a few microseconds) keeps most of
  // that and loses nothing measurable on a loaded machine (bench/NOTES.md,
  // tenth round). libgomp reads its settings once, at load time, so unless
  // the user chose a policy, restart once with that spin count.
  if (!std::getenv("OMP_WAIT_POLICY") && !std::getenv("GOMP_SPINCOUNT")) {
    setenv("GOMP_SPINCOUNT", "300", 1);
    execv("/proc/self/exe", argv);  // returns only on failure: run as is
  }
  // Under mpirun, one of the job's ranks (docs/mpi.md); else one rank.
  const damsph::MpiSession mpi(argc, argv);
  // Without MPI, each process of `mpirun -np N` would run the whole case
  // into the same folder.
  if (const auto launched = damsph::launched_ranks(); !damsph::mpi_built() && launched.size > 1) {
    if (launched.root())
      std::cerr << "damsph: error: built without MPI (DAMSPH_MPI=OFF), so it cannot share a run between "
                << launched.size << " ranks; start it without mpirun\n";
    return 2;
  }
  CLI::App app{"damsph: weakly-compressible SPH for dam-break floods and the forces on structures"};
  // The version, and where this binary takes its scripts and shipped cases from.
  app.set_version_flag("--version",
                       fmt::format("{}\ntools: {}\ncases: {}\nsimd: {}", damsph::version_text(), tools_dir().string(),
                                   resource_dir("cases").string(), damsph::near_batch_target()));
  app.require_subcommand(1);
  Args args;
  add_commands(app, args);
  if (unknown_command(app, argc, argv)) return 2;
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }

  try {
    return dispatch(args);
  } catch (const damsph::CaseError& e) {
    return failed(2, std::string("damsph: error: ") + e.what(), true);
  } catch (const damsph::OutputError& e) {
    return failed(2, std::string("damsph: error: ") + e.what(), false);
  } catch (const std::exception& e) {
    return failed(1, std::string("damsph: internal error: ") + e.what(), false);
  }
} catch (const std::exception& e) {
  std::cerr << "damsph: internal error: " << e.what() << "\n";
  return 1;
} catch (...) {
  std::cerr << "damsph: internal error\n";
  return 1;
}
