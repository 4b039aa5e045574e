// The run's output files, one writer each: series.csv, forces.csv with
// bodies.csv, probes.csv, sensors.csv (and sensors_filtered.csv), gauges.csv,
// profiles/ and the frames. Writers only
// read the simulation (see Simulation::boundary_forces). Every CSV is
// written row by row and flushed; its length in bytes is what a checkpoint
// records, so a resumed run cuts the file back to it and appends.
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "damsph/io/vtu.hpp"
#include "damsph/output/water_level.hpp"
#include "damsph/solver/simulation.hpp"

namespace damsph {

class CsvFile {
 public:
  // A new file with its header line(s).
  void create(const std::filesystem::path& p, const std::string& header);
  // An existing file cut back to `length` bytes, appended to from there.
  void resume(const std::filesystem::path& p, std::uint64_t length);
  void append(const std::string& rows);
  bool is_open() const { return f_.is_open(); }
  std::uint64_t length() const { return length_; }

 private:
  std::filesystem::path path_;
  std::ofstream f_;
  std::uint64_t length_ = 0;
};

// The files of frame k relative to the run folder, as frames.pvd lists
// them: frames/fluid_NNNNN.vtu (block "fluid") and frames/walls_NNNNN.vtu
// (block "walls", the tank and every obstacle); written in `pieces` > 1
// pieces (one per MPI rank), the parallel sets frames/fluid_NNNNN.pvtu and
// frames/walls_NNNNN.pvtu, whose piece r is frames/fluid_NNNNN_pR.vtu.
std::vector<PvdPart> frame_parts(std::size_t k, std::size_t pieces = 1);
// The parts of frame k as the run folder holds them (a run resumed on
// another rank count has frames of both forms): the parallel sets where the
// fluid's .pvtu is there, else the plain files.
std::vector<PvdPart> frame_parts_on_disk(const std::filesystem::path& out, std::size_t k);
// Every file of frames k and later in the run folder (both forms, their
// pieces and any temporary a kill left), for a resumed run to remove.
std::vector<std::filesystem::path> frame_files_from(const std::filesystem::path& out, std::size_t k);

// This rank's piece of both parts of frame k, on every rank of a run on
// several ranks: `piece` of the whole store, or decomposed this rank's own
// part; the first rank's RunWriters::frame then lists the pieces.
template <int Dim>
void write_frame_pieces(Simulation<Dim>& sim, const std::filesystem::path& out, std::size_t k, VtuPiece piece);

// The CSV files of a run and their checkpointed lengths (0: not written).
struct CsvLengths {
  std::uint64_t series = 0, forces = 0, bodies = 0, probes = 0, gauges = 0, sensors = 0;
};

template <int Dim>
class RunWriters {
 public:
  // Fresh files (resume == nullptr) or the files of a run being resumed.
  RunWriters(const CaseConfig& c, const std::filesystem::path& out, const CsvLengths* resume,
             const std::vector<double>& frame_times);

  // A row of series.csv from the fluid totals `e` (fluid_totals(sim)).
  void series(const Simulation<Dim>& sim, const StepInfo& last, const FluidTotals& e);
  // Rows of forces.csv from `loads` (sim.body_loads()), and of bodies.csv
  // with floating bodies.
  void loads(const Simulation<Dim>& sim, const std::vector<BodyLoad>& loads);
  void probes(Simulation<Dim>& sim);
  void gauges(const Simulation<Dim>& sim);
  void sensors(Simulation<Dim>& sim);
  // sensors_filtered.csv anew from the whole of sensors.csv (with
  // output.sensor_lowpass_hz > 0), at the end of every session.
  void filtered_sensors();
  // Profiles whose time has come; returns the next profile index.
  std::uint32_t profiles(const Simulation<Dim>& sim, std::uint32_t next);
  // Frame number frame_times().size(): both files, or with `pieces` > 1 the
  // .pvtu of each part (its pieces written before, by write_frame_pieces),
  // then the .pvd.
  void frame(Simulation<Dim>& sim, std::size_t pieces = 1);

  CsvLengths lengths() const;
  const std::vector<double>& frame_times() const { return frame_times_; }

 private:
  const WaterLevel<Dim>& level(const Simulation<Dim>& sim);

  const CaseConfig& c_;
  std::filesystem::path out_;
  CsvFile series_, forces_, bodies_, probes_, gauges_, sensors_;
  std::vector<Vec<Dim>> probe_points_;
  PvdSeries pvd_;
  std::vector<double> frame_times_;
  std::optional<WaterLevel<Dim>> level_;
  long level_step_ = -1;
};

extern template class RunWriters<2>;
extern template class RunWriters<3>;

}  // namespace damsph
