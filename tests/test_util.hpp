// Helpers shared by the tests: temporary case files and repository paths.
#pragma once

#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "damsph/case/case_config.hpp"

namespace damsph::test {

inline std::filesystem::path source_dir() { return DAMSPH_SOURCE_DIR; }

inline std::filesystem::path temp_dir(const std::string& name) {
  auto p = std::filesystem::temp_directory_path() /
           ("damsph_test_" + name + "_" + std::to_string(std::random_device{}()));
  std::filesystem::create_directories(p);
  return p;
}

inline std::filesystem::path write_text(const std::filesystem::path& p, const std::string& text) {
  std::ofstream(p) << text;
  return p;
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

}  // namespace damsph::test
