#include "damsph/geometry/setup.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

#include <fmt/format.h>

#include "damsph/physics/boundary/walls.hpp"
#include "damsph/physics/eos.hpp"

namespace damsph {

namespace {
// The first and last lattice index per axis (the third 0 in 2D) of the
// points i * step that cover an obstacle's bounding box, `pad` more each way.
template <int Dim>
std::pair<std::array<long, 3>, std::array<long, 3>> lattice_range(const ObstacleConfig& o, Real step, long pad) {
  Vec<Dim> lo, hi;
  obstacle_bounds<Dim>(o, lo, hi);
  std::array<long, 3> i0{0, 0, 0}, i1{0, 0, 0};
  for (int d = 0; d < Dim; ++d) {
    component(i0, d) = static_cast<long>(std::floor(lo[d] / step)) - pad;
    component(i1, d) = static_cast<long>(std::ceil(hi[d] / step)) + pad;
  }
  return {i0, i1};
}

template <int Dim>
bool inside(const Box& b, const Vec<Dim>& x) {
  for (int d = 0; d < Dim; ++d)
    if (x[d] < b.lo[d] || x[d] > b.hi[d]) return false;
  return true;
}

// Points binned in cubes of side `cell`, for the near-point queries of the
// surface sampling (deterministic: insertion order within a cell).
template <int Dim>
class PointHash {
 public:
  explicit PointHash(Real cell) : cell_(cell) {}
  void insert(const Vec<Dim>& x, std::size_t id) { map_[key(cell_of(x))].push_back(id); }
  template <class F>
  void for_each_near(const Vec<Dim>& x, F&& f) const {
    const auto c = cell_of(x);
    for (long k = (Dim == 3 ? -1 : 0); k <= (Dim == 3 ? 1 : 0); ++k)
      for (long j = -1; j <= 1; ++j)
        for (long i = -1; i <= 1; ++i) {
          std::array<long, 3> o{c[0] + i, c[1] + j, c[2] + k};
          const auto it = map_.find(key(o));
          if (it == map_.end()) continue;
          for (const std::size_t id : it->second) f(id);
        }
  }

