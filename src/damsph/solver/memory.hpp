// How much memory a case needs, estimated from the case alone (no particle
// is allocated), and the refusal of a case that does not fit.
#pragma once

#include <cstddef>
#include <optional>

#include "damsph/case/case_config.hpp"

namespace damsph {

struct MemoryEstimate {
  double fluid = 0, boundary = 0;  // particles (fluid from the water's volume, obstacles not carved out)
  double bytes_per_particle = 0;   // the registry's fields for the case's options + neighbour search
  double bytes = 0;                // peak: particles, set-up buffers or a frame, and the cell list
  double particles() const { return fluid + boundary; }
};

MemoryEstimate estimate_memory(const CaseConfig& c);

// Memory this process may still take, bytes: /proc/meminfo's MemAvailable,
// lowered to the cgroup's memory.max - memory.current when that is set;
// nullopt when neither can be read.
std::optional<double> available_memory();

// "N particles, X GiB" for `damsph check`.
std::string describe(const MemoryEstimate& m);

// Throws CaseError (key particles.dx) when the estimate exceeds the
// available memory, before anything large is allocated.
void require_memory(const CaseConfig& c);

}  // namespace damsph
