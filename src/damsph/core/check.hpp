// Invariant checks for debugging: DAMSPH_CHECK(cond, message) throws
// std::logic_error naming the file, line, condition and message when cond is
// false. They are compiled in only with -DDAMSPH_CHECKS=ON or in a Debug
// build (CMake defines DAMSPH_CHECKS), so a release run pays nothing; they
// guard invariants whose breaking would otherwise give wrong numbers
// silently. A check that needs a loop goes inside `if constexpr
// (checks_enabled)`, so it is still compiled (and kept correct) when off.
// The message is built only when the check fails.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>

namespace damsph {

#ifdef DAMSPH_CHECKS
inline constexpr bool checks_enabled = true;
#else
inline constexpr bool checks_enabled = false;
#endif

[[noreturn]] inline void check_failed(const char* cond, std::string_view message, const char* file, int line) {
  throw std::logic_error(std::string(file) + ":" + std::to_string(line) +
                         ": invariant broken: " + std::string(message) + " (" + cond + ")");
}

}  // namespace damsph

#ifdef DAMSPH_CHECKS
#define DAMSPH_CHECK(cond, message) ((cond) ? void(0) : ::damsph::check_failed(#cond, (message), __FILE__, __LINE__))
#else
// Unevaluated: names used only by checks do not become "unused".
#define DAMSPH_CHECK(cond, message) ((void)sizeof(!(cond)))
#endif
