#pragma once
// What built this binary: the project version, the git commit of the source
// tree at configure time ("unknown" outside git) and the CMake build type.
#include <string>

namespace damsph {

std::string damsph_version();
std::string damsph_git_commit();
std::string damsph_build_type();
// The `damsph --version` text: "damsph 0.1.0 (commit abc1234, Release)".
std::string version_text();

}  // namespace damsph
