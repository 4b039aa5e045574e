// File helpers shared by the writers: every file is written whole to a
// temporary name and renamed, so a reader (or a crash) never sees half a file.
#pragma once

#include <filesystem>
#include <string>

namespace damsph {

void write_file_atomic(const std::filesystem::path& path, const std::string& content);

// The whole file as text ("" if it cannot be read).
std::string read_text(const std::filesystem::path& p);

// A top-level scalar of a JSON document such as summary.json (the string's
// text or the number's digits; "" when absent or the text is not JSON).
std::string summary_field(const std::string& json, const std::string& key);

}  // namespace damsph
