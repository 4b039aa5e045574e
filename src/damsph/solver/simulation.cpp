#include "damsph/solver/simulation.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <array>
#include <chrono>
#include <cmath>

#include "damsph/core/check.hpp"
#include "damsph/geometry/setup.hpp"
#include "damsph/output/sensors.hpp"
#include "damsph/solver/memory.hpp"

namespace damsph {

namespace {
template <int Dim>
KernelOption<Dim> make_kernel(const CaseConfig& c) {
  switch (c.physics.kernel) {
    case KernelKind::CubicSpline: return CubicSpline<Dim>(c.h);
    case KernelKind::Quadratic: return Quadratic<Dim>(c.h);
    case KernelKind::Gaussian: return Gaussian<Dim>(c.h);
    case KernelKind::Wendland: break;
  }
  return Wendland<Dim>(c.h);
}

ViscosityOption make_viscosity(const CaseConfig& c) {
  const auto& v = c.physics.viscosity;
  switch (v.model) {
    case ViscosityKind::Laminar: return LaminarViscosity(v.nu0, c.h);
    case ViscosityKind::LaminarSps: return LaminarSps(v.nu0, c.h, c.particles.dx, v.cs, v.ci);
    case ViscosityKind::Riemann: return RiemannDissipation(v.eta, v.alpha, c.h);
    case ViscosityKind::Artificial: break;
  }
  return ArtificialViscosity(v.alpha, c.h);
}

DiffusionOption make_diffusion(const CaseConfig& c) {
  const auto& d = c.physics.density_diffusion;
  switch (d.model) {
    case DiffusionKind::MolteniColagrossi: return MolteniColagrossi(d.delta, c.h, c.physics.c0);
    case DiffusionKind::Fourtakas:
      return Fourtakas(d.delta, c.h, c.physics.c0, c.physics.rho0, c.physics.gravity, c.tait_b, c.physics.gamma);
    case DiffusionKind::None: break;
  }
  return NoDiffusion{};
}

IntegratorOption make_integrator(const CaseConfig& c) {
  const Real floor = c.physics.rho0;
  switch (c.time.integrator) {
    case IntegratorKind::Symplectic: return Symplectic(floor);
    case IntegratorKind::Verlet: return Verlet(floor, c.time.verlet_euler_every);
    case IntegratorKind::Beeman: return Beeman(floor);
    case IntegratorKind::PredictorCorrector: break;
  }
  return PredictorCorrector(floor);
}

// Refuses a case too large for the memory before the first member allocates.
const CaseConfig& fits_in_memory(const CaseConfig& c) {
  require_memory(c);
  return c;
}

template <int Dim>
Vec<Dim> lo_of(const Box& b) {
  Vec<Dim> v;
  for (int d = 0; d < Dim; ++d) v[d] = b.lo[d];
  return v;
}
template <int Dim>
Vec<Dim> hi_of(const Box& b) {
  Vec<Dim> v;
  for (int d = 0; d < Dim; ++d) v[d] = b.hi[d];
  return v;
}
}  // namespace

template <int Dim>
Simulation<Dim>::Simulation(const CaseConfig& c)
    : cfg_(fits_in_memory(c)),
      P_(std::make_unique<Particles<Dim>>()),
      eos_(c.physics.rho0, c.physics.c0, c.physics.gamma),
      kernel_(make_kernel<Dim>(c)),
      viscosity_(make_viscosity(c)),
      diffusion_(make_diffusion(c)),
      integrator_(make_integrator(c)),
      domain_(particle_domain<Dim>(c)),
      cells_(lo_of<Dim>(domain_), hi_of<Dim>(domain_), 2 * c.h) {
  if (c.dimension != Dim) throw std::logic_error("Simulation dimension does not match the case");
  build_particles<Dim>(cfg_, *P_);
  check_sensors_on_walls<Dim>(cfg_, *P_);
  if (c.physics.xsph_epsilon > 0) P_->enable_xsph();
  if (std::holds_alternative<Beeman>(integrator_)) P_->enable_history();
  if (std::visit([](const auto& i) { return i.saves_positions; }, integrator_)) P_->enable_step_positions();
  if (c.physics.kernel_correction) kgc_.emplace();
  floating_mask_.assign(c.obstacles.size() + 2, 0);
  for (std::size_t k = 0; k < c.obstacles.size(); ++k) {
    const auto& o = c.obstacles[k];
    Vec<Dim> lo, hi;
    obstacle_bounds<Dim>(o, lo, hi);
    body_ref_.push_back((lo + hi) * Real(0.5));
    floating_of_obstacle_.push_back(o.floating ? static_cast<int>(floating_.size()) : -1);
    if (o.floating) {
      floating_.push_back(make_floating_body<Dim>(o, k, c.particles.dx));
      floating_pose_.push_back(floating_.back().pose());
      floating_mask_[k + 2] = 1;
      body_ref_.back() = floating_.back().com0;  // moments about the centre of mass
    }
  }
  moving_bodies_ = P_->has_motion();
  if (moving_bodies_) move_bodies(0);
  initial_fluid_ = fluid_count();
  const auto e0 = fluid_totals(*this);
  initial_energy_ = e0.kinetic + e0.potential;
  rate_params_.gravity = c.physics.gravity;
  rate_params_.xsph_eps = c.physics.xsph_epsilon;
  rate_params_.h = c.h;
  if (const auto& t = c.physics.tensile_correction; t.model == TensileKind::Monaghan)
    rate_params_.tensile = {t.epsilon, t.epsilon_positive, t.exponent, c.particles.dx};
  rate_params_.walls = WallModel::from_case<Dim>(c);
}

template <int Dim>
std::size_t Simulation<Dim>::fluid_count() const {
  std::size_t n = 0;
  for (auto k : P_->kind) n += k == static_cast<std::uint8_t>(Kind::Fluid);
  return n;
}

template <int Dim>
double Simulation<Dim>::bytes_per_particle() const {
  const double n = static_cast<double>(std::max<std::size_t>(1, P_->size()));
  const auto search = cells_.bytes() + (perm_.capacity() + cell_scratch_.capacity()) * sizeof(std::uint32_t);
  return (static_cast<double>(P_->bytes()) + static_cast<double>(search)) / n;
}

// Sort by cell before every evaluation: neighbours become contiguous in
// memory and the cell ranges stay exact after particles move. Within a cell
// by id, so the order (and every neighbour sum) depends on where the
// particles are, not on which rank held them before.
template <int Dim>
void Simulation<Dim>::sort_by_cell(bool keep_step_state) {
  if (decomposed_) redistribute();  // the migration and the halo first
  const PositionsView<Dim> X = P_->positions();
  cells_.build(X, perm_, cell_scratch_, P_->kind, &P_->threads);
  cells_.order_cells_by(P_->id, perm_);
  cells_match_store_ = true;
  if (decomposed_) {  // each particle's place in the whole store's order (cell_scratch_ is the reorder's scratch)
    keys_.resize(perm_.size());
    for (std::size_t k = 0; k < perm_.size(); ++k)
      keys_[k] = (std::uint64_t{cell_scratch_[perm_[k]]} << 32) | P_->id[perm_[k]];
  }
  P_->registry.apply_permutation(perm_, keep_step_state, &cell_scratch_, &P_->threads);
  if (decomposed_) mark_halo(perm_);
}

template <int Dim>
void Simulation<Dim>::refresh_pressure() {
  auto& P = *P_;
  for_each_in_ranges(P.threads, P.size(), [&](std::size_t i) { P.p[i] = eos_.pressure(P.rho[i]); });
}

template <int Dim>
int Simulation<Dim>::evaluations_per_step() const {
  return std::visit([](const auto& i) { return i.evaluations_per_step; }, integrator_);
}

template <int Dim>
RateLimits Simulation<Dim>::evaluate_rates(bool keep_step_state) {
  if (whole_) throw std::logic_error("evaluate_rates: the whole store is out (disperse() first)");
  sort_by_cell(keep_step_state);
  ++evaluations_;
  rates_valid_ = true;
  if (decomposed_) {
    // The pass computes this rank's particles only; the halo is there as
    // their neighbours (and for the passes before the rates: wall states,
    // corrections) and leaves right after it.
    pass_heat_ = ExactSum{};
    rate_params_.blocks = RateBlocks{0, std::numeric_limits<std::size_t>::max(), halo_, &pass_heat_};
  } else if (ranks_.size > 1) {
    split_rate_pass();
  }
  pass_start_ = std::chrono::steady_clock::now();
  const RateInputs<Dim> in{eos_, rate_params_, kgc_ ? &*kgc_ : nullptr};
  RateLimits l = std::visit(
      [&](const auto& kernel) { return evaluate_rates_with(kernel, *P_, cells_, viscosity_, diffusion_, in); },
      kernel_);
  if (decomposed_) {
    // Two all-reduces: the limits and the slowest pass (as a minimum of its
    // negative), then the exact sums of the heat and the pass times.
    const auto t0 = std::chrono::steady_clock::now();
    const double pass = std::chrono::duration<double>(t0 - pass_start_).count();
    std::array<Real, 3> least{l.dt_force, l.dt_cv, -pass};
    ranks_.min(least);
    std::array<ExactSum, 2> sums{pass_heat_, {}};
    sums[1].add(pass);
    ranks_.sum(sums);
    l.dt_force = least[0];
    l.dt_cv = least[1];
    pass_max_seconds_ -= least[2];
    pass_mean_seconds_ += sums[1].value() / ranks_.size;
    l.thermal_rate = sums[0].value();
    if (!hold_halo_) drop_halo();
    exchange_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  } else if (ranks_.size > 1) {
    share_rates(l);
  } else {
    const double pass = std::chrono::duration<double>(std::chrono::steady_clock::now() - pass_start_).count();
    pass_max_seconds_ += pass;
    pass_mean_seconds_ += pass;
  }
  return l;
}

// A block's cost: its fluid particles do the full pair sums, wall particles
// at most a continuity sum over fluid neighbours (counted an eighth). The
// store is sorted by cell, so a rank's contiguous blocks are a region of
// space, and the split follows the water.
template <int Dim>
void Simulation<Dim>::split_rate_pass() {
  const auto t0 = std::chrono::steady_clock::now();
  const auto& P = *P_;
  const std::size_t n = P.size();
  const std::size_t blocks = (n + rate_block - 1) / rate_block;
  if (!frozen_split_ || rank_blocks_.empty() || rank_blocks_.back().hi != blocks) {
    block_cost_.assign(blocks, 0);
    for (std::size_t i = 0; i < n; ++i) block_cost_[i / rate_block] += P.is_fluid(i) ? 8 : 1;
    rank_blocks_ = split_balanced(block_cost_, ranks_.size);
  }
  pass_heat_ = ExactSum{};
  const IndexRange mine = rank_blocks_[static_cast<std::size_t>(ranks_.rank)];
  rate_params_.blocks = RateBlocks{mine.lo, mine.hi, {}, &pass_heat_};
  split_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Every rank computed its blocks from the same state: gathering the rates
// gives each rank the bits one rank computes alone. One all-gather per
// evaluation (the latency, not the volume, is what costs on a busy node):
// each rank's part packs its particles' rates field by field, its time in
// the pass (for the imbalance figure only) and its two time-step limits.
// The minima are exact, and so is the heat's sum over the ranks (ExactSum).
template <int Dim>
void Simulation<Dim>::share_rates(RateLimits& l) {
  const auto t0 = std::chrono::steady_clock::now();
  const double pass_seconds = std::chrono::duration<double>(t0 - pass_start_).count();
  auto& P = *P_;
  const std::size_t n = P.size();
  std::vector<std::span<Real>> fields{P.drho};
  for (int d = 0; d < Dim; ++d) fields.emplace_back(P.acc[d]);
  // Without XSPH there are no xsph arrays: nothing to send (2 of 5 values
  // per particle in 2D).
  if (P.has_xsph())
    for (int d = 0; d < Dim; ++d) fields.emplace_back(P.xsph[d]);
  const std::size_t ranks = rank_blocks_.size();
  std::vector<IndexRange> items(ranks), parts(ranks);
  std::size_t size = 0;
  for (std::size_t r = 0; r < ranks; ++r) {
    items[r] = {std::min(n, rank_blocks_[r].lo * rate_block), std::min(n, rank_blocks_[r].hi * rate_block)};
    const std::size_t count = fields.size() * items[r].size() + 3;
    parts[r] = {size, size + count};
    size += count;
  }
  exchange_.resize(size);
  // One rank's part of exchange_: its rates, then its pass time, dt_force
  // and dt_cv.
  auto each_value = [&](std::size_t r, auto&& f) {
    std::size_t k = parts[r].lo;
    for (auto& field : fields)
      for (std::size_t i = items[r].lo; i < items[r].hi; ++i) f(exchange_[k++], field[i]);
  };
  const auto me = static_cast<std::size_t>(ranks_.rank);
  each_value(me, [](Real& packed, Real value) { packed = value; });
  exchange_[parts[me].hi - 3] = pass_seconds;
  exchange_[parts[me].hi - 2] = l.dt_force;
  exchange_[parts[me].hi - 1] = l.dt_cv;
  ranks_.allgather(exchange_, parts);
  double slowest = 0, total = 0;
  for (std::size_t r = 0; r < ranks; ++r) {
    slowest = std::max(slowest, static_cast<double>(exchange_[parts[r].hi - 3]));
    total += exchange_[parts[r].hi - 3];
  }
  pass_max_seconds_ += slowest;
  pass_mean_seconds_ += total / static_cast<double>(ranks);
  for (std::size_t r = 0; r < ranks; ++r) {
    if (r != me) each_value(r, [](Real packed, Real& value) { value = packed; });
    l.dt_force = std::min(l.dt_force, exchange_[parts[r].hi - 2]);
    l.dt_cv = std::min(l.dt_cv, exchange_[parts[r].hi - 1]);
  }
  ranks_.sum(pass_heat_);
  l.thermal_rate = pass_heat_.value();
  exchange_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Sampling reads the state only: its own cell index (over the solver's grid
// and sort buffers; the store keeps its order), its own kernel-correction
// and viscosity work space (the solver's stay as the last evaluation left
// them), and the pressure, which is transient (every evaluation recomputes
// it before reading it).
template <int Dim>
void Simulation<Dim>::index_for_sampling() {
  const PositionsView<Dim> X = P_->positions();
  // The solver's grid and sort buffers are free between steps (each step
  // sorts before it reads them): the index borrows them.
  sample_cells_.emplace(cells_, X, perm_, cell_scratch_, P_->kind);
  cells_match_store_ = false;
  refresh_pressure();
}

// Wall particles whose body passes `bodies` (indexed by particle body id;
// null: every wall), in store order, so per-body sums keep their order.
template <int Dim>
std::vector<std::uint32_t> Simulation<Dim>::wall_particles(const std::vector<std::uint8_t>* bodies) const {
  const auto& P = *P_;
  std::vector<std::uint32_t> t;
  const bool part = holds_part() && halo_.size() == P.size();  // the halo held: another rank's
  for (std::size_t i = 0; i < P.size(); ++i)
    if (!P.is_fluid(i) && (!bodies || (*bodies)[P.body[i]]) && !(part && halo_[i] != 0))
      t.push_back(static_cast<std::uint32_t>(i));
  return t;
}

template <int Dim>
std::vector<Vec<Dim>> Simulation<Dim>::sampled_wall_forces(std::span<const std::uint32_t> targets) {
  index_for_sampling();
  return wall_forces_on_index(targets);
}

template <int Dim>
std::vector<Vec<Dim>> Simulation<Dim>::wall_forces_on_index(std::span<const std::uint32_t> targets) {
  if (!sample_visc_) sample_visc_.emplace(viscosity_);
  if (kgc_ && !sample_kgc_) sample_kgc_.emplace();
  const auto& cells = *sample_cells_;
  const auto order = checks_enabled ? P_->id : std::vector<std::uint32_t>{};  // sampling must not reorder
  auto f = std::visit(
      [&](const auto& kernel) {
        if (sample_kgc_) sample_kgc_->prepare(*P_, cells, kernel);
        return boundary_forces_with(kernel, *P_, cells, *sample_visc_, eos_, rate_params_,
                                    sample_kgc_ ? &*sample_kgc_ : nullptr, targets);
      },
      kernel_);
  DAMSPH_CHECK(P_->id == order, "sampling the wall forces reordered the particle store");
  return f;
}

template <int Dim>
Real Simulation<Dim>::close_fluid_fraction(Real distance) {
  // A part counts its own particles, its halo there as their neighbours;
  // several ranks holding the whole store share its particles out. Integer
  // sums: the same for any thread or rank count.
  const auto ranks = static_cast<std::int64_t>(ranks_.size), rank = static_cast<std::int64_t>(ranks_.rank);
  std::int64_t fluid = 0, close = 0;
  with_halo([&](bool part) {
    index_for_sampling();
    const auto& cells = *sample_cells_;
    const PositionsView<Dim> X = P_->positions();
    const Real d2 = distance * distance;
    const auto n = static_cast<std::int64_t>(P_->size());
    const std::int64_t lo = part ? 0 : n * rank / ranks, hi = part ? n : n * (rank + 1) / ranks;
#pragma omp parallel for schedule(dynamic, 1024) reduction(+ : fluid, close)
    for (std::int64_t i = lo; i < hi; ++i) {
      const auto a = static_cast<std::size_t>(i);
      if (!P_->is_fluid(a) || (part && halo_[a] != 0)) continue;
      ++fluid;
      bool near = false;
      cells.for_each_neighbor_split(
          X, a, false, [&](std::size_t, const Vec<Dim>&, Real r2) { near = near || r2 < d2; },
          [](std::size_t, const Vec<Dim>&, Real) {});
      close += near ? 1 : 0;
    }
  });
  if (ranks > 1) {
    std::array<std::uint64_t, 2> counts{static_cast<std::uint64_t>(fluid), static_cast<std::uint64_t>(close)};
    ranks_.sum(counts);
    fluid = static_cast<std::int64_t>(counts[0]);
    close = static_cast<std::int64_t>(counts[1]);
  }
  return fluid > 0 ? static_cast<Real>(close) / static_cast<Real>(fluid) : 0;
}

template <int Dim>
std::vector<Vec<Dim>> Simulation<Dim>::boundary_forces() {
  const auto targets = wall_particles(nullptr);
  const auto f = sampled_wall_forces(targets);
  std::vector<Vec<Dim>> all(P_->size());
  for (std::size_t t = 0; t < targets.size(); ++t) all[targets[t]] = f[t];
  return all;
}

template <int Dim>
std::vector<BodyLoad> Simulation<Dim>::body_loads() {
  // A part's walls near its faces feel the neighbours' fluid: the halo comes
  // in (in the one-rank order: the same forces) and goes after; the sums
  // are over the ranks.
  return with_halo([&](bool) {
    const auto targets = wall_particles(nullptr);
    return sum_loads(targets, sampled_wall_forces(targets));
  });
}

template <int Dim>
std::vector<BodyLoad> Simulation<Dim>::sum_loads(std::span<const std::uint32_t> targets,
                                                 const std::vector<Vec<Dim>>& f) const {
  const auto& P = *P_;
  std::vector<BodyLoad> loads(cfg_.obstacles.size() + 1);
  // Reference points: the tank's interior centre; each obstacle's box centre
  // carried by its prescribed motion.
  for (int d = 0; d < Dim; ++d)
    loads[0].point[static_cast<std::size_t>(d == Dim - 1 ? 2 : d)] =
        0.5 * (cfg_.tank.interior.lo[static_cast<std::size_t>(d)] + cfg_.tank.interior.hi[static_cast<std::size_t>(d)]);
  std::vector<Vec<Dim>> ref(loads.size());
  for (int d = 0; d < Dim; ++d) ref[0][d] = loads[0].point[static_cast<std::size_t>(d == Dim - 1 ? 2 : d)];
  for (std::size_t k = 0; k < cfg_.obstacles.size(); ++k) {
    Vec<Dim> disp, vel;
    obstacle_motion<Dim>(cfg_.obstacles[k], time_, disp, vel);
    ref[k + 1] = body_ref_[k] + disp;
    if (floating_of_obstacle_[k] >= 0) ref[k + 1] = floating_[static_cast<std::size_t>(floating_of_obstacle_[k])].com;
    for (int d = 0; d < Dim; ++d) loads[k + 1].point[static_cast<std::size_t>(d == Dim - 1 ? 2 : d)] = ref[k + 1][d];
  }
  // 3D components straight; 2D (x, z) maps to (x, _, z).
  auto to3 = [](const Vec<Dim>& v) {
    std::array<Real, 3> o{};
    o[0] = v[0];
    o[2] = v[Dim - 1];
    if constexpr (Dim == 3) o[1] = v[1];
    return o;
  };
  // Exact sums (force, then moment components): the same bits in any
  // order, on any rank count.
  std::vector<ExactSum> sums(6 * loads.size());
  for (std::size_t t = 0; t < targets.size(); ++t) {
    const std::size_t i = targets[t];
    if (P.body[i] < 1) continue;
    const std::size_t k = P.body[i] - 1u;
    Vec<Dim> r;
    for (int d = 0; d < Dim; ++d) r[d] = P.x[d][i] - ref[k][d];
    const auto F = to3(f[t]), R = to3(r);
    ExactSum* L = &sums[6 * k];
    for (std::size_t d = 0; d < 3; ++d) L[d].add(F[d]);
    L[3].add(R[1] * F[2] - R[2] * F[1]);
    L[4].add(R[2] * F[0] - R[0] * F[2]);
    L[5].add(R[0] * F[1] - R[1] * F[0]);
  }
  if (holds_part())  // this rank's particles: the sums over all ranks
    ranks_.sum(sums);
  for (std::size_t b = 0; b < loads.size(); ++b)
    for (std::size_t d = 0; d < 3; ++d) {
      loads[b].force[d] = sums[6 * b + d].value();
      loads[b].moment[d] = sums[6 * b + d + 3].value();
    }
  return loads;
}

template <int Dim>
std::vector<Real> Simulation<Dim>::sensor_pressures() {
  if (cfg_.sensors.empty()) return {};
  index_for_sampling();
  const auto order = checks_enabled ? P_->id : std::vector<std::uint32_t>{};  // sampling must not reorder
  const auto& walls = rate_params_.walls;
  const auto& P = *P_;
  PositionsView<Dim> X;
  for (int d = 0; d < Dim; ++d) X[d] = P.x[d];
  if (walls.kind == WallTreatment::Dynamic) {
    // The normal force on each face's particles over its area (sensors.hpp).
    std::vector<SensorFace> faces;
    std::vector<std::uint32_t> targets;
    for (const auto& s : cfg_.sensors) {
      faces.push_back(sensor_face<Dim>(P, *sample_cells_, s, cfg_.particles.dx, 2 * cfg_.h, cfg_.boundary.layers));
      targets.insert(targets.end(), faces.back().particles.begin(), faces.back().particles.end());
    }
    const std::vector<Vec<Dim>> f = wall_forces_on_index(targets);
    std::vector<Real> out;
    std::size_t k = 0;
    for (std::size_t q = 0; q < faces.size(); ++q) {
      out.push_back(face_pressure<Dim>(faces[q], cfg_.sensors[q], std::span(f).subspan(k, faces[q].particles.size())));
      k += faces[q].particles.size();
    }
    DAMSPH_CHECK(P_->id == order, "sampling the sensors reordered the particle store");
    return out;
  }
  auto out = std::visit(
      [&](const auto& kernel) {
        const auto& cells = *sample_cells_;
        if (walls.kind == WallTreatment::Mdbc)
          return sample_sensors<Dim>(cfg_, P, cells, kernel, false, [&](std::size_t j) {
            return eos_.pressure(mdbc_density<Dim>(P, cells, kernel, walls.mdbc.ghost, X, j, 0.5));
          });
        return sample_sensors<Dim>(cfg_, P, cells, kernel, walls.surface_particles(),
                                   [&](std::size_t j) { return P.p[j]; });
      },
      kernel_);
  DAMSPH_CHECK(P_->id == order, "sampling the sensors reordered the particle store");
  return out;
}

template <int Dim>
void Simulation<Dim>::with_wall_state(const std::function<void(std::span<const std::uint8_t>)>& write) {
  const auto& walls = rate_params_.walls;
  if (walls.kind != WallTreatment::Mdbc) {
    refresh_pressure();
    write({});
    return;
  }
  // A part's ghost nodes near its faces read the neighbours' fluid: the halo
  // comes in, in the one-rank order (the same sums), and goes after.
  with_halo([&](bool part) {
    index_for_sampling();
    auto& P = *P_;
    const std::vector<std::uint32_t> targets = wall_particles(nullptr);
    std::vector<Real> rho(targets.size());
    std::visit(
        [&](const auto& kernel) {
          const auto& cells = *sample_cells_;
          const PositionsView<Dim> X = P.positions();
#pragma omp parallel for schedule(dynamic, 256)
          for (std::size_t t = 0; t < targets.size(); ++t)
            rho[t] = mdbc_density<Dim>(P, cells, kernel, walls.mdbc.ghost, X, targets[t]);
        },
        kernel_);
    // Swapped in and out: the stored (step-start) densities come back exactly,
    // so frames never change the solution; pressures follow the densities.
    auto swap_in = [&] {
      for (std::size_t t = 0; t < targets.size(); ++t) std::swap(P.rho[targets[t]], rho[t]);
      for (const std::uint32_t b : targets) P.p[b] = eos_.pressure(P.rho[b]);
    };
    swap_in();
    try {
      write(part ? std::span<const std::uint8_t>(halo_) : std::span<const std::uint8_t>{});
    } catch (...) {
      swap_in();
      throw;
    }
    swap_in();
  });
}

template <int Dim>
std::vector<ProbeSample<Dim>> Simulation<Dim>::probe(const std::vector<Vec<Dim>>& points) {
  index_for_sampling();
  const auto& cells = *sample_cells_;
  const auto& P = *P_;
  const PositionsView<Dim> X = P.positions();
  std::vector<ProbeSample<Dim>> out(points.size());
  const auto order = checks_enabled ? P.id : std::vector<std::uint32_t>{};  // sampling must not reorder
  std::visit(
      [&](const auto& kernel) {
        for (std::size_t q = 0; q < points.size(); ++q) {
          Real sw = 0, sp = 0;
          Vec<Dim> su{};
          cells.for_each_near(X, points[q], no_skip, [&](std::size_t j, const Vec<Dim>&, Real r2) {
            if (P.kind[j] != static_cast<std::uint8_t>(Kind::Fluid)) return;
            const Real w = P.mass / P.rho[j] * kernel.W(std::sqrt(r2));
            sw += w;
            sp += w * P.p[j];
            for (int d = 0; d < Dim; ++d) su[d] += w * P.v[d][j];
          });
          auto& s = out[q];
          s.fraction = sw;
          if (sw > 0) {
            s.pressure = sp / sw;
            s.velocity = su * (1 / sw);
          }
        }
      },
      kernel_);
  DAMSPH_CHECK(P.id == order, "probing reordered the particle store");
  return out;
}

template <int Dim>
Real Simulation<Dim>::choose_dt(const RateLimits& l, DtLimit& which) const {
  which = l.dt_force < l.dt_cv ? DtLimit::Force : DtLimit::Viscous;
  Real dt = cfg_.time.cfl * std::min(l.dt_force, l.dt_cv);
  // Land exactly on the end time.
  const Real left = cfg_.time.end - time_;
  if (dt > left) dt = left;
  return dt;
}

// The step pipeline: neighbours + rates at t^n (when the integrator needs
// them fresh, or the last ones are stale) -> time step from their limits ->
// the integrator's stages, each with neighbours + rates -> thermal energy.
// Health checks and output triggers follow in the caller (run.cpp).
template <int Dim>
StepInfo Simulation<Dim>::step() {
  StepInfo info;
  std::visit(
      [&](auto& integ) {
        using I = std::decay_t<decltype(integ)>;
        // Floating bodies need the fluid's load at the step's start
        // (decomposed: with the pass's halo, the fluid around their walls).
        hold_halo_ = !floating_.empty();
        if (I::fresh_rates || !rates_valid_ || !floating_.empty()) last_limits_ = evaluate_rates(I::keeps_history);
        hold_halo_ = false;
        info.dt = choose_dt(last_limits_, info.limit);
        if (!floating_.empty()) {
          advance_floating(info.dt);
          if (decomposed_) drop_halo();
        }
        // Moving walls take their mid-step place and velocity for the whole step.
        if (moving_bodies_) move_bodies(time_ + 0.5 * info.dt);
        integ.step(*P_, info.dt, [&] { last_limits_ = evaluate_rates(true); });
      },
      integrator_);
  thermal_energy_ += info.dt * last_limits_.thermal_rate;
  time_ += info.dt;
  ++steps_;
  if (cfg_.physics.density_filter.model != FilterModel::None && steps_ % cfg_.physics.density_filter.every == 0)
    apply_density_filter();
  if (cfg_.physics.shifting.model != ShiftingKind::None) apply_shifting(info.dt);
  return info;
}

// The fluid's load on each floating body from the current state (the cell
// list is fresh: evaluate_rates has just sorted), then one rigid-body step;
// the particles take the mid-step pose (move_bodies), as prescribed walls do.
template <int Dim>
void Simulation<Dim>::advance_floating(Real dt) {
  if (!cells_match_store_)
    throw std::logic_error("advance_floating: the cell list is not the store's (no sort since sampling)");
  refresh_pressure();
  const auto targets = wall_particles(&floating_mask_);
  const auto f = std::visit(
      [&](const auto& kernel) {
        return boundary_forces_with(kernel, *P_, cells_, viscosity_, eos_, rate_params_, kgc_ ? &*kgc_ : nullptr,
                                    targets);
      },
      kernel_);
  // Only the floating bodies' particles carry forces here; their moments
  // are about the centres of mass.
  const auto loads = sum_loads(targets, f);
  for (std::size_t b = 0; b < floating_.size(); ++b) {
    auto mid = floating_[b];
    const auto& L = loads[floating_[b].obstacle + 1];
    floating_[b].advance(L.force, L.moment, cfg_.physics.gravity, dt);
    mid.com = (mid.com + floating_[b].com) * Real(0.5);
    mid.vel = floating_[b].vel;
    mid.omega = floating_[b].omega;
    mid.rot = floating_[b].rot;
    if constexpr (Dim == 2) {
      const Real a = 0.5 * (mid.angle + floating_[b].angle), c = std::cos(a), s = std::sin(a);
      mid.rot = {c, -s, 0, s, c, 0, 0, 0, 1};
    }
    floating_pose_[b] = mid.pose();
  }
}

template <int Dim>
void Simulation<Dim>::move_bodies(Real t) {
  auto& P = *P_;
  std::vector<BodyPose<Dim>> pose(cfg_.obstacles.size());
  for (std::size_t k = 0; k < cfg_.obstacles.size(); ++k)
    pose[k] = floating_of_obstacle_[k] >= 0 ? floating_pose_[static_cast<std::size_t>(floating_of_obstacle_[k])]
                                            : obstacle_pose<Dim>(cfg_.obstacles[k], t);
  for_each_in_ranges(P.threads, P.size(), [&](std::size_t i) {
    if (P.body[i] < 2) return;
    const auto& o = cfg_.obstacles[P.body[i] - 2u];
    if (o.motion.empty() && !o.floating) return;
    Vec<Dim> xr, x, v;
    for (int d = 0; d < Dim; ++d) xr[d] = P.x_ref[d][i];
    const auto& pz = pose[P.body[i] - 2u];
    pz.place(xr, x, v);  // translation, and rotation about the pivot
    for (int d = 0; d < Dim; ++d) {
      P.x[d][i] = x[d];
      P.v[d][i] = v[d];
    }
    if (P.has_wall_normals()) {  // repulsive surface normals turn with the body
      Vec<Dim> nr;
      for (int d = 0; d < Dim; ++d) nr[d] = P.n_ref[d][i];
      const Vec<Dim> n = pz.turn(nr);
      for (int d = 0; d < Dim; ++d) P.wall_normal[d][i] = n[d];
    }
  });
}

template <int Dim>
void Simulation<Dim>::apply_density_filter() {
  const bool history = std::visit([](const auto& i) { return i.keeps_history; }, integrator_);
  rates_valid_ = false;
  const FilterKind kind = cfg_.physics.density_filter.model == FilterModel::Mls ? FilterKind::Mls : FilterKind::Shepard;
  sort_by_cell(history);
  // p is transient (refreshed before it is read): a free buffer for the filter.
  std::visit([&](const auto& kernel) { filter_density<Dim>(*P_, cells_, kernel, kind, P_->p); }, kernel_);
  if (decomposed_) drop_halo();
}

// Shifting moves particles by a small fraction of dx and leaves the store's
// order alone (an index, not a sort), so the rates in the store stay valid
// for the integrators that reuse them: shifting is split from the step.
template <int Dim>
void Simulation<Dim>::apply_shifting(Real dt) {
  const auto& s = cfg_.physics.shifting;
  if (decomposed_) gather_halo_in_place();
  const Real speed = decomposed_ ? ranks_.max(max_fluid_speed(*P_)) : max_fluid_speed(*P_);
  const Real D = shifting_strength(s, cfg_.h, speed, dt);
  PositionsView<Dim> X;
  for (int d = 0; d < Dim; ++d) X[d] = P_->x[d];
  const IndexCells<Dim> index(cells_, X, perm_, cell_scratch_, P_->kind);
  cells_match_store_ = false;
  std::visit(
      [&](const auto& kernel) {
        last_shift_ = shift_particles<Dim>(*P_, index, kernel, s, D, cfg_.particles.dx, shift_scratch_);
      },
      kernel_);
  if (decomposed_) drop_halo();
}

namespace {
// A floating body has no contact with the walls: stop when its centre
// leaves the tank (it would pass through them) or its state is not finite.
template <int Dim>
std::optional<Instability> floating_health(const std::vector<FloatingBody<Dim>>& bodies, const CaseConfig& cfg,
                                           Real time, long step) {
  for (const auto& B : bodies) {
    bool ok = true;
    for (int d = 0; d < Dim; ++d) {
      const auto k = static_cast<std::size_t>(d);
      ok = ok && std::isfinite(B.com[d]) && std::isfinite(B.vel[d]) && B.com[d] > cfg.tank.interior.lo[k] &&
           B.com[d] < cfg.tank.interior.hi[k];
    }
    if (!ok) {
      std::string at;
      for (int d = 0; d < Dim; ++d) at += fmt::format("{}{:.4g}", d ? ", " : "", B.com[d]);
      return Instability{time, step, 0,
                         fmt::format("floating obstacle '{}' left the tank or lost a finite state: centre of mass at "
                                     "({}) m (there is no solid-solid contact)",
                                     cfg.obstacles[B.obstacle].name, at)};
    }
  }
  return std::nullopt;
}

// Whether particle i's state is finite and its density within the case's
// bounds: the scan of every particle every step, so branch-free and inline.
template <int Dim>
inline bool healthy(const Particles<Dim>& P, std::size_t i, Real rho_lo, Real rho_hi) {
  bool finite = std::isfinite(P.rho[i]);
  for (int d = 0; d < Dim; ++d) finite = finite & std::isfinite(P.x[d][i]) & std::isfinite(P.v[d][i]);
  return finite & (P.rho[i] >= rho_lo) & (P.rho[i] <= rho_hi);
}

// Why particle i's state is unhealthy (not finite, or its density outside
// the case's bounds), or nothing.
template <int Dim>
std::optional<std::string> unhealthy(const Particles<Dim>& P, std::size_t i, Real rho_lo, Real rho_hi) {
  if (healthy(P, i, rho_lo, rho_hi)) return std::nullopt;
  bool finite = std::isfinite(P.rho[i]);
  for (int d = 0; d < Dim; ++d) finite = finite && std::isfinite(P.x[d][i]) && std::isfinite(P.v[d][i]);
  std::string where = "(";
  for (int d = 0; d < Dim; ++d) where += fmt::format("{}{:.4g}", d ? ", " : "", P.x[d][i]);
  where += ") m";
  if (!finite) return fmt::format("non-finite position, velocity or density at {}", where);
  return fmt::format(
      "density {:.6g} kg/m^3 outside [{:.6g}, {:.6g}] at {} "
      "(time step too large or speed of sound too low)",
      P.rho[i], rho_lo, rho_hi, where);
}
}  // namespace

// Decomposed, each rank first looks at its own particles only; where any
// rank finds one to remove or one unhealthy (rare: a leak, an outflow, the
// end of a run), or the energy check fails, the check runs on the whole
// store, the code, bits and messages of one rank, and each rank takes its
// part of what is left.
template <int Dim>
std::optional<Instability> Simulation<Dim>::check_health() {
  bool trouble = false;
  if (!holds_part()) return check_health_impl(false, trouble);
  (void)check_health_impl(true, trouble);
  if (!ranks_.any(trouble) && !energy_gain_exceeded()) return std::nullopt;
  assemble();
  auto bad = check_health_impl(false, trouble);
  disperse();
  return bad;
}

template <int Dim>
std::optional<Instability> Simulation<Dim>::check_health_impl(bool scan_only, bool& trouble) {
  auto& P = *P_;
  const std::size_t n = P.size();
  const auto fluid = static_cast<std::uint8_t>(Kind::Fluid);
  if (auto bad = floating_health(floating_, cfg_, time_, steps_)) {
    trouble = true;
    return bad;
  }

  // Particles that left the domain are removed: through an open side that is
  // outflow; through a closed wall it is a leak, a sign of instability.
  // Every few steps, fluid more than dx/2 inside a tank wall or an obstacle
  // (whatever the wall model) is a leak too, removed and counted the same.
  std::optional<SolidInterior<Dim>> solids;
  std::vector<BodyPose<Dim>> poses;
  if (steps_ % 10 == 0) {
    solids.emplace(cfg_, 0.5 * cfg_.particles.dx);
    for (std::size_t k = 0; k < cfg_.obstacles.size(); ++k)
      poses.push_back(floating_of_obstacle_[k] >= 0 ? floating_pose_[static_cast<std::size_t>(floating_of_obstacle_[k])]
                                                    : obstacle_pose<Dim>(cfg_.obstacles[k], time_));
  }
  auto outside = [&](std::size_t i) {
    bool out = false;
    for (int d = 0; d < Dim; ++d) out = out | (P.x[d][i] < domain_.lo[d]) | (P.x[d][i] > domain_.hi[d]);
    return out;
  };
  auto in_solid = [&](std::size_t i) { return solids && P.kind[i] == fluid && solids->contains(P.pos(i), poses); };

  // One parallel scan over the thread ranges (each thread reads the rows it
  // wrote): the first unhealthy particle in index order, and whether any
  // particle is to be removed; the serial pass below runs only then.
  const Real rho_lo = cfg_.health.rho_min_ratio * cfg_.physics.rho0;
  const Real rho_hi = cfg_.health.rho_max_ratio * cfg_.physics.rho0;
  // With density_out = remove, a fluid particle whose finite density left
  // the bounds (spray torn off a wall, a drop squeezed into a corner) is
  // removed like a leak instead of stopping the run.
  const bool remove_density = cfg_.health.density_out == DensityOut::Remove;
  auto density_out = [&](std::size_t i) {
    return remove_density && P.kind[i] == fluid && std::isfinite(P.rho[i]) && (P.rho[i] < rho_lo || P.rho[i] > rho_hi);
  };
  std::size_t first_bad = n;
  bool any_removed = false;
#pragma omp parallel reduction(min : first_bad) reduction(|| : any_removed)
  {
    const auto r = P.threads.range(omp_get_thread_num(), omp_get_num_threads(), n);
    std::size_t mine = n;  // (the reduction's private copy starts at the largest value, not n)
    for (std::size_t i = r.lo; i < r.hi; ++i) {
      const bool removable = density_out(i);
      if (mine == n && !removable && !healthy(P, i, rho_lo, rho_hi)) mine = i;
      any_removed = any_removed || removable || outside(i) || in_solid(i);
    }
    first_bad = std::min(first_bad, mine);
  }
  if (scan_only) {
    trouble = first_bad < n || any_removed;
    return std::nullopt;
  }
  if (first_bad < n) return Instability{time_, steps_, P.id[first_bad], *unhealthy(P, first_bad, rho_lo, rho_hi)};
  if (auto gain = energy_health(); gain) return gain;
  if (!any_removed) return std::nullopt;

  std::vector<std::uint32_t> keep;
  keep.reserve(n);
  std::optional<std::uint32_t> first_leak, first_density;
  for (std::size_t i = 0; i < n; ++i) {
    if (density_out(i)) {
      ++density_removed_;
      if (!first_density) first_density = P.id[i];
      continue;
    }
    bool leak = in_solid(i), out = leak;
    for (int d = 0; d < Dim; ++d) {
      const bool below = P.x[d][i]<domain_.lo[d], above = P.x[d][i]> domain_.hi[d];
      if (below || above) {
        out = true;
        if (!cfg_.tank.open[static_cast<std::size_t>(d)][above ? 1 : 0]) leak = true;
      }
    }
    if (!out) {
      keep.push_back(static_cast<std::uint32_t>(i));
      continue;
    }
    if (P.kind[i] != fluid) continue;
    if (leak) {
      ++leaked_;
      if (!first_leak) first_leak = P.id[i];
    } else {
      ++outflow_;
    }
  }
  if (keep.size() != n) {
    P.registry.apply_permutation(keep);
    rates_valid_ = false;
  }
  if (static_cast<double>(leaked_ + density_removed_) >
      cfg_.health.max_lost_fraction * static_cast<double>(initial_fluid_))
    return Instability{time_, steps_, first_leak ? *first_leak : first_density.value_or(0),
                       fmt::format("{} fluid particles crossed closed walls and {} were removed for their density "
                                   "(limit {:.3g} % of {})",
                                   leaked_, density_removed_, 100 * cfg_.health.max_lost_fraction, initial_fluid_)};
  return std::nullopt;
}

// Without inflow or moving solids the fluid's kinetic + potential + thermal
// energy is conserved up to the time stepping, XSPH and density diffusion
// (parts in 1e6 over the shipped dam breaks): a gain is energy that a
// numerical instability puts in, often where no density bound is crossed
// yet. Checked every 10 steps.
template <int Dim>
bool Simulation<Dim>::energy_gain_exceeded() const {
  const Real limit = cfg_.health.max_energy_gain;
  if (limit <= 0 || steps_ % 10 != 0 || initial_energy_ <= 0) return false;
  const auto e = fluid_totals(*this);
  return e.kinetic + e.potential + thermal_energy_ - initial_energy_ > limit * initial_energy_;
}

template <int Dim>
std::optional<Instability> Simulation<Dim>::energy_health() const {
  if (!energy_gain_exceeded()) return std::nullopt;
  const Real limit = cfg_.health.max_energy_gain;
  const auto e = fluid_totals(*this);
  const double total = e.kinetic + e.potential + thermal_energy_;
  const auto& P = *P_;
  std::size_t fast = 0;
  Real v2max = -1;
  for (std::size_t i = 0; i < P.size(); ++i)
    if (P.is_fluid(i) && dot(P.vel(i), P.vel(i)) > v2max) {
      v2max = dot(P.vel(i), P.vel(i));
      fast = i;
    }
  std::string where;
  for (int d = 0; d < Dim; ++d) where += fmt::format("{}{:.4g}", d ? ", " : "", P.x[d][fast]);
  const char* unit = Dim == 2 ? "J/m" : "J";
  return Instability{time_, steps_, P.id[fast],
                     fmt::format("the fluid's total energy {:.6g} {} is {:.3g} % above its initial {:.6g} {} (limit "
                                 "{:.3g} %): energy put in by a numerical instability; the fastest fluid particle "
                                 "moves at {:.3g} m/s at ({}) m",
                                 total, unit, 100 * (total / initial_energy_ - 1), initial_energy_, unit, 100 * limit,
                                 std::sqrt(v2max), where)};
}

template <int Dim>
void Simulation<Dim>::save_state(CheckpointWriter& w) const {
  if (holds_part()) throw std::logic_error("save_state: this rank holds its part only (assemble() first)");
  w.pod(time_);
  w.pod(thermal_energy_);
  w.pod(last_limits_);
  w.pod(rates_valid_);
  w.pod(static_cast<std::int64_t>(steps_));
  w.pod(static_cast<std::int64_t>(evaluations_));
  for (auto n : {initial_fluid_, outflow_, leaked_, density_removed_}) w.pod(static_cast<std::uint64_t>(n));
  w.pod(std::visit([](const auto& i) { return i.memory(); }, integrator_));
  w.pod(static_cast<std::uint64_t>(floating_.size()));
  for (std::size_t b = 0; b < floating_.size(); ++b) {
    w.pod(floating_[b]);
    w.pod(floating_pose_[b]);
  }
  const auto& P = *P_;
  w.pod(P.mass);
  w.pod(static_cast<std::uint64_t>(P.size()));
  w.pod(static_cast<std::uint64_t>(P.registry.fields().size()));
  // A field the next step overwrites before it reads it is saved empty:
  // the rates when the integrator evaluates them at the step's start (or
  // they are stale anyway), the start-of-step state when no step carries it
  // over. That is 6 of 14 arrays (2D, Verlet) that no resume needs.
  const auto [fresh_rates, keeps_history] = std::visit(
      [](const auto& i) {
        return std::pair{i.fresh_rates, i.keeps_history};
      },
      integrator_);
  auto needed = [&, fresh_rates = fresh_rates, keeps_history = keeps_history](FieldRole role) {
    if (role == FieldRole::Transient) return rates_valid_ && !fresh_rates;
    if (role == FieldRole::StepState) return keeps_history;
    return true;
  };
  for (const auto& f : P.registry.fields()) {
    w.str(f.name);
    std::visit(
        [&](const auto& comps) {
          w.pod(static_cast<std::uint32_t>(comps.size()));
          for (const auto* c : comps) {
            if (needed(f.role))
              w.vec(*c);
            else
              w.pod(std::uint64_t{0});
          }
        },
        f.components);
  }
}

template <int Dim>
void Simulation<Dim>::load_state(CheckpointReader& r) {
  time_ = r.pod<Real>();
  thermal_energy_ = r.pod<Real>();
  last_limits_ = r.pod<RateLimits>();
  rates_valid_ = r.pod<bool>();
  steps_ = static_cast<long>(r.pod<std::int64_t>());
  evaluations_ = static_cast<long>(r.pod<std::int64_t>());
  initial_fluid_ = static_cast<std::size_t>(r.pod<std::uint64_t>());
  outflow_ = static_cast<std::size_t>(r.pod<std::uint64_t>());
  leaked_ = static_cast<std::size_t>(r.pod<std::uint64_t>());
  density_removed_ = static_cast<std::size_t>(r.pod<std::uint64_t>());
  const auto memory = r.pod<std::int64_t>();
  std::visit([&](auto& i) { i.restore(memory); }, integrator_);
  if (r.pod<std::uint64_t>() != floating_.size()) r.fail("the number of floating bodies differs from the case");
  for (std::size_t b = 0; b < floating_.size(); ++b) {
    floating_[b] = r.pod<FloatingBody<Dim>>();
    floating_pose_[b] = r.pod<BodyPose<Dim>>();
  }
  auto& P = *P_;
  P.mass = r.pod<Real>();
  const auto n = r.pod<std::uint64_t>();
  const auto& fields = P.registry.fields();
  if (r.pod<std::uint64_t>() != fields.size()) r.fail("its particle fields differ from this case's");
  P.resize(static_cast<std::size_t>(n));
  for (const auto& f : fields) {
    if (r.str() != f.name) r.fail("its particle fields differ from this case's (field " + f.name + ")");
    std::visit(
        [&](const auto& comps) {
          if (r.pod<std::uint32_t>() != comps.size()) r.fail("field " + f.name + " has another component count");
          for (auto* c : comps) {
            r.vec(*c);
            // Saved empty: the next step writes it before it reads it.
            if (c->empty() && f.role != FieldRole::State) c->resize(static_cast<std::size_t>(n));
            if (c->size() != n) r.fail("field " + f.name + " has the wrong length");
          }
        },
        f.components);
  }
  if (decomposed_) keep_own_part();  // every rank read the whole store
}

template <int Dim>
FluidTotals fluid_totals(const Simulation<Dim>& sim) {
  const auto& P = sim.particles();
  const auto& c = sim.config();
  const Real floor_z = c.tank.interior.lo[Dim - 1];
  FluidTotals e;
  ExactSum kinetic, potential, mass;
  for (std::size_t i = 0; i < P.size(); ++i) {
    if (!P.is_fluid(i)) {
      ++e.boundary;
      continue;
    }
    ++e.fluid;
    const Real v2 = dot(P.vel(i), P.vel(i));
    kinetic.add(0.5 * P.mass * v2);
    potential.add(P.mass * c.physics.gravity * (P.x[Dim - 1][i] - floor_z));
    mass.add(P.mass);
    e.max_speed = std::max(e.max_speed, std::sqrt(v2));
  }
  if (sim.holds_part()) {  // this rank's part: the sums over all ranks
    const Ranks& R = sim.ranks();
    std::array<ExactSum, 3> sums{kinetic, potential, mass};
    R.sum(sums);
    kinetic = sums[0];
    potential = sums[1];
    mass = sums[2];
    std::array<std::uint64_t, 2> counts{e.fluid, e.boundary};
    R.sum(counts);
    e.fluid = counts[0];
    e.boundary = counts[1];
    e.max_speed = R.max(e.max_speed);
  }
  e.kinetic = kinetic.value();
  e.potential = potential.value();
  e.mass = mass.value();
  return e;
}

template FluidTotals fluid_totals<2>(const Simulation<2>&);
template FluidTotals fluid_totals<3>(const Simulation<3>&);

template class Simulation<2>;
template class Simulation<3>;

}  // namespace damsph
