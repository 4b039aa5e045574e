// File helpers shared by the writers: every file is written whole to a
// temporary name and renamed, so a reader (or a crash) never sees half a file.
#pragma once

#include <filesystem>
#include <string>

namespace damsph {

void write_file_atomic(const std::filesystem::path& path, const std::string& content);

}  // namespace damsph
