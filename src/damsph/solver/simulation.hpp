// One simulation: particles, neighbour search, physics options and the step
// pipeline. Library code: no globals, no exit(); errors are exceptions.
#pragma once

#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <variant>
#include <vector>

#include "damsph/case/case_config.hpp"
#include "damsph/core/particles.hpp"
#include "damsph/integrate/integrators.hpp"
#include "damsph/io/checkpoint_file.hpp"
#include "damsph/kernels/kernels.hpp"
#include "damsph/nsearch/cell_list.hpp"
#include "damsph/nsearch/index_cells.hpp"
#include "damsph/parallel/bisection.hpp"
#include "damsph/parallel/ranks.hpp"
#include "damsph/physics/density_diffusion.hpp"
#include "damsph/physics/density_filter.hpp"
#include "damsph/physics/eos.hpp"
#include "damsph/physics/rates.hpp"
#include "damsph/physics/shifting.hpp"
#include "damsph/physics/viscosity.hpp"
#include "damsph/solver/floating.hpp"
#include "damsph/solver/pair_loops.hpp"

namespace damsph {

enum class DtLimit { Force, Viscous };

struct StepInfo {
  Real dt = 0;
  DtLimit limit = DtLimit::Viscous;
};

// Force and moment of the fluid on one solid body: the tank (index 0) or an
// obstacle (index k + 1), N and N m (N/m and N in 2D). 2D runs in the x-z
// plane: force (Fx, 0, Fz), moment about the out-of-plane axis in moment[1].
struct BodyLoad {
  std::array<Real, 3> force{}, moment{};
  std::array<Real, 3> point{};  // where the moment is taken, m
};

// Kernel-interpolated state at a point (Shepard-normalised over fluid
// neighbours). `fraction` = sum_b V_b W: about 1 in water, 0 in air.
template <int Dim>
struct ProbeSample {
  Vec<Dim> velocity{};
  Real pressure = 0;
  Real fraction = 0;
};

// Why a run stopped early: when, where, what.
struct Instability {
  Real time = 0;
  long step = 0;
  std::uint32_t particle_id = 0;
  std::string reason;
};

// Fluid totals for the series, the summary and the energy health check;
// exact sums (ExactSum), so reproducible.
struct FluidTotals {
  double kinetic = 0, potential = 0, mass = 0, max_speed = 0;
  std::size_t fluid = 0, boundary = 0;
};

template <int Dim>
class Simulation {
 public:
  explicit Simulation(const CaseConfig& c);

  const CaseConfig& config() const { return cfg_; }
  Particles<Dim>& particles() { return *P_; }
  const Particles<Dim>& particles() const { return *P_; }
  Real time() const { return time_; }
  long steps() const { return steps_; }
  long force_evaluations() const { return evaluations_; }
  int evaluations_per_step() const;
  // Thermal energy gained by the fluid since t = 0 (J, J/m in 2D), from the
  // thermal-energy equation integrated with the step's rates.
  Real thermal_energy() const { return thermal_energy_; }
  std::size_t fluid_count() const;
  std::size_t initial_fluid_count() const { return initial_fluid_; }
  std::size_t boundary_count() const { return P_->size() - fluid_count(); }
  std::size_t outflow_count() const { return outflow_; }
  std::size_t leaked_count() const { return leaked_; }
  // Fluid particles removed because their density left the health bounds
  // (health.density_out = "remove").
  std::size_t density_removed_count() const { return density_removed_; }
  // Bytes per particle held by the particle store and the neighbour search.
  double bytes_per_particle() const;

  // Advances one step (time step chosen from the current state).
  StepInfo step();
  // Removes particles that left the domain, then checks for NaN, density
  // out of bounds and too many particles lost through closed walls.
  std::optional<Instability> check_health();
  // The energy check of check_health (health.max_energy_gain).
  std::optional<Instability> energy_health() const;

