#include "damsph/solver/memory.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "damsph/core/particles.hpp"
#include "damsph/geometry/setup.hpp"

namespace damsph {

namespace {

constexpr double gib = 1024.0 * 1024.0 * 1024.0;

double box_volume(const Box& b, int dim) {
  double v = 1;
  for (int d = 0; d < dim; ++d) v *= std::max<Real>(0, b.hi[d] - b.lo[d]);
  return v;
}

Box intersection(const Box& a, const Box& b, int dim) {
  Box r;
  for (int d = 0; d < dim; ++d) {
    r.lo[d] = std::max(a.lo[d], b.lo[d]);
    r.hi[d] = std::max(r.lo[d], std::min(a.hi[d], b.hi[d]));
  }
  return r;
}

// Surface (2D: perimeter) of a box with the given extents.
double box_surface(const std::array<double, 3>& e, int dim) {
  return dim == 2 ? 2 * (e[0] + e[1]) : 2 * (e[0] * e[1] + e[1] * e[2] + e[2] * e[0]);
}

// Bytes per particle: the fields a run registers for these options, the
// cell sort's indices and shifting's work space; `output` receives the
// bytes per particle of the arrays a frame writes.
template <int Dim>
double bytes_per_particle(const CaseConfig& c, double& output) {
  Particles<Dim> P;
  bool moving = false;
  for (const auto& o : c.obstacles) moving = moving || !o.motion.empty() || o.floating;
  if (c.boundary.model == BoundaryKind::Mdbc) P.enable_ghosts();
  if (c.boundary.model == BoundaryKind::Repulsive) P.enable_wall_normals();
  if (moving) P.enable_motion();
  if (c.physics.xsph_epsilon > 0) P.enable_xsph();
  if (c.time.integrator == IntegratorKind::Beeman) P.enable_history();
  if (c.time.integrator == IntegratorKind::PredictorCorrector) P.enable_step_positions();
  output = 0;
  for (const auto& f : P.registry.fields())
    if (f.output)
      std::visit(
          [&](const auto& comps) {
            output +=
                static_cast<double>(comps.size() * sizeof(typename std::decay_t<decltype(*comps.front())>::value_type));
          },
          f.components);
  const double search = 2 * sizeof(std::uint32_t);  // the cell sort's permutation and cell indices
  // Particle shifting's work space, kept between steps (ShiftScratch in
  // physics/shifting.hpp): dr, normal, shift, div; with correct_fields also
  // grad rho, grad v and the two corrections.
  double shifting = 0;
  if (c.physics.shifting.model == ShiftingKind::Fickian) {
    shifting = 3 * Dim + 1;
    if (c.physics.shifting.correct_fields) shifting += 2 * Dim + Dim * Dim + 1;
  }
  return static_cast<double>(P.bytes_per_particle()) + search + shifting * sizeof(Real);
}

template <int Dim>
MemoryEstimate estimate(const CaseConfig& c) {
  const double dx = c.particles.dx;
  const double cell = std::pow(dx, Dim);  // every particle stands for dx^Dim
  const double face_cell = std::pow(dx, Dim - 1);
  const Box& tank = c.tank.interior;
  const int vz = Dim - 1;
  MemoryEstimate m;

  // Water: the blocks (each without the earlier ones it overlaps) and the bed around them.
  for (std::size_t i = 0; i < c.fluid.size(); ++i) {
    double v = box_volume(c.fluid[i].box, Dim);
    for (std::size_t o = 0; o < i; ++o) v -= box_volume(intersection(c.fluid[i].box, c.fluid[o].box, Dim), Dim);
    m.fluid += std::max(0.0, v) / cell;
  }
  if (c.wet_bed_depth > 0) {
    Box bed = tank;
    bed.hi[vz] = bed.lo[vz] + c.wet_bed_depth;
    double v = box_volume(bed, Dim);
    for (const auto& f : c.fluid) v -= box_volume(intersection(bed, f.box, Dim), Dim);
    m.fluid += std::max(0.0, v) / cell;
  }

  // Walls: layers of the fluid's lattice on each closed face (repulsive: one
  // row of surface particles), and a band under each obstacle's surface.
  const bool repulsive = c.boundary.model == BoundaryKind::Repulsive;
  const double wall = repulsive ? 0 : c.boundary.layers * (c.boundary.layout == WallLayout::Staggered ? 0.5 : 1.0) * dx;
  const double per_area =
      repulsive ? 1 / std::pow(c.boundary.spacing_ratio * dx, Dim - 1) : c.boundary.layers / face_cell;
  for (int d = 0; d < Dim; ++d)
    for (int side = 0; side < 2; ++side) {
      if (component(c.tank.open, d)[static_cast<std::size_t>(side)]) continue;
      double area = 1;
      for (int e = 0; e < Dim; ++e)
        if (e != d) area *= tank.hi[e] - tank.lo[e] + 2 * wall;
      m.boundary += area * per_area;
    }
  for (const auto& o : c.obstacles) {
    Vec<Dim> lo, hi;
    obstacle_bounds<Dim>(o, lo, hi);
    std::array<double, 3> e{};
    double vol = 1;
    for (int d = 0; d < Dim; ++d) {
      component(e, d) = hi[d] - lo[d];
      vol *= hi[d] - lo[d];
    }
    double n = box_surface(e, Dim) * per_area;
    // A thin solid is all band: at most its volume at the band's number density.
    if (!repulsive) n = std::min(n, (c.boundary.layout == WallLayout::Staggered ? 2 : 1) * vol / cell);
    m.boundary += n;
  }

  double output = 0;  // bytes per particle of a frame's arrays
  m.bytes_per_particle = bytes_per_particle<Dim>(c, output);
  // On top of the fields, at different times: the set-up's position lists
  // (with vector growth) or a frame's document (its data, then the file text).
  const double extra = std::max(2.0 * Dim * sizeof(Real), 2 * output);
  // The cell list: two start indices (fluid and boundary groups) per cell
  // over the particle domain, cells 2h wide (h in 3D).
  const Box dom = particle_domain<Dim>(c);
  double cells = 2;
  const double width = 2 * c.h / (Dim == 3 ? 2 : 1);  // CellList's default split
  for (int d = 0; d < Dim; ++d) cells *= std::ceil((dom.hi[d] - dom.lo[d]) / width) + 1;
  m.bytes = m.particles() * (m.bytes_per_particle + extra) + cells * sizeof(std::uint32_t);
  return m;
}

std::optional<double> read_number(const std::string& path) {
  std::ifstream f(path);
  std::string s;
  if (!(f >> s) || s == "max") return std::nullopt;
  try {
    return std::stod(s);
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

}  // namespace

MemoryEstimate estimate_memory(const CaseConfig& c) { return c.dimension == 2 ? estimate<2>(c) : estimate<3>(c); }

std::optional<double> available_memory() {
  std::optional<double> avail;
  std::ifstream mi("/proc/meminfo");
  std::string line;
  while (std::getline(mi, line))
    if (line.rfind("MemAvailable:", 0) == 0) {
      std::istringstream in(line.substr(13));
      double kib = 0;
      if (in >> kib) avail = kib * 1024;
    }
  if (const auto limit = read_number("/sys/fs/cgroup/memory.max")) {
    const double left = *limit - read_number("/sys/fs/cgroup/memory.current").value_or(0);
    avail = avail ? std::min(*avail, left) : left;
  }
  return avail;
}

std::string describe(const MemoryEstimate& m) {
  return fmt::format("{:.0f} particles, {:.3g} GiB", m.particles(), m.bytes / gib);
}

void require_memory(const CaseConfig& c) {
  const auto m = estimate_memory(c);
  const auto avail = available_memory();
  if (avail && m.bytes > *avail)
    throw CaseError(c.file, 0, "particles.dx",
                    fmt::format("the case needs about {:.3g} GiB ({:.3g} particles at {:.0f} bytes each, and the "
                                "neighbour search), but only {:.3g} GiB of memory are available (MemAvailable, "
                                "cgroup memory.max); choose a coarser dx",
                                m.bytes / gib, m.particles(), m.bytes_per_particle, *avail / gib));
}

}  // namespace damsph
