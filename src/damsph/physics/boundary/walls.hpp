// The run's wall model, chosen once from the case: dynamic boundary
// particles (dynamic.hpp), mDBC (mdbc.hpp) or repulsive surface particles
// (repulsive.hpp). Each model owns its optional particle fields and their
// set-up (from the geometry's WallSample), its preparation before each
// evaluation, whether wall particles integrate continuity, the fluid-wall
// pair term of the pair loop and its reaction on the wall particle, which
// boundary_forces gathers.
//
// The choice is a runtime switch inside these methods, not a template
// parameter of the pair loop: wall pairs are a small share of all pairs, and
// one more template axis would multiply the pair-loop instantiations.
#pragma once

#include <cstddef>
#include <type_traits>

#include "damsph/case/case_config.hpp"
#include "damsph/core/particles.hpp"
#include "damsph/physics/boundary/dynamic.hpp"
#include "damsph/physics/boundary/mdbc.hpp"
#include "damsph/physics/boundary/repulsive.hpp"
#include "damsph/physics/boundary/sample.hpp"
#include "damsph/physics/pair.hpp"

namespace damsph {

enum class WallTreatment { Dynamic, Mdbc, Repulsive };

struct WallModel {
  WallTreatment kind = WallTreatment::Dynamic;
  MdbcWall mdbc;            // used when kind == Mdbc
  RepulsiveWall repulsive;  // used when kind == Repulsive

  template <int Dim>
  static WallModel from_case(const CaseConfig& c) {
    WallModel w;
    switch (c.boundary.model) {
      case BoundaryKind::Mdbc: w.kind = WallTreatment::Mdbc; break;
      case BoundaryKind::Repulsive: w.kind = WallTreatment::Repulsive; break;
      case BoundaryKind::Dynamic: w.kind = WallTreatment::Dynamic; break;
    }
    w.mdbc.ghost.rho0 = c.physics.rho0;
    w.mdbc.ghost.smooth = c.boundary.ghost_transition == GhostTransition::Smooth;
    w.mdbc.free_slip = c.boundary.slip == WallSlip::FreeSlip;
    const auto& b = c.boundary;
    auto& rep = w.repulsive;
    rep.h = c.h;
    rep.cutoff = b.cutoff_ratio * c.particles.dx;
    rep.base = b.strength * c.physics.c0 * c.physics.c0;
    rep.depth_g = b.depth_coefficient * c.physics.gravity;
    rep.z_swl = c.tank.interior.lo[static_cast<std::size_t>(Dim - 1)] + c.h_swl;
    rep.impact_c = b.impact_coefficient * c.physics.c0;
    return w;
  }

  // f(model) for the chosen model.
  template <class F>
  decltype(auto) visit(F&& f) const {
    switch (kind) {
      case WallTreatment::Mdbc: return f(mdbc);
      case WallTreatment::Repulsive: return f(repulsive);
      case WallTreatment::Dynamic: break;
    }
    return f(DynamicWall{});
  }

  // Set-up. Repulsive walls are one sampled surface (geometry's
  // tank_surface / obstacle_surface) that carries no pressure; the others
  // are layers of lattice particles at the hydrostatic density.
  bool surface_particles() const { return kind == WallTreatment::Repulsive; }
  bool needs_ghosts() const { return kind == WallTreatment::Mdbc; }
  Real wall_density(Real hydrostatic, Real rho0) const { return surface_particles() ? rho0 : hydrostatic; }
  template <int Dim>
  void enable_fields(Particles<Dim>& P) const {
    visit([&](const auto& m) { m.enable_fields(P); });
  }
  template <int Dim>
  void set_up(Particles<Dim>& P, std::size_t i, const WallSample<Dim>& s) const {
    visit([&](const auto& m) { m.set_up(P, i, s); });
  }

  // Before each evaluation, after the sort: mDBC's ghost densities.
  template <int Dim, class Kernel, class Neighbors>
  void prepare(Particles<Dim>& P, const Neighbors& nb, const Kernel& kernel) const {
    if (kind == WallTreatment::Mdbc) mdbc.prepare<Dim>(P, nb, kernel);
  }

  bool free_slip() const { return kind == WallTreatment::Mdbc && mdbc.free_slip; }

  bool wall_continuity() const {
    return visit([](const auto& m) { return std::decay_t<decltype(m)>::wall_continuity; });
  }

  // The pair loop's term for fluid particle a and wall neighbour j.
  template <bool UseKgc, int Dim, class Kernel, class Viscosity>
  DAMSPH_INLINE void fluid_pair(const Particles<Dim>& P, const FluidSide<Dim>& a, std::size_t j, const Vec<Dim>& dx,
                                Real r2, const PairTools<Dim, Kernel, Viscosity>& t, FluidSums<Dim>& s) const {
    if (kind == WallTreatment::Repulsive)
      repulsive.fluid_pair<Dim>(P, a, j, dx, s);
    else
      DynamicWall::fluid_pair<UseKgc>(P, a, j, dx, r2, t, s, free_slip());
  }

  // Its exact opposite on wall particle b from fluid particle a (dx = x_a -
  // x_b, pb = P_b / rho_b^2).
  template <bool UseKgc, int Dim, class Kernel, class Viscosity>
  DAMSPH_INLINE Vec<Dim> reaction(const Particles<Dim>& P, std::size_t a, std::size_t b, const Vec<Dim>& dx, Real r2,
                                  Real pb, const PairTools<Dim, Kernel, Viscosity>& t) const {
    if (kind == WallTreatment::Repulsive) return repulsive.reaction<Dim>(P, a, b, dx);
    return DynamicWall::reaction<UseKgc>(P, a, b, dx, r2, pb, t, free_slip());
  }
};

}  // namespace damsph