  // Sorts by cell and re-evaluates the rates at the current state (public
  // for tests). keep_step_state = false when the step's saved state is dead.
  RateLimits evaluate_rates(bool keep_step_state = true);
  // The ranks this simulation shares its rate passes with (every rank holds
  // the whole store and steps it identically), and the wall time spent
  // exchanging the rates so far, s.
  const Ranks& ranks() const { return ranks_; }
  double exchange_seconds() const { return exchange_seconds_; }
  // The rate passes' load imbalance so far: the sum over the passes of the
  // slowest rank's time in its blocks over the sum of the ranks' mean (1:
  // balanced, or one rank), and the wall time spent splitting the blocks, s.
  double rate_imbalance() const { return pass_mean_seconds_ > 0 ? pass_max_seconds_ / pass_mean_seconds_ : 1.0; }
  // The ranks' mean time in their part of the rate passes so far, s (on one
  // rank the whole passes): the step's split work, the rest is redundant.
  double rate_pass_seconds() const { return pass_mean_seconds_; }
  double split_seconds() const { return split_seconds_; }
  // Keeps the first pass's split of the blocks while their number stays
  // (the default splits every pass by the blocks' cost): to measure what
  // the rebalancing gains. The bits are the same either way.
  void freeze_rank_split(bool frozen) { frozen_split_ = frozen; }

  // Stage 2 of several ranks, domain decomposition (docs/mpi.md): from here
  // on this rank holds only the particles of its region of cells (a
  // recursive bisection of the cell grid, balanced by cost at every pass, so
  // the regions follow the water), and for each neighbour pass a halo of the
  // other ranks' particles within reach of its own. Within a cell the store
  // is ordered by id, so every neighbour sum, and every result, has the bits
  // of the run on one rank. Works on one rank too (one region).
  void decompose();
  bool decomposed() const { return decomposed_; }
  // Whether particles() is this rank's part only (decomposed, not assembled).
  bool holds_part() const { return decomposed_ && !whole_; }
  // Decomposed: the whole store, in the order one rank holds it, for output
  // and checkpoints (a collective call): on every rank (`to` < 0), or on
  // rank `to` alone, the others keeping their parts as they are. disperse()
  // goes back to this rank's part (no communication): its region of the
  // whole store, or on rank `to` the particles it gave.
  void assemble(int to = -1);
  void disperse();
  // The regions of the ranks (decomposed): a bisection of the cell grid.
  const Bisection<Dim>& partition() const { return bisection_; }
  // Halo particles a rank received for the last pass (decomposed).
  std::size_t last_halo_count() const { return halo_count_; }
  // For tests of the halo: sorts as an evaluation does (decomposed: with
  // the migration and the halo first), then lists, for each particle this
  // rank computes (decomposed: its own), its id in `ids` and the ids of its
  // neighbours within the kernel support in the order a pass visits them.
  // The rates are stale after it (the sort does not carry them).
  std::vector<std::vector<std::uint32_t>> neighbour_lists(std::vector<std::uint32_t>& ids);
  // Particles that moved into or out of this rank's region so far (decomposed).
  std::size_t migrated_count() const { return migrated_; }
  // Brings the pressure field up to date with the densities (for output).
  void refresh_pressure();

