#include "damsph/output/writers.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>
#include <system_error>

#include "damsph/io/files.hpp"
#include "damsph/solver/run.hpp"

namespace damsph {

namespace fs = std::filesystem;

void CsvFile::create(const fs::path& p, const std::string& header) {
  path_ = p;
  f_.open(p, std::ios::binary | std::ios::trunc);
  if (!f_) throw OutputError(fmt::format("cannot write '{}'", p.string()));
  length_ = 0;
  append(header);
}

void CsvFile::resume(const fs::path& p, std::uint64_t length) {
  path_ = p;
  std::error_code ec;
  const auto size = fs::file_size(p, ec);
  if (ec || size < length)
    throw OutputError(
        fmt::format("'{}' is shorter than its checkpoint says ({} bytes, expected at least {}); "
                    "the run folder was changed",
                    p.string(), ec ? 0 : size, length));
  fs::resize_file(p, length, ec);
  if (ec) throw OutputError(fmt::format("cannot cut '{}' back to its checkpoint: {}", p.string(), ec.message()));
  f_.open(p, std::ios::binary | std::ios::app);
  if (!f_) throw OutputError(fmt::format("cannot append to '{}'", p.string()));
  length_ = length;
}

void CsvFile::append(const std::string& rows) {
  f_ << rows;
  f_.flush();
  if (!f_) throw OutputError(fmt::format("cannot write '{}' (disk full?)", path_.string()));
  length_ += rows.size();
}

namespace {
constexpr const char* frame_blocks[] = {"fluid", "walls"};

std::string piece_file(const char* block, std::size_t k, std::size_t r) {
  return fmt::format("{}_{:05d}_p{}.vtu", block, k, r);
}

// The frame number of a file in frames/ ("fluid_00012.vtu",
// "walls_00012_p3.vtu", "fluid_00012.pvtu.tmp"), or none.
std::optional<std::size_t> frame_number(const std::string& name) {
  for (const char* block : frame_blocks) {
    const std::string prefix = std::string(block) + "_";
    if (name.rfind(prefix, 0) != 0) continue;
    std::size_t i = prefix.size(), k = 0;
    if (i >= name.size() || !std::isdigit(static_cast<unsigned char>(name[i]))) return std::nullopt;
    for (; i < name.size() && std::isdigit(static_cast<unsigned char>(name[i])); ++i)
      k = k * 10 + static_cast<std::size_t>(name[i] - '0');
    if (i < name.size() && (name[i] == '.' || name[i] == '_')) return k;
  }
  return std::nullopt;
}
}  // namespace

std::vector<PvdPart> frame_parts(std::size_t k, std::size_t pieces) {
  const char* ext = pieces > 1 ? "pvtu" : "vtu";
  std::vector<PvdPart> parts;
  for (const char* block : frame_blocks) parts.push_back({block, fmt::format("frames/{}_{:05d}.{}", block, k, ext)});
  return parts;
}

std::vector<PvdPart> frame_parts_on_disk(const fs::path& out, std::size_t k) {
  auto parallel = frame_parts(k, 2);
  return fs::is_regular_file(out / parallel[0].file) ? parallel : frame_parts(k);
}

std::vector<fs::path> frame_files_from(const fs::path& out, std::size_t k) {
  std::vector<fs::path> files;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(out / "frames", ec)) {
    const auto n = frame_number(e.path().filename().string());
    if (n && *n >= k) files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

template <int Dim>
void write_frame_pieces(Simulation<Dim>& sim, const fs::path& out, std::size_t k, VtuPiece piece) {
  const fs::path dir = out / "frames";
  // A rank's part (decomposed) is its piece whole; the whole store is split.
  const VtuPiece split = sim.holds_part() ? VtuPiece{} : piece;
  sim.with_wall_state([&](std::span<const std::uint8_t> skip) {
    write_vtu<Dim>(dir / piece_file("fluid", k, piece.index), sim.particles(), sim.time(), ParticleSet::Fluid, split,
                   skip);
    write_vtu<Dim>(dir / piece_file("walls", k, piece.index), sim.particles(), sim.time(), ParticleSet::Walls, split,
                   skip);
  });
}

template void write_frame_pieces<2>(Simulation<2>&, const fs::path&, std::size_t, VtuPiece);
template void write_frame_pieces<3>(Simulation<3>&, const fs::path&, std::size_t, VtuPiece);

template <int Dim>
RunWriters<Dim>::RunWriters(const CaseConfig& c, const fs::path& out, const CsvLengths* resume,
                            const std::vector<double>& frame_times)
    : c_(c), out_(out), pvd_(out / "frames.pvd") {
  // The frame series as checkpointed (frames written after it are written
  // again). Its files must be there, checked before any CSV is cut back: a
  // folder whose frames were removed or are laid out otherwise would get a
  // series naming missing files.
  for (std::size_t k = 0; k < frame_times.size(); ++k)
    for (const auto& part : frame_parts_on_disk(out, k))
      if (!fs::is_regular_file(out / part.file))
        throw OutputError(fmt::format("'{}' is missing; the checkpoint lists {} frames (the run folder was changed)",
                                      (out / part.file).string(), frame_times.size()));
  for (const auto& pc : c.probes) {
    Vec<Dim> x;
    for (int d = 0; d < Dim; ++d) x[d] = pc.at[static_cast<std::size_t>(d)];
    probe_points_.push_back(x);
  }
  const bool floating = std::any_of(c.obstacles.begin(), c.obstacles.end(), [](const auto& o) { return o.floating; });
  auto open = [&](CsvFile& f, const char* name, const std::string& header, std::uint64_t length) {
    if (resume)
      f.resume(out / name, length);
    else
      f.create(out / name, header);
  };
  // Units in every header; 2D quantities are per metre of width (a moment
  // per metre is N m / m = N).
  const bool two_d = Dim == 2;
  const std::string J = two_d ? "J_per_m" : "J", F = two_d ? "N_per_m" : "N", M = two_d ? "N" : "N_m";
  open(series_, "series.csv",
       fmt::format("time_s,dt_s,kinetic_energy_{0},potential_energy_{0},thermal_energy_{0},total_energy_{0},"
                   "total_mass_{1},fluid_particles,boundary_particles,outflow,leaked,max_speed_m_per_s,dt_limit,"
                   "density_removed\n",
                   J, two_d ? "kg_per_m" : "kg"),
       resume ? resume->series : 0);
  open(forces_, "forces.csv", fmt::format("time_s,obstacle,Fx_{0},Fy_{0},Fz_{0},Mx_{1},My_{1},Mz_{1}\n", F, M),
       resume ? resume->forces : 0);
  if (floating)
    open(bodies_, "bodies.csv",
         "time_s,obstacle,x_m,y_m,z_m,vx_m_per_s,vy_m_per_s,vz_m_per_s,wx_rad_per_s,wy_rad_per_s,wz_rad_per_s,"
         "angle_deg\n",
         resume ? resume->bodies : 0);
  if (!c.probes.empty())
    open(probes_, "probes.csv", "time_s,probe,vx_m_per_s,vy_m_per_s,vz_m_per_s,p_Pa,fraction,wet\n",
         resume ? resume->probes : 0);
  if (!c.gauges.empty()) open(gauges_, "gauges.csv", gauge_header(c), resume ? resume->gauges : 0);
  if (!c.sensors.empty()) {
    std::string header = "time_s";
    for (const auto& q : c.sensors) header += "," + q.name + "_Pa";
    open(sensors_, "sensors.csv", header + "\n", resume ? resume->sensors : 0);
  }
  for (std::size_t k = 0; k < frame_times.size(); ++k) {
    pvd_.add(frame_times[k], frame_parts_on_disk(out, k));
    frame_times_.push_back(frame_times[k]);
  }
}

template <int Dim>
CsvLengths RunWriters<Dim>::lengths() const {
  return {series_.length(), forces_.length(), bodies_.length(), probes_.length(), gauges_.length(), sensors_.length()};
}

template <int Dim>
void RunWriters<Dim>::series(const Simulation<Dim>& sim, const StepInfo& last, const FluidTotals& e) {
  const double th = sim.thermal_energy();
  series_.append(fmt::format("{:.9g},{:.6g},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{},{},{},{},{:.6g},{},{}\n",
                             sim.time(), last.dt, e.kinetic, e.potential, th, e.kinetic + e.potential + th, e.mass,
                             e.fluid, e.boundary, sim.outflow_count(), sim.leaked_count(), e.max_speed,
                             last.limit == DtLimit::Force ? "force" : "viscous", sim.density_removed_count()));
}

template <int Dim>
void RunWriters<Dim>::loads(const Simulation<Dim>& sim, const std::vector<BodyLoad>& loads) {
  std::string rows;
  for (std::size_t k = 0; k < loads.size(); ++k) {
    const auto& L = loads[k];
    rows += fmt::format("{:.9g},{},{:.8g},{:.8g},{:.8g},{:.8g},{:.8g},{:.8g}\n", sim.time(),
                        k == 0 ? std::string("tank") : c_.obstacles[k - 1].name, L.force[0], L.force[1], L.force[2],
                        L.moment[0], L.moment[1], L.moment[2]);
  }
  forces_.append(rows);
  if (!bodies_.is_open()) return;
  rows.clear();
  for (const auto& B : sim.floating_bodies()) {
    std::array<double, 3> x{}, v{}, w{};
    x[0] = B.com[0];
    x[2] = B.com[Dim - 1];
    v[0] = B.vel[0];
    v[2] = B.vel[Dim - 1];
    double angle = 0;
    if constexpr (Dim == 3) {
      x[1] = B.com[1];
      v[1] = B.vel[1];
      w = B.omega;
      angle = std::acos(std::clamp((B.rot[0] + B.rot[4] + B.rot[8] - 1) / 2, -1.0, 1.0));
    } else {
      w[1] = B.omega[0];
      angle = B.angle;
    }
    rows += fmt::format("{:.9g},{},{:.9g},{:.9g},{:.9g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g}\n", sim.time(),
                        c_.obstacles[B.obstacle].name, x[0], x[1], x[2], v[0], v[1], v[2], w[0], w[1], w[2],
                        angle * 180 / pi);
  }
  bodies_.append(rows);
}

template <int Dim>
void RunWriters<Dim>::probes(Simulation<Dim>& sim) {
  if (probe_points_.empty()) return;
  const auto samples = sim.probe(probe_points_);
  std::string rows;
  for (std::size_t q = 0; q < samples.size(); ++q) {
    const auto& S = samples[q];
    // Dry: too little water around the point for an interpolated value.
    const bool wet = S.fraction >= 0.5;
    rows +=
        fmt::format("{:.9g},{},{:.6g},{:.6g},{:.6g},{:.8g},{:.4f},{}\n", sim.time(), c_.probes[q].name, S.velocity[0],
                    Dim == 3 ? S.velocity[1] : 0.0, S.velocity[Dim - 1], S.pressure, S.fraction, wet ? 1 : 0);
  }
  probes_.append(rows);
}

// One snapshot of the fluid per step that needs one (gauges and profiles share it).
template <int Dim>
const WaterLevel<Dim>& RunWriters<Dim>::level(const Simulation<Dim>& sim) {
  if (!level_) level_.emplace(c_);
  if (level_step_ != sim.steps()) level_->update(sim.particles());
  level_step_ = sim.steps();
  return *level_;
}

template <int Dim>
void RunWriters<Dim>::gauges(const Simulation<Dim>& sim) {
  if (gauges_.is_open()) gauges_.append(gauge_row(level(sim), c_, sim.time()));
}

template <int Dim>
void RunWriters<Dim>::sensors(Simulation<Dim>& sim) {
  if (!sensors_.is_open()) return;
  std::string row = fmt::format("{:.9g}", sim.time());
  for (const Real p : sim.sensor_pressures()) row += fmt::format(",{:.8g}", p);
  sensors_.append(row + "\n");
}

template <int Dim>
void RunWriters<Dim>::filtered_sensors() {
  const Real fc = c_.output.sensor_lowpass_hz;
  if (!sensors_.is_open() || fc <= 0) return;
  std::istringstream in(read_text(out_ / "sensors.csv"));
  std::string line;
  std::getline(in, line);  // the header
  const std::size_t n = c_.sensors.size();
  std::vector<double> t;
  std::vector<std::vector<double>> y(n);
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::istringstream row(line);
    std::string cell;
    std::getline(row, cell, ',');
    t.push_back(std::stod(cell));
    for (std::size_t q = 0; q < n; ++q) {
      std::getline(row, cell, ',');
      y[q].push_back(std::stod(cell));
    }
  }
  // Zero-phase: a first-order low-pass run forwards, then backwards, with
  // the gain of each row's own time step (rows need not be evenly spaced).
  const std::size_t m = t.size();
  std::vector<double> a(m, 0);
  for (std::size_t k = 1; k < m; ++k) a[k] = std::exp(-2 * pi * fc * (t[k] - t[k - 1]));
  for (auto& v : y) {
    for (std::size_t k = 1; k < m; ++k) v[k] = a[k] * v[k - 1] + (1 - a[k]) * v[k];
    for (std::size_t k = m - 1; k-- > 0;) v[k] = a[k + 1] * v[k + 1] + (1 - a[k + 1]) * v[k];
  }
  const std::string tag = fmt::format("_Pa_lowpass_{:g}Hz", fc);
  std::string text = "time_s";
  for (const auto& q : c_.sensors) text += "," + q.name + tag;
  text += "\n";
  for (std::size_t k = 0; k < m; ++k) {
    text += fmt::format("{:.9g}", t[k]);
    for (std::size_t q = 0; q < n; ++q) text += fmt::format(",{:.8g}", y[q][k]);
    text += "\n";
  }
  write_file_atomic(out_ / "sensors_filtered.csv", text);
}

template <int Dim>
std::uint32_t RunWriters<Dim>::profiles(const Simulation<Dim>& sim, std::uint32_t next) {
  const auto& times = c_.output.profile_times;
  while (next < times.size() && sim.time() >= times[next] - 1e-12) {
    fs::create_directories(out_ / "profiles");
    write_file_atomic(out_ / "profiles" / fmt::format("profile_{:02d}.csv", next),
                      profile_csv(level(sim), c_, sim.time()));
    ++next;
  }
  return next;
}

template <int Dim>
void RunWriters<Dim>::frame(Simulation<Dim>& sim, std::size_t pieces) {
  const std::size_t k = frame_times_.size();
  auto parts = frame_parts(k, pieces);
  if (pieces > 1) {
    for (std::size_t b = 0; b < parts.size(); ++b) {
      std::vector<std::string> files;
      for (std::size_t r = 0; r < pieces; ++r) files.push_back(piece_file(frame_blocks[b], k, r));
      write_pvtu<Dim>(out_ / parts[b].file, sim.particles(), files);
    }
  } else {
    sim.with_wall_state([&](std::span<const std::uint8_t>) {
      write_vtu<Dim>(out_ / parts[0].file, sim.particles(), sim.time(), ParticleSet::Fluid);
      write_vtu<Dim>(out_ / parts[1].file, sim.particles(), sim.time(), ParticleSet::Walls);
    });
  }
  pvd_.add(sim.time(), std::move(parts));
  frame_times_.push_back(sim.time());
}

template class RunWriters<2>;
template class RunWriters<3>;

}  // namespace damsph
