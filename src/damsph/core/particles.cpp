#include "damsph/core/particles.hpp"

#include <algorithm>

namespace damsph {

void FieldRegistry::add_real(std::string name, std::string unit, std::string desc, bool output,
                             std::vector<std::vector<Real>*> comps) {
  fields_.push_back({std::move(name), std::move(unit), std::move(desc), output, std::move(comps)});
}
void FieldRegistry::add_u32(std::string name, std::string unit, std::string desc, bool output,
                            std::vector<std::uint32_t>* comp) {
  fields_.push_back({std::move(name), std::move(unit), std::move(desc), output,
                     std::vector<std::vector<std::uint32_t>*>{comp}});
}
void FieldRegistry::add_u8(std::string name, std::string unit, std::string desc, bool output,
                           std::vector<std::uint8_t>* comp) {
  fields_.push_back({std::move(name), std::move(unit), std::move(desc), output,
                     std::vector<std::vector<std::uint8_t>*>{comp}});
}

const FieldInfo* FieldRegistry::find(const std::string& name) const {
  for (const auto& f : fields_)
    if (f.name == name) return &f;
  return nullptr;
}

namespace {
// The permutation may be shorter than the arrays: that is how particles are
// removed (perm lists the survivors).
template <class T>
void permute(std::vector<T>& a, std::span<const std::uint32_t> perm, std::vector<T>& scratch) {
  scratch.resize(perm.size());
  const std::size_t n = perm.size();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) scratch[i] = a[perm[i]];
  a.swap(scratch);
}
}  // namespace

void FieldRegistry::apply_permutation(std::span<const std::uint32_t> perm) {
  for (auto& f : fields_) {
    std::visit(
        [&](auto& comps) {
          for (auto* c : comps) {
            using T = typename std::remove_pointer_t<std::decay_t<decltype(c)>>::value_type;
            if constexpr (std::is_same_v<T, Real>) permute(*c, perm, scratch_real_);
            if constexpr (std::is_same_v<T, std::uint32_t>) permute(*c, perm, scratch_u32_);
            if constexpr (std::is_same_v<T, std::uint8_t>) permute(*c, perm, scratch_u8_);
          }
        },
        f.components);
  }
}

void FieldRegistry::resize(std::size_t n) {
  for (auto& f : fields_)
    std::visit(
        [&](auto& comps) {
          for (auto* c : comps) c->resize(n);
        },
        f.components);
}

template <int Dim>
Particles<Dim>::Particles() {
  auto comps = [](VecArray& a) {
    std::vector<std::vector<Real>*> r;
    for (auto& c : a) r.push_back(&c);
    return r;
  };
  registry.add_real("position", "m", "particle position", false, comps(x));
  registry.add_real("velocity", "m/s", "particle velocity", true, comps(v));
  registry.add_real("density", "kg/m^3", "particle density", true, {&rho});
  registry.add_real("pressure", "Pa", "pressure from the equation of state", true, {&p});
  registry.add_u8("kind", "", "0 fluid, 1 boundary", true, &kind);
  registry.add_u32("id", "", "particle id, stable over the run", true, &id);
  registry.add_real("acceleration", "m/s^2", "dv/dt from the last force evaluation", false,
                    comps(acc));
  registry.add_real("drho_dt", "kg/m^3/s", "continuity rate", false, {&drho});
  registry.add_real("xsph", "m/s", "XSPH velocity correction", false, comps(xsph));
  registry.add_real("position_n", "m", "position at step start", false, comps(x0));
  registry.add_real("velocity_n", "m/s", "velocity at step start", false, comps(v0));
  registry.add_real("density_n", "kg/m^3", "density at step start", false, {&rho0});
}

template <int Dim>
std::size_t Particles<Dim>::bytes() const {
  std::size_t b = 0;
  for (const auto& f : registry.fields())
    std::visit(
        [&](const auto& comps) {
          for (const auto* c : comps)
            b += c->capacity() * sizeof(typename std::decay_t<decltype(*c)>::value_type);
        },
        f.components);
  return b;
}

template struct Particles<2>;
template struct Particles<3>;

}  // namespace damsph
