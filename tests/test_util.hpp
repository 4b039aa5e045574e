// Helpers shared by the tests: temporary case files, repository paths, files
// read whole and shell command lines.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "damsph/case/case_config.hpp"

namespace damsph::test {

inline std::filesystem::path source_dir() { return DAMSPH_SOURCE_DIR; }

inline std::filesystem::path temp_dir(const std::string& name) {
  auto p =
      std::filesystem::temp_directory_path() / ("damsph_test_" + name + "_" + std::to_string(std::random_device{}()));
  std::filesystem::create_directories(p);
  return p;
}

// A fresh file name in the temporary folder (not created). Random per call and
// per process: ctest runs test processes side by side (scripts/test.sh).
inline std::filesystem::path temp_file(const std::string& prefix) {
  return std::filesystem::temp_directory_path() / (prefix + std::to_string(std::random_device{}()) + ".txt");
}

inline std::filesystem::path write_text(const std::filesystem::path& p, const std::string& text) {
  std::ofstream(p) << text;
  return p;
}

// A file's bytes ("" when it cannot be read).
inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

struct ShellResult {
  int code;  // the exit status, -1 when the shell did not exit normally
  std::string output;
};

// Runs `script` in sh after the variable assignments `env` (e.g. "D='...'",
// or none), with the whole script's stdout and stderr captured, background
// jobs included.
inline ShellResult shell(const std::string& env, const std::string& script) {
  const auto log = temp_file("damsph_sh_");
  const std::string cmd = (env.empty() ? "" : env + "; ") + "{ " + script + "; } > " + log.string() + " 2>&1";
  const int status = std::system(cmd.c_str());
  auto out = read_text(log);
  std::filesystem::remove(log);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

// summary.json's figures by key, but those of the wall clock, the memory
// measured (bytes_per_particle: the process's peak RSS), the thread count,
// the checkpoint and the keys in `also_skip`.
inline std::map<std::string, std::string> summary_figures(const std::filesystem::path& run,
                                                          const std::vector<std::string>& also_skip = {}) {
  std::map<std::string, std::string> m;
  std::istringstream in(read_text(run / "summary.json"));
  for (std::string line; std::getline(in, line);) {
    const auto q = line.find("\": ");
    if (q == std::string::npos) continue;
    const auto key = line.substr(line.find('"') + 1, q - line.find('"') - 1);
    if (key == "wall_seconds" || key.find("per_second") != std::string::npos || key == "heartbeat" ||
        key == "step_seconds" || key == "step_ns_per_particle" || key == "checkpoint" || key == "threads" ||
        key == "bytes_per_particle" || std::find(also_skip.begin(), also_skip.end(), key) != also_skip.end())
      continue;
    m[key] = line.substr(q + 3);
  }
  return m;
}

// The same output files in both run folders, byte for byte (the log, the
// summary and the checkpoints aside); returns how many were compared.
inline std::size_t expect_same_files(const std::filesystem::path& a, const std::filesystem::path& b) {
  namespace fs = std::filesystem;
  std::size_t n = 0;
  for (const auto& e : fs::recursive_directory_iterator(a)) {
    if (!e.is_regular_file()) continue;
    const auto rel = fs::relative(e.path(), a);
    const auto name = rel.string();
    if (name == "damsph.log" || name == "summary.json" || name.rfind("checkpoints", 0) == 0) continue;
    EXPECT_TRUE(fs::exists(b / rel)) << name << " missing in " << b;
    EXPECT_TRUE(read_text(e.path()) == read_text(b / rel)) << name << " differs in " << b;
    ++n;
  }
  for (const auto& e : fs::recursive_directory_iterator(b)) {
    const auto rel = fs::relative(e.path(), b);
    if (e.is_regular_file() && rel.string().rfind("checkpoints", 0) != 0) {
      EXPECT_TRUE(fs::exists(a / rel)) << rel << " only in " << b;
    }
  }
  return n;
}

inline CaseConfig case_from_text(const std::string& text, const std::vector<std::string>& sets = {}) {
  static int counter = 0;
  const auto dir = temp_dir("case");
  const auto file = write_text(dir / ("case" + std::to_string(counter++) + ".toml"), text);
  return read_case(file.string(), sets);
}

// A 2D tank 0.5 m x 0.3 m of still water 0.2 m deep, dx = 0.01 m, 1 s.
inline const char* still_water_2d_case() {
  return R"(
[case]
name = "still2d"
dimension = 2
[tank]
min = [0.0, 0.0]
max = [0.5, 0.3]
[[fluid]]
min = [0.0, 0.0]
max = [0.5, 0.2]
[particles]
dx = 0.01
[time]
end = 1.0
)";
}

// A 2D flume 0.6 m x 0.3 m at dx = 0.01 m: a 0.15 m column held by a gate
// that lifts at 2 m/s after 5 ms, 5 cm of still water downstream and, with
// `floating_block`, a block of density 500 floating on it. `more` is appended
// (probes, gauges, [output]).
inline std::string gate_case(const std::string& name, const std::string& integrator, const std::string& walls,
                             double end, bool floating_block, const std::string& more = "") {
  const std::string block = !floating_block ? "" : R"([[obstacle]]
name = "block"
shape = "box"
min = [0.35, 0.04]
max = [0.41, 0.08]
floating = true
density = 500
)";
  return R"([case]
name = ")" +
         name + R"("
dimension = 2
[tank]
min = [0.0, 0.0]
max = [0.6, 0.3]
[[fluid]]
min = [0.0, 0.0]
max = [0.15, 0.15]
[[fluid]]
min = [0.17, 0.0]
max = [0.6, 0.05]
[[obstacle]]
name = "gate"
shape = "box"
min = [0.15, 0.0]
max = [0.17, 0.3]
motion = [[0.0, 0.0, 0.0], [0.005, 0.0, 0.0], [0.105, 0.0, 0.2]]
)" + block +
         R"([particles]
dx = 0.01
[boundary]
model = ")" +
         walls + R"("
[time]
end = )" +
         std::to_string(end) + R"(
integrator = ")" +
         integrator + R"("
)" + more;
}

}  // namespace damsph::test
