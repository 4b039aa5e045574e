#include "damsph/core/version.hpp"

#include <fmt/format.h>

// Set by CMake (cmake/version.cmake); the fallbacks keep a hand build working.
#ifndef DAMSPH_VERSION
#define DAMSPH_VERSION "0.0.0"
#endif
#ifndef DAMSPH_GIT_COMMIT
#define DAMSPH_GIT_COMMIT "unknown"
#endif
#ifndef DAMSPH_BUILD_TYPE
#define DAMSPH_BUILD_TYPE "unknown"
#endif

namespace damsph {

std::string damsph_version() { return DAMSPH_VERSION; }
std::string damsph_git_commit() { return DAMSPH_GIT_COMMIT; }
std::string damsph_build_type() { return DAMSPH_BUILD_TYPE; }

std::string version_text() {
  return fmt::format("damsph {} (commit {}, {})", damsph_version(), damsph_git_commit(), damsph_build_type());
}

}  // namespace damsph