 private:
  std::array<long, 3> cell_of(const Vec<Dim>& x) const {
    std::array<long, 3> c{0, 0, 0};
    for (int d = 0; d < Dim; ++d) component(c, d) = static_cast<long>(std::floor(x[d] / cell_));
    return c;
  }
  static std::uint64_t key(const std::array<long, 3>& c) {
    const auto u = [](long v) { return static_cast<std::uint64_t>(v + (1L << 20)) & 0x1FFFFF; };
    return u(c[0]) | (u(c[1]) << 21) | (u(c[2]) << 42);
  }
  Real cell_;
  std::unordered_map<std::uint64_t, std::vector<std::size_t>> map_;
};

template <int Dim>
Vec<Dim> distance_gradient(const ObstacleConfig& o, const Vec<Dim>& x, Real e) {
  Vec<Dim> n;
  for (int d = 0; d < Dim; ++d) {
    Vec<Dim> xp = x, xm = x;
    xp[d] += e;
    xm[d] -= e;
    n[d] = (obstacle_distance<Dim>(o, xp) - obstacle_distance<Dim>(o, xm)) / (2 * e);
  }
  return n;
}

// A 2D box or polygon: the placed vertices (shape frame rotated about the
// pivot, then shifted, as obstacle_distance undoes it), each edge sampled as
// a uniform row with both ends, outward normals from the orientation.
std::vector<SurfacePoint<2>> polygon_surface(const ObstacleConfig& o, Real spacing) {
  std::vector<std::array<Real, 2>> v = o.vertices;
  if (o.shape == ShapeKind::Box) v = {{o.lo[0], o.lo[1]}, {o.hi[0], o.lo[1]}, {o.hi[0], o.hi[1]}, {o.lo[0], o.hi[1]}};
  const Vec<2> pw = obstacle_pivot<2>(o);
  const Vec<2> p{{pw[0] - o.shift[0], pw[1] - o.shift[1]}};
  const Real th = o.rotation_deg * pi / 180, c = std::cos(th), s = std::sin(th);
  std::vector<Vec<2>> w;
  for (const auto& q : v) {
    const Real dx = q[0] - p[0], dy = q[1] - p[1];
    w.push_back(Vec<2>{{pw[0] + c * dx - s * dy, pw[1] + s * dx + c * dy}});
  }
  const Real orient = polygon_area2(v) > 0 ? 1 : -1;  // counter-clockwise: outward is to the right
  std::vector<SurfacePoint<2>> out;
  for (std::size_t i = 0; i < w.size(); ++i) {
    const Vec<2> a = w[i], e = w[(i + 1) % w.size()] - a;
    const Real len = norm(e);
    if (len == 0) continue;
    const long n = std::max(1L, static_cast<long>(std::ceil(len / spacing - 1e-9)));
    const Vec<2> nrm{{orient * e[1] / len, -orient * e[0] / len}};
    for (long k = 0; k <= n; ++k)
      out.push_back({a + e * (static_cast<Real>(k) / static_cast<Real>(n)), nrm, len / static_cast<Real>(n)});
  }
  return out;
}
}  // namespace

template <int Dim>
std::vector<SurfacePoint<Dim>> tank_surface(const TankConfig& tank, Real spacing) {
  const Box& b = tank.interior;
  std::vector<SurfacePoint<Dim>> out;
  for (int d = 0; d < Dim; ++d)
    for (int side = 0; side < 2; ++side) {
      if (component(tank.open, d)[static_cast<std::size_t>(side)]) continue;
      // Grid over the face's tangent axes, edges included.
      std::array<long, 3> cnt{1, 1, 1};
      std::array<Real, 3> step{0, 0, 0};
      Real window = 0;
      for (int e = 0; e < Dim; ++e) {
        if (e == d) continue;
        const Real len = b.hi[e] - b.lo[e];
        const long n = std::max(1L, static_cast<long>(std::ceil(len / spacing - 1e-9)));
        component(cnt, e) = n + 1;
        component(step, e) = len / static_cast<Real>(n);
        window = std::max(window, component(step, e));
      }
      for (long k = 0; k < (Dim == 3 ? cnt[2] : 1); ++k)
        for (long j = 0; j < cnt[1]; ++j)
          for (long i = 0; i < cnt[0]; ++i) {
            const long idx[3] = {i, j, k};
            SurfacePoint<Dim> p{};
            for (int e = 0; e < Dim; ++e)
              p.x[e] =
                  e == d ? (side == 0 ? b.lo[e] : b.hi[e]) : b.lo[e] + static_cast<Real>(idx[e]) * component(step, e);
            p.n[d] = side == 0 ? 1 : -1;
            p.spacing = window;
            out.push_back(p);
          }
    }
  return out;
}

// Window width of level-set samples, over their spacing: wider than the
// spacing, so that several irregularly placed points overlap everywhere.
constexpr Real kLevelSetWindow = 2.0;

template <int Dim>
std::vector<SurfacePoint<Dim>> obstacle_surface(const ObstacleConfig& o, Real spacing) {
  if constexpr (Dim == 2) {
    if (o.shape == ShapeKind::Box || o.shape == ShapeKind::Polygon) return polygon_surface(o, spacing);
  }
  // Candidates: nodes of a lattice of spacing/2 within spacing/2 of the
  // surface (every lattice line that crosses the surface has one), projected
  // onto it along the distance gradient; then a greedy thinning keeps a
  // candidate unless a kept point lies within spacing/2, so neighbouring
  // kept points are at most about one spacing apart.
  const Real c = 0.5 * spacing, e = 1e-3 * spacing;
  const auto [i0, i1] = lattice_range<Dim>(o, c, 2);
  std::vector<SurfacePoint<Dim>> out;
  PointHash<Dim> kept(c);
  for (long k = (Dim == 3 ? i0[2] : 0); k <= (Dim == 3 ? i1[2] : 0); ++k)
    for (long j = i0[1]; j <= i1[1]; ++j)
      for (long i = i0[0]; i <= i1[0]; ++i) {
        const long idx[3] = {i, j, k};
        Vec<Dim> x;
        for (int d = 0; d < Dim; ++d) x[d] = static_cast<Real>(idx[d]) * c;
        if (std::abs(obstacle_distance<Dim>(o, x)) > c) continue;
        for (int it = 0; it < 3; ++it) {
          const Vec<Dim> g = distance_gradient<Dim>(o, x, e);
          const Real gg = dot(g, g);
          if (gg == 0) break;
          x = x - g * (obstacle_distance<Dim>(o, x) / gg);
        }
        bool near = false;
        kept.for_each_near(x, [&](std::size_t q) { near = near || norm(out[q].x - x) < c * (1 - 1e-9); });
        if (near) continue;
        const Vec<Dim> g = distance_gradient<Dim>(o, x, e);
        const Real gn = norm(g);
        if (gn == 0) continue;
        kept.insert(x, out.size());
        out.push_back({x, g * (1 / gn), kLevelSetWindow * spacing});
      }
  return out;
}

template <int Dim>
void fill_lattice(const Box& box, Real dx, Lattice lattice, const std::function<void(const Vec<Dim>&)>& emit) {
  const Real a = lattice_cell(dx, lattice, Dim);
  std::array<long, 3> n{1, 1, 1};
  for (int d = 0; d < Dim; ++d) component(n, d) = count_nodes(box.lo[d], box.hi[d], a);
  // Centre the nodes in the box when it is not a multiple of the spacing.
  Vec<Dim> start;
  for (int d = 0; d < Dim; ++d)
    start[d] = box.lo[d] + 0.5 * ((box.hi[d] - box.lo[d]) - static_cast<Real>(component(n, d)) * a);
  const int sublattices = lattice == Lattice::Cartesian ? 1 : 2;
  for (int s = 0; s < sublattices; ++s) {
    const Real off = lattice == Lattice::Cartesian ? 0.5 : (s == 0 ? 0.25 : 0.75);
    for (long k = 0; k < (Dim == 3 ? n[2] : 1); ++k)
      for (long j = 0; j < n[1]; ++j)
        for (long i = 0; i < n[0]; ++i) {
          Vec<Dim> x;
          const long idx[3] = {i, j, k};
          for (int d = 0; d < Dim; ++d) x[d] = start[d] + (static_cast<Real>(idx[d]) + off) * a;
          emit(x);
        }
  }
}

template <int Dim>
std::vector<Vec<Dim>> tank_walls(const TankConfig& tank, Real dx, int layers, WallLayout layout) {
  const bool staggered = layout == WallLayout::Staggered;
  const Box& b = tank.interior;
  // Per axis and lattice type: node coordinates with their depth outside the
  // interior (0 inside) and the side they lie beyond. Outside nodes are
  // anchored on each face, so walls fit tanks whose size is not a multiple of dx.
  struct Node {
    Real x, depth;
    int side;  // -1 inside, 0 low side, 1 high side
  };
  std::array<std::array<std::vector<Node>, 2>, Dim> axis;
  for (int d = 0; d < Dim; ++d) {
    const long n = count_nodes(b.lo[d], b.hi[d], dx);
    const Real start = b.lo[d] + 0.5 * ((b.hi[d] - b.lo[d]) - static_cast<Real>(n) * dx);
    for (int type = 0; type < (staggered ? 2 : 1); ++type) {
      auto& nodes = component(axis, d)[static_cast<std::size_t>(type)];
      const long inner = type == 0 ? n : n + 1;
      for (long i = 0; i < inner; ++i)
        nodes.push_back({start + (static_cast<Real>(i) + (type == 0 ? 0.5 : 0.0)) * dx, 0, -1});
      // Staggered: layer k at depth (k+1) dx/2, alternating lattices.
      // Cartesian: layer k at depth (k + 1/2) dx, the fluid's own lattice.
      for (int k = staggered ? type : 0; k < layers; k += staggered ? 2 : 1) {
        const Real depth = staggered ? (k + 1) * 0.5 * dx : (k + 0.5) * dx;
        nodes.push_back({b.lo[d] - depth, depth, 0});
        nodes.push_back({b.hi[d] + depth, depth, 1});
      }
    }
  }
  std::vector<Vec<Dim>> out;
  for (int type = 0; type < (staggered ? 2 : 1); ++type) {
    std::array<std::size_t, 3> cnt{1, 1, 1};
    for (int d = 0; d < Dim; ++d) component(cnt, d) = component(axis, d)[static_cast<std::size_t>(type)].size();
    for (std::size_t k = 0; k < cnt[2]; ++k)
      for (std::size_t j = 0; j < cnt[1]; ++j)
        for (std::size_t i = 0; i < cnt[0]; ++i) {
          const std::size_t idx[3] = {i, j, k};
          Vec<Dim> x;
          Real depth = 0;
          bool open = false;
          for (int d = 0; d < Dim; ++d) {
            const Node& nd = component(axis, d)[static_cast<std::size_t>(type)][idx[d]];
            x[d] = nd.x;
            depth = std::max(depth, nd.depth);
            if (nd.side >= 0 && component(tank.open, d)[static_cast<std::size_t>(nd.side)]) open = true;
          }
          if (open || depth == 0) continue;
          // The deepest axis fixes the layer; its parity must match the lattice type.
          const long layer = std::lround(depth / (0.5 * dx)) - 1;
          if (staggered && layer % 2 != type) continue;
          out.push_back(x);
        }
  }
  return out;
}

template <int Dim>
Vec<Dim> ghost_offset(const TankConfig& tank, const Vec<Dim>& x) {
  Vec<Dim> g{};
  for (int d = 0; d < Dim; ++d) {
    if (x[d] < tank.interior.lo[d]) g[d] = 2 * (tank.interior.lo[d] - x[d]);
    if (x[d] > tank.interior.hi[d]) g[d] = 2 * (tank.interior.hi[d] - x[d]);
  }
  return g;
}

template <int Dim>
Real surface_height(const CaseConfig& c, const Vec<Dim>& x) {
  const int vz = Dim - 1;
  const Box& t = c.tank.interior;
  Real h = -std::numeric_limits<Real>::infinity();
  // Clamp to the tank so that wall particles take the level of the water beside them.
  Vec<Dim> xc = x;
  for (int d = 0; d < vz; ++d) xc[d] = std::clamp(x[d], t.lo[d], t.hi[d]);
  if (c.wet_bed_depth > 0) h = t.lo[vz] + c.wet_bed_depth;
  for (const auto& f : c.fluid) {
    bool over = true;
    for (int d = 0; d < vz; ++d) over = over && xc[d] >= f.box.lo[d] && xc[d] <= f.box.hi[d];
    if (over) h = std::max(h, f.box.hi[vz]);
  }
  return h;
}

template <int Dim>
std::vector<Vec<Dim>> obstacle_particles(const ObstacleConfig& o, Real dx, int layers, WallLayout layout) {
  // Lattice nodes inside the solid within a band below its surface. The
  // staggered layout adds the lattice shifted by dx/2 (as the tank walls
  // do) in a band layers x dx/2 deep; the Cartesian one uses the fluid's
  // lattice only, layers x dx deep. Deeper inside the solid stays empty.
  const bool staggered = layout == WallLayout::Staggered;
  const Real band = layers * (staggered ? 0.5 : 1.0) * dx;
  const auto [i0, i1] = lattice_range<Dim>(o, dx, 1);
  std::vector<Vec<Dim>> out;
  for (int type = 0; type < (staggered ? 2 : 1); ++type)
    for (long k = (Dim == 3 ? i0[2] : 0); k <= (Dim == 3 ? i1[2] : 0); ++k)
      for (long j = i0[1]; j <= i1[1]; ++j)
        for (long i = i0[0]; i <= i1[0]; ++i) {
          const long idx[3] = {i, j, k};
          Vec<Dim> x;
          for (int d = 0; d < Dim; ++d) x[d] = (static_cast<Real>(idx[d]) + (type == 0 ? 0.5 : 0.0)) * dx;
          const Real sd = obstacle_distance<Dim>(o, x);
          if (sd < 0 && sd >= -band - 1e-9 * dx) out.push_back(x);
        }
  return out;
}

namespace {
// The fluid's lattice points: every water block, then the wet bed, less what
// lies within dx/2 of a solid (fluid keeps its centre at least dx/2 from
// every solid surface, as at the tank walls). Refuses a case with no water
// left and names the obstacle that removed it.
template <int Dim>
std::vector<Vec<Dim>> fluid_points(const CaseConfig& c) {
  const Real dx = c.particles.dx;
  std::vector<std::size_t> carved(c.obstacles.size(), 0);  // per obstacle, for the error
  auto in_solid = [&](const Vec<Dim>& x) {
    for (std::size_t k = 0; k < c.obstacles.size(); ++k)
      if (obstacle_distance<Dim>(c.obstacles[k], x) < 0.5 * dx * (1 - 1e-9)) {
        ++carved[k];
        return true;
      }
    return false;
  };
  std::vector<Vec<Dim>> fluid;
  for (std::size_t bi = 0; bi < c.fluid.size(); ++bi)
    fill_lattice<Dim>(c.fluid[bi].box, dx, c.particles.lattice, [&](const Vec<Dim>& x) {
      for (std::size_t o = 0; o < bi; ++o)
        if (inside<Dim>(c.fluid[o].box, x)) return;  // overlapping blocks: keep the first
      if (in_solid(x)) return;
      fluid.push_back(x);
    });
  if (c.wet_bed_depth > 0) {
    Box bed = c.tank.interior;
    bed.hi[Dim - 1] = bed.lo[Dim - 1] + c.wet_bed_depth;
    fill_lattice<Dim>(bed, dx, c.particles.lattice, [&](const Vec<Dim>& x) {
      for (const auto& f : c.fluid)
        if (inside<Dim>(f.box, x)) return;
      if (in_solid(x)) return;
      fluid.push_back(x);
    });
  }
  if (!fluid.empty()) return fluid;
  // A run without water would "complete" and tell nothing.
  const auto k = static_cast<std::size_t>(std::max_element(carved.begin(), carved.end()) - carved.begin());
  if (!carved.empty() && carved[k] > 0)
    throw CaseError(c.file, c.obstacles[k].line, "obstacle",
                    fmt::format("obstacle '{}' covers all the water: no fluid particle is left after carving it "
                                "out ({} removed)",
                                c.obstacles[k].name, carved[k]));
  throw CaseError(
      c.file, 0, "particles.dx",
      fmt::format("no fluid particle fits: every water block and the wet bed are thinner than dx = {} m", dx));
}

// The wall particles of the tank (body 1) and the obstacles (2 + k), as the
// wall model samples them: layers of particles, or one surface row with
// normals, windows and partition weights (repulsive walls).
template <int Dim>
struct WallPoints {
  std::vector<Vec<Dim>> x, normal;
  std::vector<Real> window, weight;
  std::vector<std::uint8_t> body;
};

template <int Dim>
WallPoints<Dim> wall_points(const CaseConfig& c, const WallModel& model) {
  const Real dx = c.particles.dx;
  const bool surface = model.surface_particles();
  const Real db = c.boundary.spacing_ratio * dx;
  WallPoints<Dim> w;
  auto add_layers = [&](const std::vector<Vec<Dim>>& pts, std::uint8_t body) {
    w.x.insert(w.x.end(), pts.begin(), pts.end());
    w.body.insert(w.body.end(), pts.size(), body);
  };
  auto add_surface = [&](const std::vector<SurfacePoint<Dim>>& pts, std::uint8_t body) {
    for (const auto& p : pts) {
      w.x.push_back(p.x);
      w.normal.push_back(p.n);
      w.window.push_back(p.spacing);
      w.body.push_back(body);
    }
  };
  if (surface)
    add_surface(tank_surface<Dim>(c.tank, db), 1);
  else
    add_layers(tank_walls<Dim>(c.tank, dx, c.boundary.layers, c.boundary.layout), 1);
  for (std::size_t k = 0; k < c.obstacles.size(); ++k) {
    const auto body = static_cast<std::uint8_t>(2 + k);
    if (surface)
      add_surface(obstacle_surface<Dim>(c.obstacles[k], db), body);
    else
      add_layers(obstacle_particles<Dim>(c.obstacles[k], dx, c.boundary.layers, c.boundary.layout), body);
  }
  w.weight.assign(w.x.size(), 1);
  if (!surface || w.x.empty()) return w;
  // Partition weights: 1 / sum_j P_k(x_j - x_k) over the surface particles
  // of the same body and face (normals within 45 degrees), so the windows
  // of a face add up to about 1 wherever its spacing is irregular (exactly
  // 1 on a uniform row). Cells as wide as the widest window: each window's
  // points are in the 3^Dim cells around it.
  PointHash<Dim> hash(*std::max_element(w.window.begin(), w.window.end()));
  for (std::size_t k = 0; k < w.x.size(); ++k) hash.insert(w.x[k], k);
  for (std::size_t k = 0; k < w.x.size(); ++k) {
    Real sum = 0;
    hash.for_each_near(w.x[k], [&](std::size_t j) {
      if (w.body[j] != w.body[k] || dot(w.normal[j], w.normal[k]) < 0.7) return;
      sum += RepulsiveWall::window<Dim>(w.normal[k], w.x[j] - w.x[k], w.window[k]);
    });
    w.weight[k] = 1 / sum;
  }
  return w;
}

// Where wall particle x of `body` mirrors into the fluid (mDBC ghost): the
// tank's faces, or an obstacle's surface along its distance gradient.
template <int Dim>
Vec<Dim> ghost_of(const CaseConfig& c, std::uint8_t body, const Vec<Dim>& x) {
  if (body == 1) return ghost_offset<Dim>(c.tank, x);
  const auto& o = c.obstacles[body - 2];
  const Real sd = obstacle_distance<Dim>(o, x);
  const Vec<Dim> n = distance_gradient<Dim>(o, x, 1e-4 * c.particles.dx);
  const Real nn = norm(n);
  return nn > 0 ? n * (-2 * sd / nn) : Vec<Dim>{};
}
}  // namespace

template <int Dim>
void build_particles(const CaseConfig& c, Particles<Dim>& P) {
  const Real dx = c.particles.dx;
  const std::vector<Vec<Dim>> fluid = fluid_points<Dim>(c);
  // The wall model says which samples it takes and keeps what it needs.
  const WallModel model = WallModel::from_case<Dim>(c);
  const WallPoints<Dim> walls = wall_points<Dim>(c, model);

  const std::size_t n = fluid.size() + walls.x.size();
  model.enable_fields(P);
  bool moving = false;
  for (const auto& o : c.obstacles) moving = moving || !o.motion.empty() || o.floating;
  if (moving) P.enable_motion();
  P.resize(n);
  P.mass = c.physics.rho0 * std::pow(dx, Dim);
  const TaitEos eos(c.physics.rho0, c.physics.c0, c.physics.gamma);
  // Each particle's state from its point alone: the fluid in parallel, the
  // walls (whose model may keep more per particle) in order.
  auto place = [&](std::size_t i) {
    const bool is_fluid = i < fluid.size();
    const std::size_t w = i - fluid.size();  // the wall point, for wall particles
    const Vec<Dim>& x = is_fluid ? fluid[i] : walls.x[w];
    for (int d = 0; d < Dim; ++d) {
      P.x[d][i] = x[d];
      P.v[d][i] = 0;
    }
    P.kind[i] = static_cast<std::uint8_t>(is_fluid ? Kind::Fluid : Kind::Boundary);
    P.body[i] = is_fluid ? 0 : walls.body[w];
    P.id[i] = static_cast<std::uint32_t>(i);
    const Real surface = surface_height<Dim>(c, x);
    const Real rho =
        std::isfinite(surface) ? eos.hydrostatic_density(surface - x[Dim - 1], c.physics.gravity) : c.physics.rho0;
    P.rho[i] = is_fluid ? rho : model.wall_density(rho, c.physics.rho0);
    P.p[i] = eos.pressure(P.rho[i]);
    if (P.has_motion()) {
      // Particles are built at zero displacement: the reference is where
      // they are now; the motion table's first row places them.
      for (int d = 0; d < Dim; ++d) P.x_ref[d][i] = x[d];
    }
    if (is_fluid) return;
    WallSample<Dim> sample;
    if (model.surface_particles()) {
      sample.normal = walls.normal[w];
      sample.window = walls.window[w];
      sample.weight = walls.weight[w];
    }
    if (model.needs_ghosts()) sample.ghost = ghost_of<Dim>(c, P.body[i], x);
    model.set_up(P, i, sample);
  };
  const auto fluid_n = static_cast<std::ptrdiff_t>(fluid.size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < fluid_n; ++i) place(static_cast<std::size_t>(i));
  for (std::size_t i = fluid.size(); i < n; ++i) place(i);
}

template <int Dim>
Box particle_domain(const CaseConfig& c) {
  Box b = c.tank.interior;
  const Real per_layer = c.boundary.layout == WallLayout::Staggered ? 0.5 : 1.0;
  // Repulsive walls are a single surface: a particle one spacing beyond it has crossed.
  const Real walls =
      WallModel::from_case<Dim>(c).surface_particles() ? 0 : c.boundary.layers * per_layer * c.particles.dx;
  const Real thick = walls + c.particles.dx;
  for (int d = 0; d < Dim; ++d) {
    const Real extent = c.tank.interior.hi[d] - c.tank.interior.lo[d];
    const Real open_margin = 0.5 * extent + 2 * c.h;
    b.lo[d] -= component(c.tank.open, d)[0] ? open_margin : thick;
    b.hi[d] += component(c.tank.open, d)[1] ? open_margin : thick;
  }
  return b;
}

template <int Dim>
SolidInterior<Dim>::SolidInterior(const CaseConfig& c, Real depth) : c_(c), depth_(depth) {
  for (const auto& o : c.obstacles) {
    Vec<Dim> lo, hi;
    obstacle_bounds<Dim>(o, lo, hi);
    lo_.push_back(lo);
    hi_.push_back(hi);
  }
}

template <int Dim>
bool SolidInterior<Dim>::contains(const Vec<Dim>& x, const std::vector<BodyPose<Dim>>& poses) const {
  const auto& tank = c_.tank;
  for (int d = 0; d < Dim; ++d) {
    const auto k = static_cast<std::size_t>(d);
    if (!tank.open[k][0] && x[d] < tank.interior.lo[k] - depth_) return true;
    if (!tank.open[k][1] && x[d] > tank.interior.hi[k] + depth_) return true;
  }
  for (std::size_t b = 0; b < c_.obstacles.size(); ++b) {
    // Back to the obstacle's own frame: x_ref = pivot + R^T (x - pivot - disp).
    const auto& P = poses[b];
    const Vec<Dim> r = x - P.pivot - P.disp;
    Vec<Dim> xr = P.pivot;
    for (int i = 0; i < Dim; ++i)
      for (int j = 0; j < Dim; ++j) xr[i] += P.rot[static_cast<std::size_t>(3 * j + i)] * r[j];
    bool near = true;
    for (int d = 0; d < Dim; ++d) near = near && xr[d] > lo_[b][d] && xr[d] < hi_[b][d];
    if (near && obstacle_distance<Dim>(c_.obstacles[b], xr) < -depth_) return true;
  }
  return false;
}

namespace {
template <int Dim>
void warnings_dim(const CaseConfig& c, std::vector<std::string>& w) {
  for (const auto& p : c.probes) {
    Vec<Dim> x;
    for (int d = 0; d < Dim; ++d) x[d] = component(p.at, d);
    for (const auto& o : c.obstacles)
      if (obstacle_distance<Dim>(o, x) < 0)
        w.push_back(fmt::format("probe '{}' lies inside obstacle '{}': it will read no water", p.name, o.name));
  }
  // Reached only with particles.fill = "nearest": the reader refuses these otherwise.
  for (const auto& m : fill_mismatches(c))
    w.push_back(fmt::format("{}{} {}", m.what, m.line > 0 ? fmt::format(" (line {})", m.line) : "", m.detail));
  const Box dom = particle_domain<Dim>(c);
  for (const auto& o : c.obstacles) {
    if (o.motion.empty()) continue;
    Vec<Dim> lo, hi;
    obstacle_bounds<Dim>(o, lo, hi);
    bool out_tank = false, out_domain = false;
    Real when = 0;
    for (const auto& row : o.motion)
      for (int d = 0; d < Dim; ++d) {
        const Real s = row[static_cast<std::size_t>(d + 1)];
        const auto k = static_cast<std::size_t>(d);
        const Real tol = 1e-9 * (c.tank.interior.hi[k] - c.tank.interior.lo[k]);
        const bool t_out = lo[d] + s < c.tank.interior.lo[k] - tol || hi[d] + s > c.tank.interior.hi[k] + tol;
        const bool d_out = lo[d] + s < dom.lo[k] || hi[d] + s > dom.hi[k];
        if (t_out && !out_tank) when = row[0];
        out_tank = out_tank || t_out;
        out_domain = out_domain || d_out;
      }
    if (out_domain)
      w.push_back(
          fmt::format("obstacle '{}' moves beyond the particle domain (from t = {} s): its particles there are "
                      "removed",
                      o.name, when));
    else if (out_tank)
      w.push_back(fmt::format("obstacle '{}' moves out of the tank (from t = {} s)", o.name, when));
  }
}
}  // namespace

std::vector<std::string> case_warnings(const CaseConfig& c) {
  std::vector<std::string> w;
  if (c.dimension == 2)
    warnings_dim<2>(c, w);
  else
    warnings_dim<3>(c, w);
  return w;
}

#define DAMSPH_INSTANTIATE(D)                                                                          \
  template void fill_lattice<D>(const Box&, Real, Lattice, const std::function<void(const Vec<D>&)>&); \
  template std::vector<Vec<D>> tank_walls<D>(const TankConfig&, Real, int, WallLayout);                \
  template Real surface_height<D>(const CaseConfig&, const Vec<D>&);                                   \
  template Vec<D> ghost_offset<D>(const TankConfig&, const Vec<D>&);                                   \
  template std::vector<Vec<D>> obstacle_particles<D>(const ObstacleConfig&, Real, int, WallLayout);    \
  template void build_particles<D>(const CaseConfig&, Particles<D>&);                                  \
  template Box particle_domain<D>(const CaseConfig&);                                                  \
  template std::vector<SurfacePoint<D>> tank_surface<D>(const TankConfig&, Real);                      \
  template std::vector<SurfacePoint<D>> obstacle_surface<D>(const ObstacleConfig&, Real);
DAMSPH_INSTANTIATE(2)
DAMSPH_INSTANTIATE(3)
template class SolidInterior<2>;
template class SolidInterior<3>;
#undef DAMSPH_INSTANTIATE

}  // namespace damsph
