// Structure-of-arrays particle store with a field registry.
//
// Every per-particle array is registered once (name, unit, description,
// whether it is written to frames). The registry is the single owner of
// permutation and compaction: sorting by cell and removing lost particles go
// through it, so a newly added field can never be left unsorted.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <variant>
#include <vector>

#include "damsph/core/thread_ranges.hpp"
#include "damsph/core/types.hpp"

namespace damsph {

// How a field's values live across a reorder (sort by cell, removal):
//   State      always carried along (positions, velocities, densities, ids);
//   StepState  only needed inside a time step (the state at its start);
//              carried when a sort happens mid-step;
//   Transient  recomputed after every sort before it is read (rates,
//              pressure); never carried, and lends its storage as the
//              scratch buffer of the reorder.
enum class FieldRole { State, StepState, Transient };

struct FieldInfo {
  std::string name;         // output name, e.g. "velocity"
  std::string unit;         // SI unit, e.g. "m/s"
  std::string description;  // one line
  bool output = false;      // written to VTU frames
  FieldRole role = FieldRole::State;
  // One pointer per component; all components share the type.
  std::variant<std::vector<std::vector<Real>*>, std::vector<std::vector<std::uint32_t>*>,
               std::vector<std::vector<std::uint8_t>*>>
      components;
};

class FieldRegistry {
 public:
  void add_real(std::string name, std::string unit, std::string desc, bool output, FieldRole role,
                std::vector<std::vector<Real>*> comps);
  void add_u32(std::string name, std::string unit, std::string desc, bool output, std::vector<std::uint32_t>* comp);
  void add_u8(std::string name, std::string unit, std::string desc, bool output, std::vector<std::uint8_t>* comp);

  const std::vector<FieldInfo>& fields() const { return fields_; }
  const FieldInfo* find(const std::string& name) const;

  // new[i] = old[perm[i]] for the State fields (and the StepState fields
  // when keep_step_state); the others are only resized. A permutation
  // shorter than the arrays removes the particles it does not list.
  // `u32_scratch` lends a buffer for the integer fields (the caller's
  // cell-index array, dead by then), so no extra per-particle array is kept.
  // `split`: the thread ranges the new order is written by (default equal).
  void apply_permutation(std::span<const std::uint32_t> perm, bool keep_step_state = true,
                         std::vector<std::uint32_t>* u32_scratch = nullptr, const ThreadRanges* split = nullptr);
  std::size_t scratch_bytes() const {
    return scratch_real_.capacity() * sizeof(Real) + scratch_u32_.capacity() * 4 + scratch_u8_.capacity();
  }
  // Resize every registered array (new entries value-initialised).
  void resize(std::size_t n);

  // Whole particles as bytes, every registered array (all roles), for
  // sending them to another rank: record_bytes() per particle. pack()
  // appends the particles `which` to `out`, array by array; unpack() puts
  // the count = dest.size() particles of such a buffer at indices dest.
  std::size_t record_bytes() const;
  void pack(std::span<const std::uint32_t> which, std::vector<std::byte>& out) const;
  void unpack(std::span<const std::byte> in, std::span<const std::uint32_t> dest);
  // Keeps the particles `keep` (strictly increasing), in place, every
  // array (all roles: the rates stay with their particles).
  void compact(std::span<const std::uint32_t> keep);
  // Gives back the memory the arrays hold beyond their particles.
  void shrink_to_fit();
  // DAMSPH_CHECK that every registered array has n entries (nothing when
  // the checks are compiled out).
  void check_lengths(std::size_t n) const;

 private:
  std::vector<std::vector<Real>*> real_scratch();

  std::vector<FieldInfo> fields_;
  std::vector<Real> scratch_real_;  // used only when no Transient Real field exists
  std::vector<std::uint32_t> scratch_u32_;
  std::vector<std::uint8_t> scratch_u8_;
};

// Owned particles of one (sub)domain. Boundary and fluid particles live in
// the same arrays, told apart by `kind`, so one neighbour pass sees both.
template <int Dim>
struct Particles {
  using Array = std::vector<Real>;
  using VecArray = std::array<Array, Dim>;

