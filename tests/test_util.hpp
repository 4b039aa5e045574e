// Helpers shared by the tests: temporary case files, repository paths, files
// read whole and shell command lines.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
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

// summary.json's figures by key, but those of the wall clock (every
// `*_seconds`, the rates and the ranks' imbalance), the memory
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
    const bool clock = key.ends_with("_seconds") || key.find("per_second") != std::string::npos ||
                       key == "step_ns_per_particle" || key == "rate_imbalance" || key == "heartbeat";
    if (clock || key == "checkpoint" || key == "threads" || key == "bytes_per_particle" ||
        std::find(also_skip.begin(), also_skip.end(), key) != also_skip.end())
      continue;
    m[key] = line.substr(q + 3);
  }
  return m;
}

// The value of attribute `key` in the XML element text `tag` ("" if none).
inline std::string xml_attribute(const std::string& tag, const std::string& key) {
  const auto k = tag.find(" " + key + "=\"");
  if (k == std::string::npos) return "";
  const auto v = k + key.size() + 3;
  return tag.substr(v, tag.find('"', v) - v);
}

// Every XML element `<name ...>` of `text`, as the text of its start tag.
inline std::vector<std::string> xml_tags(const std::string& text, const std::string& name) {
  std::vector<std::string> tags;
  const std::string open = "<" + name + " ";
  const auto end = text.find("<AppendedData");  // the raw bytes after it are no XML
  for (auto p = text.find(open); p != std::string::npos && p < end; p = text.find(open, p + 1))
    tags.push_back(text.substr(p, text.find('>', p) - p));
  return tags;
}

// A frame part as damsph writes it (a .vtu with raw appended arrays, or a
// .pvtu whose pieces are such files), read without VTK: its time and each
// point array's bytes (positions as "Points"), the pieces' arrays joined
// in piece order. The cell arrays are left out: a piece numbers its own.
struct FramePart {
  std::string time;
  std::map<std::string, std::string> arrays;
};

inline FramePart read_frame_part(const std::filesystem::path& file) {
  const std::string text = read_text(file);
  FramePart part;
  if (file.extension() == ".pvtu") {
    for (const auto& tag : xml_tags(text, "Piece")) {
      const FramePart piece = read_frame_part(file.parent_path() / xml_attribute(tag, "Source"));
      part.time = piece.time;
      for (const auto& [name, bytes] : piece.arrays) part.arrays[name] += bytes;
    }
    return part;
  }
  const auto t = text.find("Name=\"TimeValue\"");
  if (t != std::string::npos) part.time = text.substr(text.find('>', t) + 1, text.find('<', t) - text.find('>', t) - 1);
  const auto data = text.find("<AppendedData encoding=\"raw\">");
  if (data == std::string::npos) return part;
  const auto start = text.find('_', data) + 1;
  for (const auto& tag : xml_tags(text, "DataArray")) {
    const std::string name = xml_attribute(tag, "Name"), offset = xml_attribute(tag, "offset");
    if (offset.empty() || name == "connectivity" || name == "offsets" || name == "types") continue;
    const auto at = start + std::stoull(offset);
    std::uint64_t bytes = 0;
    if (at + sizeof bytes > text.size()) continue;
    std::memcpy(&bytes, text.data() + at, sizeof bytes);
    part.arrays[name] = text.substr(at + sizeof bytes, bytes);
  }
  return part;
}

