#include "damsph/core/particles.hpp"

#include <omp.h>

#include <algorithm>
#include <cstring>
#include <functional>
#include <stdexcept>

#include "damsph/core/check.hpp"

namespace damsph {

void FieldRegistry::add_real(std::string name, std::string unit, std::string desc, bool output, FieldRole role,
                             std::vector<std::vector<Real>*> comps) {
  fields_.push_back({std::move(name), std::move(unit), std::move(desc), output, role, std::move(comps)});
}
void FieldRegistry::add_u32(std::string name, std::string unit, std::string desc, bool output,
                            std::vector<std::uint32_t>* comp) {
  fields_.push_back({std::move(name), std::move(unit), std::move(desc), output, FieldRole::State,
                     std::vector<std::vector<std::uint32_t>*>{comp}});
}
void FieldRegistry::add_u8(std::string name, std::string unit, std::string desc, bool output,
                           std::vector<std::uint8_t>* comp) {
  fields_.push_back({std::move(name), std::move(unit), std::move(desc), output, FieldRole::State,
                     std::vector<std::vector<std::uint8_t>*>{comp}});
}

const FieldInfo* FieldRegistry::find(const std::string& name) const {
  for (const auto& f : fields_)
    if (f.name == name) return &f;
  return nullptr;
}

namespace {
// The arrays of one element type that a reorder carries, and the S scratch
// arrays they rotate through: phase k gathers arrays kS .. kS + S - 1, array
// j into scratch j (j < S) or into the buffer of array j - S, whose old
// values every thread has read in the phase before. All phases run in one
// parallel region with a barrier between them (a barrier costs half a
// region with passive waiting), so more scratch means fewer barriers.
template <class T>
struct PermuteChain {
  std::vector<std::vector<T>*> arrays;
  std::vector<std::vector<T>*> scratch;