  // State.
  VecArray x;  // position, m
  VecArray v;  // velocity, m/s
  Array rho;   // density, kg/m^3
  std::vector<std::uint32_t> id;
  std::vector<std::uint8_t> kind;
  // Which body a particle belongs to: 0 fluid, 1 the tank, 2 + k obstacle k
  // of the case (so forces can be summed per obstacle).
  std::vector<std::uint8_t> body;

  // State at the start of a step (or the step before, for Verlet), kept by
  // the integrators. Positions only for those that need them
  // (enable_step_positions()), else empty.
  VecArray x_n, v_n;
  Array rho_n;
  void enable_step_positions();

  // Rate history for multi-step integrators (Beeman); empty unless
  // enable_history() registered them.
  VecArray acc_prev, acc_n;
  Array drho_prev, drho_n;
  void enable_history();
  bool has_history() const { return history_; }

  // Boundary geometry for mDBC: from each wall particle to its ghost node,
  // the mirror image through the wall face (zero for fluid); empty unless
  // enable_ghosts() registered it.
  VecArray ghost;
  void enable_ghosts();

  // Reference positions of particles of moving obstacles (their place at
  // zero displacement); empty unless enable_motion() registered them.
  VecArray x_ref;
  void enable_motion();

  // Repulsive walls: each surface particle's outward unit normal (into the
  // fluid), its tangential spacing (m) and its partition weight (-); empty
  // unless enable_wall_normals() registered them.
  VecArray wall_normal;
  Array wall_spacing, wall_weight;
  void enable_wall_normals();
  bool has_wall_normals() const { return wall_normals_; }
  // Normals of moving repulsive surface particles at zero angle (turned with
  // their body); registered once both enable_motion() and
  // enable_wall_normals() were called.
  VecArray n_ref;
  bool has_motion() const { return motion_; }
  bool has_ghosts() const { return ghosts_; }

  // Rates from the physics.
  VecArray acc;   // dv/dt, m/s^2
  VecArray xsph;  // XSPH velocity correction, m/s; empty unless enable_xsph() registered it
  Array drho;     // drho/dt, kg/m^3/s
  void enable_xsph();
  bool has_xsph() const { return xsph_; }
  // The velocity particle i drifts with along d: v, plus XSPH's correction
  // where that is on (without it no array of zeros is kept or added).
  Real drift(int d, std::size_t i) const { return xsph_ ? v[d][i] + xsph[d][i] : v[d][i]; }

  // Pressure from the equation of state: refreshed by every force evaluation
  // (Simulation::refresh_pressure() brings it up to date for output).
  Array p;  // Pa

  Real mass = 0;  // every particle carries the same mass, kg

  FieldRegistry registry;
  // Which thread takes which particles in the per-particle loops.
  ThreadRanges threads;

  Particles();
  Particles(const Particles&) = delete;  // registry holds pointers into members
  // Registers the optional fields `o` has, in its order (a store to copy
  // o's particles into, field for field).
  void same_fields_as(const Particles& o);
  Particles& operator=(const Particles&) = delete;

  std::size_t size() const { return rho.size(); }
  void resize(std::size_t n) { registry.resize(n); }

  PositionsView<Dim> positions() const {
    PositionsView<Dim> view;
    for (int d = 0; d < Dim; ++d) view[d] = x[d];
    return view;
  }
  Vec<Dim> pos(std::size_t i) const {
    Vec<Dim> r;
    for (int d = 0; d < Dim; ++d) r[d] = x[d][i];
    return r;
  }
  Vec<Dim> vel(std::size_t i) const {
    Vec<Dim> r;
    for (int d = 0; d < Dim; ++d) r[d] = v[d][i];
    return r;
  }
  bool is_fluid(std::size_t i) const { return kind[i] == static_cast<std::uint8_t>(Kind::Fluid); }

  // Bytes held by the registered arrays and the reorder scratch (capacity).
  std::size_t bytes() const;
  // Bytes one particle takes in the registered arrays (whatever the size):
  // the memory estimate before any particle exists.
  std::size_t bytes_per_particle() const;

 private:
  bool history_ = false;
  bool xsph_ = false;
  bool step_positions_ = false;
  bool ghosts_ = false;
  bool motion_ = false;
  bool wall_normals_ = false;
  bool normal_ref_ = false;
  void enable_normal_ref();
};

extern template struct Particles<2>;
extern template struct Particles<3>;

}  // namespace damsph