  // Sampling (forces, loads, probes) only reads the state: the particle
  // order, the rates and the solver's work space stay as they are, so output
  // settings never change the solution.
  // Force of the fluid on every boundary particle (zero for fluid), N (N/m in 2D).
  std::vector<Vec<Dim>> boundary_forces();
  // boundary_forces() summed per body, with moments about each body's
  // reference point (the centre of its bounding box, moving with it).
  // Exact sums (ExactSum): reproducible in any order. On a part
  // (decomposed) a collective call: every rank gets the sums over all.
  std::vector<BodyLoad> body_loads();
  // Velocity, pressure and fluid fraction at each point.
  std::vector<ProbeSample<Dim>> probe(const std::vector<Vec<Dim>>& points);
  // The pressure at each [[sensor]] of the case, Pa (output/sensors.hpp).
  std::vector<Real> sensor_pressures();
  // The share of the fluid particles that have another fluid particle
  // closer than `distance` (clumping: the initial lattice keeps every pair
  // dx apart). 0 without fluid.
  Real close_fluid_fraction(Real distance);
  // Runs `write` with the wall particles' density and pressure set to the
  // wall-side state the pair loop sees (mDBC: the ghost-node values, which
  // live only inside an evaluation; the integrators carry the step-start
  // value), then restores the stored values bit for bit. For frame writers.
  // `write` gets the particles to leave out: none, or on a part with mDBC
  // the halo that came in for the ghost nodes near its faces (another
  // rank's particles, which that rank writes); it leaves afterwards.
  void with_wall_state(const std::function<void(std::span<const std::uint8_t> skip)>& write);
  // The complete state between two steps (every registered field the next
  // step reads before writing it: the Transient rates where symplectic and
  // Beeman start a step from them; integrator memory, counters, floating
  // bodies) into or out of a checkpoint. load_state expects a Simulation built from the same case.
  void save_state(CheckpointWriter& w) const;
  void load_state(CheckpointReader& r);
  // What the last particle shift did (physics.shifting; zero without it;
  // decomposed: this rank's, its halo counted).
  const ShiftStats& last_shift() const { return last_shift_; }
  // The floating obstacles' rigid-body states, in obstacle order.
  const std::vector<FloatingBody<Dim>>& floating_bodies() const { return floating_; }

 private:
  Real choose_dt(const RateLimits& l, DtLimit& which) const;

  CaseConfig cfg_;
  std::unique_ptr<Particles<Dim>> P_;
  TaitEos eos_;
  KernelOption<Dim> kernel_;
  ViscosityOption viscosity_;
  DiffusionOption diffusion_;
  IntegratorOption integrator_;
  Box domain_;
  CellList<Dim> cells_;
  // Whether cells_ bins the store as it is ordered now: set by every sort,
  // cleared by sampling, which bins into the same grid (see IndexCells).
  bool cells_match_store_ = false;
  // Decomposed: with the migration and the halo before, halo_ after.
  void sort_by_cell(bool keep_step_state);
  // Output sampling's neighbour index (over cells_' grid and the sort
  // buffers) and its own work space (see boundary_forces).
  std::optional<IndexCells<Dim>> sample_cells_;
  std::optional<ViscosityOption> sample_visc_;
  std::optional<KernelCorrection<Dim>> sample_kgc_;
  void index_for_sampling();

  void apply_density_filter();
  // Particle shifting after the step (physics/shifting.hpp); no state of its
  // own, so nothing of it goes into a checkpoint.
  void apply_shifting(Real dt);
  ShiftScratch<Dim> shift_scratch_;
  ShiftStats last_shift_;
  // Places moving obstacles at time t (positions and velocities).
  void move_bodies(Real t);
  bool moving_bodies_ = false;
  std::vector<Vec<Dim>> body_ref_;  // moment reference of obstacle k at t = 0
  // Floating bodies: their states, the mid-step poses their particles take,
  // and which particle bodies they are (indexed by particle body id).
  std::vector<FloatingBody<Dim>> floating_;
  std::vector<BodyPose<Dim>> floating_pose_;
  std::vector<int> floating_of_obstacle_;  // -1: not floating
  std::vector<std::uint8_t> floating_mask_;
  void advance_floating(Real dt);
  // Per-particle forces summed per body (index 0 the tank, k + 1 obstacle k),
  // with moments about each body's reference point (see body_loads).
  std::vector<BodyLoad> sum_loads(std::span<const std::uint32_t> targets, const std::vector<Vec<Dim>>& f) const;
  std::vector<std::uint32_t> wall_particles(const std::vector<std::uint8_t>* bodies) const;
  // The fluid's force on each of `targets` (wall particles), read-only.
  std::vector<Vec<Dim>> sampled_wall_forces(std::span<const std::uint32_t> targets);
  // The same on the sampling index as it stands (index_for_sampling() done).
  std::vector<Vec<Dim>> wall_forces_on_index(std::span<const std::uint32_t> targets);

