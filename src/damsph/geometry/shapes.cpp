#include "damsph/geometry/shapes.hpp"

#include <algorithm>
#include <limits>

namespace damsph {

Real polygon_area2(const std::vector<std::array<Real, 2>>& v) {
  Real a = 0;
  for (std::size_t i = 0, n = v.size(); i < n; ++i) {
    const auto& p = v[i];
    const auto& q = v[(i + 1) % n];
    a += p[0] * q[1] - q[0] * p[1];
  }
  return a;
}

Real polygon_distance(const std::vector<std::array<Real, 2>>& v, Real x, Real y) {
  Real best = std::numeric_limits<Real>::infinity();
  bool inside = false;
  for (std::size_t i = 0, n = v.size(), j = n - 1; i < n; j = i++) {
    const Real ax = v[j][0], ay = v[j][1], bx = v[i][0], by = v[i][1];
    const Real ex = bx - ax, ey = by - ay;
    const Real t = std::clamp(((x - ax) * ex + (y - ay) * ey) / (ex * ex + ey * ey), Real(0), Real(1));
    best = std::min(best, std::hypot(x - ax - t * ex, y - ay - t * ey));
    // Crossing test along +x.
    if ((ay > y) != (by > y) && x < ax + (y - ay) * ex / ey) inside = !inside;
  }
  return inside ? -best : best;
}

bool polygon_self_intersects(const std::vector<std::array<Real, 2>>& v) {
  const std::size_t n = v.size();
  auto cross = [](const std::array<Real, 2>& o, const std::array<Real, 2>& a, const std::array<Real, 2>& b) {
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
  };
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      if (j == i + 1 || (i == 0 && j == n - 1)) continue;  // neighbours share a vertex
      const auto &a = v[i], &b = v[(i + 1) % n], &c = v[j], &d = v[(j + 1) % n];
      const Real d1 = cross(c, d, a), d2 = cross(c, d, b), d3 = cross(a, b, c), d4 = cross(a, b, d);
      if (((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0)) && d1 * d2 < 0 && d3 * d4 < 0) return true;
    }
  return false;
}

namespace {
// The pivot: given, or the centre of the shape's own (unrotated) extent.
template <int Dim>
Vec<Dim> pivot_of(const ObstacleConfig& o) {
  Vec<Dim> p;
  if (o.pivot_given) {
    for (int d = 0; d < Dim; ++d) p[d] = o.pivot[static_cast<std::size_t>(d)];
    return p;
  }
  switch (o.shape) {
    case ShapeKind::Box:
      for (int d = 0; d < Dim; ++d) p[d] = 0.5 * (o.lo[static_cast<std::size_t>(d)] + o.hi[static_cast<std::size_t>(d)]);
      break;
    case ShapeKind::Cylinder:
    case ShapeKind::Sphere:
      for (int d = 0; d < Dim; ++d) p[d] = o.center[static_cast<std::size_t>(d)];
      if (o.shape == ShapeKind::Cylinder && Dim == 3) p[Dim - 1] = 0.5 * (o.lo[2] + o.hi[2]);
      break;
    default: {
      Real cx = 0, cy = 0;
      for (const auto& v : o.vertices) cx += v[0], cy += v[1];
      p = Vec<Dim>{};
      p[0] = cx / static_cast<Real>(o.vertices.size());
      p[Dim == 2 ? 1 : 1] = cy / static_cast<Real>(o.vertices.size());
      if (Dim == 3) p[Dim - 1] = 0.5 * (o.lo[2] + o.hi[2]);
    }
  }
  return p;
}

// Rotates x by -angle about the pivot in the plane of axes (0, a1): the
// shape's own frame.
template <int Dim>
Vec<Dim> to_shape_frame(const ObstacleConfig& o, const Vec<Dim>& x) {
  if (o.rotation_deg == 0) return x;
  const int a1 = Dim == 2 ? 1 : 1;  // 2D: x-z plane (z is axis 1); 3D: about z, the x-y plane
  const Vec<Dim> p = pivot_of<Dim>(o);
  const Real th = -o.rotation_deg * pi / 180, c = std::cos(th), s = std::sin(th);
  Vec<Dim> r = x;
  const Real dx = x[0] - p[0], dy = x[a1] - p[a1];
  r[0] = p[0] + c * dx - s * dy;
  r[a1] = p[a1] + s * dx + c * dy;
  return r;
}

// Signed distance to an axis-aligned box.
template <int Dim>
Real box_distance(const std::array<Real, 3>& lo, const std::array<Real, 3>& hi, const Vec<Dim>& x) {
  Real outside2 = 0, inside = -std::numeric_limits<Real>::infinity();
  for (int d = 0; d < Dim; ++d) {
    const Real c = 0.5 * (lo[static_cast<std::size_t>(d)] + hi[static_cast<std::size_t>(d)]);
    const Real e = 0.5 * (hi[static_cast<std::size_t>(d)] - lo[static_cast<std::size_t>(d)]);
    const Real q = std::abs(x[d] - c) - e;
    outside2 += q > 0 ? q * q : 0;
    inside = std::max(inside, q);
  }
  return outside2 > 0 ? std::sqrt(outside2) : inside;
}
}  // namespace

