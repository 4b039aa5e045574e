// ParaView output: VTK XML UnstructuredGrid files (.vtu, raw appended
// binary, one vertex cell per particle) and the .pvd series that indexes
// them. Fields come from the particle registry (those marked output).
// 2D cases are written in the x-z plane (y = 0), matching z up in 3D.
// A frame is two files, the fluid and the walls, listed in the .pvd as two
// named parts of one timestep, so ParaView opens them as a two-block
// multiblock and each can be shown on its own. On several MPI ranks each
// part is a parallel set: a .pvtu that lists one .vtu piece per rank, each
// rank writing its own piece.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "damsph/core/particles.hpp"

namespace damsph {

// Which particles a file holds: every one, the fluid, or the walls (tank
// and obstacles, kind != fluid).
enum class ParticleSet { All, Fluid, Walls };

// Piece `index` of `count`: the particles of a set split into `count` runs
// of the store order, as even as whole particles allow (piece k holds the
// set's members floor(k m / count) to floor((k + 1) m / count) - 1 of m).
// The pieces joined in index order are the whole set in the same order.
struct VtuPiece {
  std::size_t index = 0, count = 1;
};

// Writes the particles of `which` (or one piece of them) to `path` (via a
// temporary name and a rename, so a reader never sees half a file),
// streaming the arrays through a small buffer and picking the particles as
// it goes: memory use does not grow with the particle count. `skip` (empty,
// or one flag a particle) leaves the flagged particles out of the set.
template <int Dim>
void write_vtu(const std::filesystem::path& path, const Particles<Dim>& P, double time,
               ParticleSet which = ParticleSet::All, VtuPiece piece = {}, std::span<const std::uint8_t> skip = {});

// The parallel file (.pvtu) of a set written as pieces: the arrays' names,
// types and components (those write_vtu writes for this store) and the
// pieces' files, relative to the .pvtu's folder, in piece order.
template <int Dim>
void write_pvtu(const std::filesystem::path& path, const Particles<Dim>& P, const std::vector<std::string>& pieces);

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
