// ParaView output: VTK XML UnstructuredGrid files (.vtu, raw appended
// binary, one vertex cell per particle) and the .pvd series that indexes
// them. Fields come from the particle registry (those marked output).
// 2D cases are written in the x-z plane (y = 0), matching z up in 3D.
// A frame is two files, the fluid and the walls, listed in the .pvd as two
// named parts of one timestep, so ParaView opens them as a two-block
// multiblock and each can be shown on its own.
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "damsph/core/particles.hpp"

namespace damsph {

// Which particles a file holds: every one, the fluid, or the walls (tank
// and obstacles, kind != fluid).
enum class ParticleSet { All, Fluid, Walls };

// Writes the particles of `which` to `path` (via a temporary name and a
// rename, so a reader never sees half a file), streaming the arrays through
// a small buffer and picking the particles as it goes: memory use does not
// grow with the particle count.
template <int Dim>
void write_vtu(const std::filesystem::path& path, const Particles<Dim>& P, double time,
               ParticleSet which = ParticleSet::All);

// One file of a frame: its block name in ParaView and its path relative to
// the .pvd.
struct PvdPart {
  std::string name, file;
};

// Keeps the list of frames and rewrites the .pvd after every frame, so the
// series is valid even if the run stops.
class PvdSeries {
 public:
  explicit PvdSeries(std::filesystem::path pvd) : pvd_(std::move(pvd)) {}
  void add(double time, std::vector<PvdPart> parts);

 private:
  std::filesystem::path pvd_;
  std::vector<std::pair<double, std::vector<PvdPart>>> frames_;
};

}  // namespace damsph