  std::size_t phases() const { return (arrays.size() + scratch.size() - 1) / scratch.size(); }
  // new[i] = old[perm[i]] of the arrays of phase k, for i in [lo, hi).
  void gather(std::size_t k, std::span<const std::uint32_t> perm, std::size_t lo, std::size_t hi) const {
    const std::size_t s = scratch.size();
    for (std::size_t j = k * s; j < std::min(arrays.size(), (k + 1) * s); ++j) {
      const T* src = arrays[j]->data();
      T* dst = j < s ? scratch[j]->data() : arrays[j - s]->data();
      for (std::size_t i = lo; i < hi; ++i) dst[i] = src[perm[i]];
    }
  }
  // After the last phase array j's new values lie in the buffer its phase
  // wrote: swapping each array in turn with its scratch (j mod S) puts them
  // in place and leaves the last arrays' old buffers as the scratch.
  void rotate() {
    for (std::size_t j = 0; j < arrays.size(); ++j) arrays[j]->swap(*scratch[j % scratch.size()]);
  }
};

// Particles in the store: the length of the first field (they all agree).
std::size_t stored_count(const std::vector<FieldInfo>& fields) {
  if (fields.empty()) return 0;
  return std::visit([](const auto& comps) { return comps.empty() ? std::size_t{0} : comps[0]->size(); },
                    fields[0].components);
}

// A reorder with a repeated or out-of-range index would duplicate one
// particle and drop another without any error.
void check_permutation(std::span<const std::uint32_t> perm, std::size_t n) {
  DAMSPH_CHECK(perm.size() <= n, "permutation longer than the store");
  std::vector<bool> seen(n, false);
  for (const auto k : perm) {
    DAMSPH_CHECK(k < n, "permutation index " + std::to_string(k) + " out of range (" + std::to_string(n) + ")");
    DAMSPH_CHECK(!seen[k], "permutation index " + std::to_string(k) + " repeated");
    seen[k] = true;
  }
}

}  // namespace

void FieldRegistry::check_lengths(std::size_t n) const {
  for (const auto& f : fields_)
    std::visit(
        [&](const auto& comps) {
          for (const auto* c : comps)
            DAMSPH_CHECK(c->size() == n, "field '" + f.name + "' has " + std::to_string(c->size()) +
                                             " entries, the store " + std::to_string(n));
        },
        f.components);
}

std::vector<std::vector<Real>*> FieldRegistry::real_scratch() {
  // The Transient arrays are recomputed after every reorder before they
  // are read, so their buffers are free while it runs.
  std::vector<std::vector<Real>*> s;
  for (auto& f : fields_)
    if (f.role == FieldRole::Transient)
      if (auto* c = std::get_if<std::vector<std::vector<Real>*>>(&f.components))
        s.insert(s.end(), c->begin(), c->end());
  if (s.empty()) s.push_back(&scratch_real_);
  return s;
}

void FieldRegistry::apply_permutation(std::span<const std::uint32_t> perm, bool keep_step_state,
                                      std::vector<std::uint32_t>* u32_scratch, const ThreadRanges* split) {
  const ThreadRanges& ranges = ThreadRanges::or_equal(split);
  std::vector<std::uint32_t>& s32 = u32_scratch ? *u32_scratch : scratch_u32_;
  const std::size_t n_before = checks_enabled ? stored_count(fields_) : 0;
  if constexpr (checks_enabled) check_permutation(perm, n_before);
  PermuteChain<Real> reals{{}, real_scratch()};
  PermuteChain<std::uint32_t> u32s{{}, {&s32}};
  PermuteChain<std::uint8_t> u8s{{}, {&scratch_u8_}};
  for (auto& f : fields_) {
    const bool carry = f.role == FieldRole::State || (f.role == FieldRole::StepState && keep_step_state);
    if (!carry) continue;
    std::visit(
        [&](auto& comps) {
          for (auto* c : comps) {
            DAMSPH_CHECK(c->size() == n_before, "field '" + f.name + "' has " + std::to_string(c->size()) +
                                                    " entries before the reorder, the store " +
                                                    std::to_string(n_before));
            using T = typename std::remove_pointer_t<std::decay_t<decltype(c)>>::value_type;
            if constexpr (std::is_same_v<T, Real>) reals.arrays.push_back(c);
            if constexpr (std::is_same_v<T, std::uint32_t>) u32s.arrays.push_back(c);
            if constexpr (std::is_same_v<T, std::uint8_t>) u8s.arrays.push_back(c);
          }
        },
        f.components);
  }
  const std::size_t n = perm.size();
  // Phase 0 writes the scratch; the later phases write arrays of n_before >= n.
  auto fit = [n](auto& chain) {
    for (auto* a : chain.scratch) a->resize(std::max(a->size(), n));
  };
  fit(reals);
  fit(u32s);
  fit(u8s);
  const std::size_t phases = std::max({reals.phases(), u32s.phases(), u8s.phases()});
#pragma omp parallel
  {
    const auto r = ranges.range(omp_get_thread_num(), omp_get_num_threads(), n);
    for (std::size_t k = 0; k < phases; ++k) {
      reals.gather(k, perm, r.lo, r.hi);
      u32s.gather(k, perm, r.lo, r.hi);
      u8s.gather(k, perm, r.lo, r.hi);
      if (k + 1 < phases) {  // the region's end waits for the last
#pragma omp barrier
      }
    }
  }
  reals.rotate();
  u32s.rotate();
  u8s.rotate();
  resize(perm.size());  // fields not carried, and the scratch lender
  check_lengths(perm.size());
}

void FieldRegistry::resize(std::size_t n) {
  // One array a task: growing the store touches its new pages, and the
  // page faults of a large store (setup, checkpoint reads) then run on
  // every core instead of one.
  std::vector<std::function<void()>> jobs;
  for (auto& f : fields_)
    std::visit(
        [&](auto& comps) {
          for (auto* c : comps)
            if (c->size() != n) jobs.emplace_back([c, n] { c->resize(n); });
        },
        f.components);
  if (jobs.empty()) return;  // a reorder that keeps every particle
  const auto count = static_cast<std::ptrdiff_t>(jobs.size());
#pragma omp parallel for schedule(dynamic, 1) if (count > 1)
  for (std::ptrdiff_t k = 0; k < count; ++k) jobs[static_cast<std::size_t>(k)]();
}

namespace {
// f(data pointer, element size, array length) for every registered array.
template <class Fields, class F>
void each_array(Fields& fields, F&& f) {
  for (auto& fi : fields)
    std::visit(
        [&](auto& comps) {
          for (auto* c : comps) f(reinterpret_cast<std::byte*>(c->data()), sizeof(*c->data()), c->size());
        },
        fi.components);
}
}  // namespace

// f(an element of `size` bytes), so the copies of an array's elements are
// fixed-size moves (a memcpy call per element is several times slower).
template <class F>
void with_element(std::size_t size, F&& f) {
  switch (size) {
    case 8: return f(std::uint64_t{});
    case 4: return f(std::uint32_t{});
    case 1: return f(std::uint8_t{});
    default: throw std::logic_error("particle arrays hold 1, 4 or 8-byte values");
  }
}

std::size_t FieldRegistry::record_bytes() const {
  std::size_t b = 0;
  each_array(fields_, [&](const std::byte*, std::size_t size, std::size_t) { b += size; });
  return b;
}

void FieldRegistry::pack(std::span<const std::uint32_t> which, std::vector<std::byte>& out) const {
  std::size_t at = out.size();
  out.resize(at + which.size() * record_bytes());
  each_array(fields_, [&](const std::byte* data, std::size_t size, std::size_t) {
    with_element(size, [&](auto t) {
      constexpr std::size_t z = sizeof(t);
      for (const std::uint32_t i : which) {
        std::memcpy(out.data() + at, data + i * z, z);
        at += z;
      }
    });
  });
}

void FieldRegistry::unpack(std::span<const std::byte> in, std::span<const std::uint32_t> dest) {
  DAMSPH_CHECK(in.size() == dest.size() * record_bytes(), "unpack: the buffer is not whole particles");
  std::size_t at = 0;
  each_array(fields_, [&](std::byte* data, std::size_t size, std::size_t n) {
    with_element(size, [&](auto t) {
      constexpr std::size_t z = sizeof(t);
      for (const std::uint32_t i : dest) {
        DAMSPH_CHECK(i < n, "unpack: index past the store");
        std::memcpy(data + i * z, in.data() + at, z);
        at += z;
      }
    });
  });
}

void FieldRegistry::compact(std::span<const std::uint32_t> keep) {
  for (std::size_t k = 1; k < keep.size(); ++k) DAMSPH_CHECK(keep[k - 1] < keep[k], "compact: keep not increasing");
  // keep[k] >= k: moving forward never overwrites a value still to be read.
  each_array(fields_, [&](std::byte* data, std::size_t size, std::size_t) {
    with_element(size, [&](auto t) {
      constexpr std::size_t z = sizeof(t);  // a fixed-size memcpy: one move, no aliasing question
      for (std::size_t k = 0; k < keep.size(); ++k) std::memcpy(data + k * z, data + keep[k] * z, z);
    });
  });
  resize(keep.size());
}

void FieldRegistry::shrink_to_fit() {
  for (auto& f : fields_)
    std::visit(
        [](auto& comps) {
          for (auto* c : comps) c->shrink_to_fit();
        },
        f.components);
  scratch_real_.shrink_to_fit();
  scratch_u32_.shrink_to_fit();
  scratch_u8_.shrink_to_fit();
}

namespace {
// One pointer per component of a vector field, as the registry takes them.
template <std::size_t N>
std::vector<std::vector<Real>*> comps(std::array<std::vector<Real>, N>& a) {
  std::vector<std::vector<Real>*> r;
  r.reserve(N);
  for (auto& c : a) r.push_back(&c);
  return r;
}

// Registers an optional vector field the first time it is asked for (`on`
// records that) and sizes it to the store's n particles.
template <std::size_t N>
void add_optional(FieldRegistry& reg, bool& on, std::array<std::vector<Real>, N>& a, const char* name, const char* unit,
                  const char* desc, FieldRole role, std::size_t n) {
  if (on) return;
  on = true;
  reg.add_real(name, unit, desc, false, role, comps(a));
  reg.resize(n);
}
}  // namespace

template <int Dim>
Particles<Dim>::Particles() {
  using R = FieldRole;
  registry.add_real("position", "m", "particle position", false, R::State, comps(x));
  registry.add_real("velocity", "m/s", "particle velocity", true, R::State, comps(v));
  registry.add_real("density", "kg/m^3", "particle density", true, R::State, {&rho});
  registry.add_real("pressure", "Pa", "pressure from the equation of state", true, R::Transient, {&p});
  registry.add_u8("kind", "", "0 fluid, 1 boundary", true, &kind);
  registry.add_u32("id", "", "particle id, stable over the run", true, &id);
  registry.add_u8("body", "", "0 fluid, 1 tank, 2 + k obstacle k", true, &body);
  registry.add_real("acceleration", "m/s^2", "dv/dt from the last force evaluation", false, R::Transient, comps(acc));
  registry.add_real("drho_dt", "kg/m^3/s", "continuity rate", false, R::Transient, {&drho});
  registry.add_real("velocity_n", "m/s", "velocity at step start", false, R::StepState, comps(v_n));
  registry.add_real("density_n", "kg/m^3", "density at step start", false, R::StepState, {&rho_n});
}

template <int Dim>
void Particles<Dim>::enable_step_positions() {
  add_optional(registry, step_positions_, x_n, "position_n", "m", "position at step start", FieldRole::StepState,
               size());
}

template <int Dim>
void Particles<Dim>::enable_xsph() {
  add_optional(registry, xsph_, xsph, "xsph", "m/s", "XSPH velocity correction", FieldRole::Transient, size());
}

template <int Dim>
void Particles<Dim>::enable_history() {
  if (history_) return;
  history_ = true;
  registry.add_real("acceleration_prev", "m/s^2", "dv/dt of the previous step", false, FieldRole::State,
                    comps(acc_prev));
  registry.add_real("acceleration_n", "m/s^2", "dv/dt at step start", false, FieldRole::State, comps(acc_n));
  registry.add_real("drho_dt_prev", "kg/m^3/s", "continuity rate of the previous step", false, FieldRole::State,
                    {&drho_prev});
  registry.add_real("drho_dt_n", "kg/m^3/s", "continuity rate at step start", false, FieldRole::State, {&drho_n});
  registry.resize(size());
}

template <int Dim>
void Particles<Dim>::enable_ghosts() {
  add_optional(registry, ghosts_, ghost, "ghost_offset", "m", "wall particle to its mirror node in the fluid",
               FieldRole::State, size());
}

template <int Dim>
void Particles<Dim>::enable_wall_normals() {
  if (wall_normals_) return;
  wall_normals_ = true;
  registry.add_real("wall_normal", "-", "outward unit normal of a repulsive surface particle", false, FieldRole::State,
                    comps(wall_normal));
  registry.add_real("wall_spacing", "m", "tangential spacing of a repulsive surface particle", false, FieldRole::State,
                    {&wall_spacing});
  registry.add_real("wall_weight", "-", "partition weight of a repulsive surface particle", false, FieldRole::State,
                    {&wall_weight});
  registry.resize(size());
  enable_normal_ref();
}

template <int Dim>
void Particles<Dim>::enable_normal_ref() {
  if (!motion_ || !wall_normals_) return;
  add_optional(registry, normal_ref_, n_ref, "reference_normal", "-",
               "wall normal of a moving repulsive surface particle at zero angle", FieldRole::State, size());
}

template <int Dim>
void Particles<Dim>::enable_motion() {
  if (motion_) return;
  add_optional(registry, motion_, x_ref, "reference_position", "m",
               "position of a moving wall particle at zero displacement", FieldRole::State, size());
  enable_normal_ref();
}

template <int Dim>
void Particles<Dim>::same_fields_as(const Particles& o) {
  for (const auto& f : o.registry.fields()) {
    if (f.name == "position_n") enable_step_positions();
    if (f.name == "xsph") enable_xsph();
    if (f.name == "acceleration_prev") enable_history();
    if (f.name == "ghost_offset") enable_ghosts();
    if (f.name == "wall_normal") enable_wall_normals();
    if (f.name == "reference_position") enable_motion();
  }
  mass = o.mass;
  const auto& a = registry.fields();
  const auto& b = o.registry.fields();
  DAMSPH_CHECK(a.size() == b.size(), "same_fields_as: another set of fields");
  for (std::size_t k = 0; k < a.size() && k < b.size(); ++k)
    DAMSPH_CHECK(a[k].name == b[k].name, "same_fields_as: field " + b[k].name + " in another place");
}

template <int Dim>
std::size_t Particles<Dim>::bytes() const {
  std::size_t b = 0;
  for (const auto& f : registry.fields())
    std::visit(
        [&](const auto& comps) {
          for (const auto* c : comps) b += c->capacity() * sizeof(typename std::decay_t<decltype(*c)>::value_type);
        },
        f.components);
  return b + registry.scratch_bytes();
}

template <int Dim>
std::size_t Particles<Dim>::bytes_per_particle() const {
  std::size_t b = 0;
  for (const auto& f : registry.fields())
    std::visit(
        [&](const auto& comps) {
          b += comps.size() * sizeof(typename std::decay_t<decltype(*comps.front())>::value_type);
        },
        f.components);
  return b;
}

template struct Particles<2>;
template struct Particles<3>;

}  // namespace damsph