  // Several ranks: this rank's share of the rate pass's blocks (balanced by
  // their cost) into rate_params_, before the pass; after it, every rank's
  // rates and limits gathered, the heat summed exactly.
  Ranks ranks_ = Ranks::world();
  std::vector<IndexRange> rank_blocks_;
  std::vector<std::size_t> block_cost_;
  ExactSum pass_heat_;          // this rank's part of the pass's heat
  std::vector<Real> exchange_;  // the all-gather's buffer
  double exchange_seconds_ = 0;
  double split_seconds_ = 0;
  double pass_max_seconds_ = 0, pass_mean_seconds_ = 0;
  std::chrono::steady_clock::time_point pass_start_;
  bool frozen_split_ = false;
  void split_rate_pass();
  void share_rates(RateLimits& l);

  // Decomposition (decompose()): keys_ gives each particle of the part its
  // place in the order one rank holds the store (after a sort: cell, then
  // id; after keep_own_part(): the whole store's index).
  bool decomposed_ = false, whole_ = false;
  bool whole_alone_ = false;               // the whole store is out on this rank alone
  std::vector<std::uint32_t> own_places_;  // and this rank's particles are in these places of it
  std::vector<std::uint64_t> keys_;
  Bisection<Dim> bisection_;
  bool split_built_ = false;
  std::int64_t halo_fluid_ = 0, halo_walls_ = 0;         // columns of halo, fluid and walls
  std::vector<std::uint8_t> halo_;                       // per particle of a pass: a neighbour only
  std::vector<typename Bisection<Dim>::Cell> cells_of_;  // each particle's cell, from rebalance()
  std::vector<std::int32_t> owners_;                     // and its region's rank
  std::size_t halo_count_ = 0, migrated_ = 0;
  bool hold_halo_ = false;  // the next evaluation keeps its halo (floating bodies' loads)
  typename Bisection<Dim>::Cell cell_of(std::size_t i) const;
  void rebalance(bool reduce);
  void keep_own_part();
  // carry_keys: the keys go with the particles (no sort follows).
  void redistribute(bool carry_keys = false);
  void gather_halo_in_place();
  // f(halo) with, on a part (halo = true), the halo gathered in place in
  // the one-rank order for the sampling passes that read across its faces,
  // and dropped after, on a throw too.
  template <class F>
  decltype(auto) with_halo(F&& f) {
    if (!holds_part()) return f(false);
    gather_halo_in_place();
    struct Drop {
      Simulation* sim;
      explicit Drop(Simulation* s) : sim(s) {}
      Drop(const Drop&) = delete;
      Drop& operator=(const Drop&) = delete;
      ~Drop() { sim->drop_halo(); }
    } drop(this);
    return f(true);
  }
  void drop_halo();
  void mark_halo(std::span<const std::uint32_t> order);
  // check_health's work; scan_only: only whether anything is to be removed
  // or unhealthy here (into trouble), nothing changed.
  std::optional<Instability> check_health_impl(bool scan_only, bool& trouble);
  bool energy_gain_exceeded() const;

  std::vector<std::uint32_t> perm_, cell_scratch_;
  std::optional<KernelCorrection<Dim>> kgc_;  // when physics.kernel_correction
  RateParams rate_params_;
  Real time_ = 0;
  Real thermal_energy_ = 0;
  RateLimits last_limits_;
  bool rates_valid_ = false;  // the rates in the store match the current order
  long steps_ = 0;
  long evaluations_ = 0;
  std::size_t initial_fluid_ = 0, outflow_ = 0, leaked_ = 0, density_removed_ = 0;
  double initial_energy_ = 0;  // kinetic + potential of the set-up (the same on resume)
};

extern template class Simulation<2>;
extern template class Simulation<3>;

// Kinetic and potential energy (above the tank floor), mass and the fastest
// speed of the fluid, and the particle counts.
template <int Dim>
FluidTotals fluid_totals(const Simulation<Dim>& sim);

}  // namespace damsph