template <int Dim>
Real obstacle_distance(const ObstacleConfig& o, const Vec<Dim>& xw) {
  Vec<Dim> xs = xw;
  for (int d = 0; d < Dim; ++d) xs[d] -= o.shift[static_cast<std::size_t>(d)];
  const Vec<Dim> x = to_shape_frame<Dim>(o, xs);
  switch (o.shape) {
    case ShapeKind::Box: return box_distance<Dim>(o.lo, o.hi, x);
    case ShapeKind::Polygon: return polygon_distance(o.vertices, x[0], x[Dim - 1]);
    case ShapeKind::Cylinder: {
      const Real r = std::hypot(x[0] - o.center[0], x[1] - o.center[1]) - o.radius;
      return r;  // vertical and full height: the tank floor and top bound it
    }
    case ShapeKind::Sphere: {
      Real r2 = 0;
      for (int d = 0; d < Dim; ++d) r2 += (x[d] - o.center[static_cast<std::size_t>(d)]) * (x[d] - o.center[static_cast<std::size_t>(d)]);
      return std::sqrt(r2) - o.radius;
    }
    case ShapeKind::Prism: {
      const Real dxy = polygon_distance(o.vertices, x[0], x[1]);
      const Real dz = std::max(o.lo[2] - x[2], x[2] - o.hi[2]);
      if (dxy <= 0 && dz <= 0) return std::max(dxy, dz);
      return std::hypot(std::max(dxy, Real(0)), std::max(dz, Real(0)));
    }
  }
  return std::numeric_limits<Real>::infinity();
}

template <int Dim>
void obstacle_bounds(const ObstacleConfig& o, Vec<Dim>& lo, Vec<Dim>& hi) {
  // Corners of the unrotated extent, rotated: a safe (not tight) box.
  std::vector<Vec<Dim>> pts;
  auto add = [&](Real a, Real b, Real zlo, Real zhi) {
    Vec<Dim> p;
    p[0] = a;
    if constexpr (Dim == 2) {
      p[1] = b;
      pts.push_back(p);
    } else {
      p[1] = b;
      p[2] = zlo;
      pts.push_back(p);
      p[2] = zhi;
      pts.push_back(p);
    }
  };
  const Real zlo = o.lo[2], zhi = o.hi[2];
  switch (o.shape) {
    case ShapeKind::Box:
      for (int i = 0; i < 2; ++i)
        for (int j = 0; j < 2; ++j) add(i ? o.hi[0] : o.lo[0], j ? o.hi[1] : o.lo[1], zlo, zhi);
      break;
    case ShapeKind::Cylinder:
      for (int i = 0; i < 2; ++i)
        for (int j = 0; j < 2; ++j)
          add(o.center[0] + (i ? 1 : -1) * o.radius, o.center[1] + (j ? 1 : -1) * o.radius, zlo, zhi);
      break;
    case ShapeKind::Sphere:
      for (int i = 0; i < 2; ++i)
        for (int j = 0; j < 2; ++j)
          add(o.center[0] + (i ? 1 : -1) * o.radius, o.center[1] + (j ? 1 : -1) * o.radius, o.center[2] - o.radius,
              o.center[2] + o.radius);
      break;
    default:
      for (const auto& v : o.vertices) add(v[0], v[1], zlo, zhi);
  }
  const Vec<Dim> p = pivot_of<Dim>(o);
  const Real th = o.rotation_deg * pi / 180, c = std::cos(th), s = std::sin(th);
  for (int d = 0; d < Dim; ++d) {
    lo[d] = std::numeric_limits<Real>::infinity();
    hi[d] = -std::numeric_limits<Real>::infinity();
  }
  for (auto q : pts) {
    const Real dx = q[0] - p[0], dy = q[1] - p[1];
    q[0] = p[0] + c * dx - s * dy;
    q[1] = p[1] + s * dx + c * dy;
    for (int d = 0; d < Dim; ++d) q[d] += o.shift[static_cast<std::size_t>(d)];
    for (int d = 0; d < Dim; ++d) {
      lo[d] = std::min(lo[d], q[d]);
      hi[d] = std::max(hi[d], q[d]);
    }
  }
}

template <int Dim>
void obstacle_motion(const ObstacleConfig& o, Real t, Vec<Dim>& disp, Vec<Dim>& vel) {
  disp = Vec<Dim>{};
  vel = Vec<Dim>{};
  const auto& m = o.motion;
  if (m.empty()) return;
  auto at = [&](std::size_t r) {
    Vec<Dim> d;
    for (int k = 0; k < Dim; ++k) d[k] = m[r][static_cast<std::size_t>(k + 1)];
    return d;
  };
  if (t <= m.front()[0]) {
    disp = at(0);
    return;
  }
  for (std::size_t r = 1; r < m.size(); ++r)
    if (t <= m[r][0]) {
      const Real span = m[r][0] - m[r - 1][0];
      const Real w = (t - m[r - 1][0]) / span;
      disp = at(r - 1) * (1 - w) + at(r) * w;
      vel = (at(r) - at(r - 1)) * (1 / span);
      return;
    }
  disp = at(m.size() - 1);
}

template void obstacle_motion<2>(const ObstacleConfig&, Real, Vec<2>&, Vec<2>&);
template void obstacle_motion<3>(const ObstacleConfig&, Real, Vec<3>&, Vec<3>&);
template Real obstacle_distance<2>(const ObstacleConfig&, const Vec<2>&);
template Real obstacle_distance<3>(const ObstacleConfig&, const Vec<3>&);
template void obstacle_bounds<2>(const ObstacleConfig&, Vec<2>&, Vec<2>&);
template void obstacle_bounds<3>(const ObstacleConfig&, Vec<3>&, Vec<3>&);

}  // namespace damsph
