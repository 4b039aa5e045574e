// Structure-of-arrays particle store with a field registry.
//
// Every per-particle array is registered once (name, unit, description,
// whether it is written to frames). The registry is the single owner of
// permutation and compaction: sorting by cell and removing lost particles go
// through it, so a newly added field can never be left unsorted.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <variant>
#include <vector>

#include "damsph/core/types.hpp"

namespace damsph {

struct FieldInfo {
  std::string name;         // output name, e.g. "velocity"
  std::string unit;         // SI unit, e.g. "m/s"
  std::string description;  // one line
  bool output = false;      // written to VTU frames
  // One pointer per component; all components share the type.
  std::variant<std::vector<std::vector<Real>*>, std::vector<std::vector<std::uint32_t>*>,
               std::vector<std::vector<std::uint8_t>*>>
      components;
};

class FieldRegistry {
 public:
  void add_real(std::string name, std::string unit, std::string desc, bool output,
                std::vector<std::vector<Real>*> comps);
  void add_u32(std::string name, std::string unit, std::string desc, bool output,
               std::vector<std::uint32_t>* comp);
  void add_u8(std::string name, std::string unit, std::string desc, bool output,
              std::vector<std::uint8_t>* comp);

  const std::vector<FieldInfo>& fields() const { return fields_; }
  const FieldInfo* find(const std::string& name) const;

  // new[i] = old[perm[i]] for every registered array.
  void apply_permutation(std::span<const std::uint32_t> perm);
  // Resize every registered array (new entries value-initialised).
  void resize(std::size_t n);

 private:
  std::vector<FieldInfo> fields_;
  std::vector<Real> scratch_real_;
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
  VecArray x;   // position, m
  VecArray v;   // velocity, m/s
  Array rho;    // density, kg/m^3
  std::vector<std::uint32_t> id;
  std::vector<std::uint8_t> kind;

  // State at the start of a step, kept by two-stage integrators.
  VecArray x0, v0;
  Array rho0;

  // Rates from the physics.
  VecArray acc;    // dv/dt, m/s^2
  VecArray xsph;   // XSPH velocity correction, m/s
  Array drho;      // drho/dt, kg/m^3/s

  // Derived per-particle quantity, refreshed before each force evaluation.
  Array p;  // pressure, Pa

  Real mass = 0;  // every particle carries the same mass, kg

  FieldRegistry registry;

  Particles();
  Particles(const Particles&) = delete;  // registry holds pointers into members
  Particles& operator=(const Particles&) = delete;

  std::size_t size() const { return rho.size(); }
  void resize(std::size_t n) { registry.resize(n); }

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

  // Bytes held by the registered arrays (capacity), for memory reports.
  std::size_t bytes() const;
};

extern template struct Particles<2>;
extern template struct Particles<3>;

}  // namespace damsph
