// ParaView output: VTK XML UnstructuredGrid frames (.vtu, raw appended
// binary, one vertex cell per particle) and the .pvd series that indexes
// them. Fields come from the particle registry (those marked output).
// 2D cases are written in the x-z plane (y = 0), matching z up in 3D.
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "damsph/core/particles.hpp"

namespace damsph {

// Writes one frame to `path` (via a temporary name and a rename, so a reader
// never sees half a file), streaming the arrays: memory use does not grow
// with the particle count.
template <int Dim>
void write_vtu(const std::filesystem::path& path, const Particles<Dim>& P, double time);

// Keeps the list of frames and rewrites the .pvd after every frame, so the
// series is valid even if the run stops.
class PvdSeries {
 public:
  explicit PvdSeries(std::filesystem::path pvd) : pvd_(std::move(pvd)) {}
  void add(double time, const std::string& relative_file);

 private:
  std::filesystem::path pvd_;
  std::vector<std::pair<double, std::string>> frames_;
};

}  // namespace damsph