// A frame part's particles in id order (every array permuted alike; the
// points' count from "Points", three doubles a point): pieces written by
// the ranks of a decomposed run hold their slabs, in another order than
// one rank's store.
inline FramePart by_id(FramePart part) {
  const auto ids = part.arrays.find("id");
  const auto points = part.arrays.find("Points");
  if (ids == part.arrays.end() || points == part.arrays.end()) return part;
  const std::size_t n = points->second.size() / (3 * sizeof(double));
  if (n == 0 || ids->second.size() != n * sizeof(std::uint32_t)) return part;
  std::vector<std::uint32_t> id(n);
  std::memcpy(id.data(), ids->second.data(), ids->second.size());
  std::vector<std::size_t> order(n);
  for (std::size_t k = 0; k < n; ++k) order[k] = k;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return id[a] < id[b]; });
  for (auto& [name, bytes] : part.arrays) {
    if (bytes.size() % n != 0) continue;
    const std::size_t rec = bytes.size() / n;
    std::string sorted(bytes.size(), '\0');
    for (std::size_t k = 0; k < n; ++k) sorted.replace(k * rec, rec, bytes, order[k] * rec, rec);
    bytes.swap(sorted);
  }
  return part;
}

// The frames of two run folders hold the same particles with the same bits:
// the same timesteps and parts in frames.pvd, each part's time and point
// arrays equal particle by particle (by id), whether a part is one .vtu or
// a .pvtu of pieces (a run on several ranks); returns how many parts were
// compared.
inline std::size_t expect_same_frames(const std::filesystem::path& a, const std::filesystem::path& b) {
  auto series = [](const std::filesystem::path& run) {
    std::vector<std::pair<std::string, std::string>> v;  // (timestep + part name, file)
    for (const auto& tag : xml_tags(read_text(run / "frames.pvd"), "DataSet"))
      v.emplace_back(xml_attribute(tag, "timestep") + " " + xml_attribute(tag, "name"), xml_attribute(tag, "file"));
    return v;
  };
  const auto sa = series(a), sb = series(b);
  EXPECT_EQ(sa.size(), sb.size()) << "frames.pvd of " << a << " and " << b;
  std::size_t n = 0;
  for (std::size_t k = 0; k < std::min(sa.size(), sb.size()); ++k) {
    EXPECT_EQ(sa[k].first, sb[k].first) << "frames.pvd entry " << k;
    const FramePart pa = by_id(read_frame_part(a / sa[k].second)), pb = by_id(read_frame_part(b / sb[k].second));
    EXPECT_FALSE(pa.arrays.empty()) << sa[k].second << " in " << a << " holds no arrays";
    EXPECT_EQ(pa.time, pb.time) << sa[k].second;
    EXPECT_TRUE(pa.arrays == pb.arrays) << sa[k].second << " in " << a << " and " << sb[k].second << " in " << b
                                        << " hold different particles";
    ++n;
  }
  return n;
}

// The same output files in both run folders, byte for byte (the log, the
// summary and the checkpoints aside); returns how many were compared. With
// `frames_by_content` the frames (frames/ and frames.pvd) are compared
// with expect_same_frames instead, for folders whose frames may differ in
// form (one file a part, or pieces) but not in what they hold.
inline std::size_t expect_same_files(const std::filesystem::path& a, const std::filesystem::path& b,
                                     bool frames_by_content = false) {
  namespace fs = std::filesystem;
  std::size_t n = 0;
  auto skipped = [&](const std::string& name) {
    return name == "damsph.log" || name == "summary.json" || name.rfind("checkpoints", 0) == 0 ||
           (frames_by_content && (name == "frames.pvd" || name.rfind("frames", 0) == 0));
  };
  if (frames_by_content) n += expect_same_frames(a, b);
  for (const auto& e : fs::recursive_directory_iterator(a)) {
    if (!e.is_regular_file()) continue;
    const auto rel = fs::relative(e.path(), a);
    const auto name = rel.string();
    if (skipped(name)) continue;
    EXPECT_TRUE(fs::exists(b / rel)) << name << " missing in " << b;
    EXPECT_TRUE(read_text(e.path()) == read_text(b / rel)) << name << " differs in " << b;
    ++n;
  }
  for (const auto& e : fs::recursive_directory_iterator(b)) {
    const auto rel = fs::relative(e.path(), b);
    if (e.is_regular_file() && rel.string().rfind("checkpoints", 0) != 0 &&
        !(frames_by_content && rel.string().rfind("frames", 0) == 0)) {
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
