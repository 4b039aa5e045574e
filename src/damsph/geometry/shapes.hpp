// Obstacle shapes as signed-distance functions: negative inside the solid,
// positive in the fluid, in metres. Every shape is placed by a rotation
// about a pivot (2D: in the x-z plane, counter-clockwise; 3D: about the
// vertical axis), applied by rotating the query point the other way.
//   2D: box, polygon (any simple closed polygon, vertices in order).
//   3D: box, vertical cylinder, prism (a polygon in the x-y plane
//       extruded over [zmin, zmax]), sphere.
// Array copies are the same shape translated by `shift` (rotation about
// their own shifted pivot).
#pragma once

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "damsph/core/types.hpp"

namespace damsph {

enum class ShapeKind { Box, Polygon, Cylinder, Prism, Sphere };

struct ObstacleConfig {
  std::string name;
  ShapeKind shape = ShapeKind::Box;
  std::array<Real, 3> lo{}, hi{};               // box; prism: z range in lo[2], hi[2]
  std::vector<std::array<Real, 2>> vertices;    // polygon (x, z) / prism (x, y), m
  std::array<Real, 3> center{};                 // cylinder axis point (x, y); sphere centre, m
  Real radius = 0;                              // cylinder, sphere, m
  Real rotation_deg = 0;                        // about `pivot`
  std::array<Real, 3> pivot{};
  bool pivot_given = false;
  std::array<Real, 3> shift{};                  // translation of an array copy, m
  // Prescribed motion: rows (t, displacement...) in time order, linearly
  // interpolated and held after the last row; empty = fixed. s, m.
  std::vector<std::array<Real, 4>> motion;
  int line = 0;                                 // case-file line, for messages
};

// Signed distance of a 2D point to a closed polygon (negative inside).
Real polygon_distance(const std::vector<std::array<Real, 2>>& v, Real x, Real y);
// Twice the signed area (positive counter-clockwise); 0 for degenerate.
Real polygon_area2(const std::vector<std::array<Real, 2>>& v);
// True if two non-adjacent edges cross.
bool polygon_self_intersects(const std::vector<std::array<Real, 2>>& v);

template <int Dim>
Real obstacle_distance(const ObstacleConfig& o, const Vec<Dim>& x);

// Displacement and velocity of a moving obstacle at time t (zero if fixed).
template <int Dim>
void obstacle_motion(const ObstacleConfig& o, Real t, Vec<Dim>& displacement, Vec<Dim>& velocity);

// Axis-aligned bounding box of the placed shape (for checks), m.
template <int Dim>
void obstacle_bounds(const ObstacleConfig& o, Vec<Dim>& lo, Vec<Dim>& hi);

}  // namespace damsph
