// Stage 2 of several ranks: domain decomposition (Simulation::decompose(),
// docs/mpi.md).
//
// Space is cut into regions of whole cells, one a rank, by recursive
// coordinate bisection of the cell grid (parallel/bisection.hpp), balanced
// by the cost of their particles (a fluid particle 8, a wall particle 1) at
// every pass. (Balancing the passes' measured times instead was tried:
// docs/mpi.md.) Before each neighbour pass a rank sends the particles that
// crossed into another's region (migration) and then copies of its
// particles within reach of another's region (the halo: within halo_fluid_
// cells along every axis for fluid particles, halo_walls_ for walls); after
// the pass the halo goes. The halo is whole cells, every particle of a kind
// in the cells where a pass reads that kind (the cell list bins fluid and
// walls apart), so each cell's run in the sorted store (by cell, then id) is
// the one-rank run: the same candidates in the same order, the same sums.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <numeric>
#include <stdexcept>

#include "damsph/solver/simulation.hpp"

namespace damsph {

template <int Dim>
typename Bisection<Dim>::Cell Simulation<Dim>::cell_of(std::size_t i) const {
  typename Bisection<Dim>::Cell c;
  for (int d = 0; d < Dim; ++d) c[d] = static_cast<std::int32_t>(cells_.cell_coord(P_->x[d][i], d));
  return c;
}

template <int Dim>
void Simulation<Dim>::decompose() {
  if (decomposed_) return;
  // How far a pass reads, in cells: a query spans q = split() each way.
  // The kernel correction and the SPS stresses give each particle values
  // from its own neighbours, which its neighbours read: two queries, walls
  // and fluid. mDBC gives each wall particle read by the rates (one query,
  // or two with those) the density of the fluid around its ghost node, up
  // to the ghost offset g away: the fluid one more query and g deeper; a
  // ghost reads fluid only, so the walls go no deeper.
  const auto& walls = rate_params_.walls;
  const bool chained = kgc_.has_value() || std::holds_alternative<LaminarSps>(viscosity_);
  const bool mdbc = walls.kind == WallTreatment::Mdbc;
  Real ghost = 0;
  if (P_->has_ghosts())
    for (std::size_t i = 0; i < P_->size(); ++i) {
      Real g2 = 0;
      for (int d = 0; d < Dim; ++d) g2 += P_->ghost[d][i] * P_->ghost[d][i];
      ghost = std::max(ghost, std::sqrt(g2));
    }
  const std::int64_t q = cells_.split();
  halo_walls_ = chained ? 2 * q : q;
  halo_fluid_ = halo_walls_ + (mdbc ? q + static_cast<std::int64_t>(std::ceil(ghost / cells_.cell_width())) : 0);
  // Shifting: its second pass reads the first's normals and divergence of
  // each neighbour, every kind: two queries.
  if (cfg_.physics.shifting.model != ShiftingKind::None) {
    halo_walls_ = std::max(halo_walls_, 2 * q);
    halo_fluid_ = std::max(halo_fluid_, 2 * q);
  }
  decomposed_ = true;
  keep_own_part();
}

// Each particle's cell into cells_of_, the regions cut by the particles'
// cost (integers: every rank gets the same tree), each particle's rank into
// owners_. reduce: this rank holds its part only, so the costs
// are summed over the ranks.
template <int Dim>
void Simulation<Dim>::rebalance(bool reduce) {
  const std::size_t n = P_->size();
  cells_of_.resize(n);
  for (std::size_t i = 0; i < n; ++i) cells_of_[i] = cell_of(i);
  if (frozen_split_ && split_built_) {
    owners_.resize(n);
    for (std::size_t i = 0; i < n; ++i) owners_[i] = bisection_.owner(cells_of_[i]);
    return;
  }
  const auto t0 = std::chrono::steady_clock::now();
  typename Bisection<Dim>::Cell extent;
  for (int d = 0; d < Dim; ++d) extent[d] = static_cast<std::int32_t>(cells_.cells_along(d));
  const auto cost = [&](std::size_t i) { return P_->is_fluid(i) ? 8 : 1; };
  bisection_ = Bisection<Dim>::build(cells_of_, cost, extent, ranks_.size, reduce ? &ranks_ : nullptr, &owners_);
  split_built_ = true;
  split_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// From the whole store (set-up, a checkpoint read, a health check on the
// whole): this rank keeps the particles of its region, keyed by their place.
template <int Dim>
void Simulation<Dim>::keep_own_part() {
  auto& P = *P_;
  rebalance(false);
  std::vector<std::uint32_t> keep;
  for (std::size_t i = 0; i < P.size(); ++i)
    if (owners_[i] == ranks_.rank) keep.push_back(static_cast<std::uint32_t>(i));
  keys_.assign(keep.begin(), keep.end());
  P.registry.compact(keep);
  P.registry.shrink_to_fit();  // the whole store's memory goes
  cells_match_store_ = false;
  sample_cells_.reset();
}

namespace {
// Appends the particles of the exchange's buffer to the store, each rank's
// part (packed array by array) on its own.
template <int Dim>
std::size_t append(Particles<Dim>& P, std::span<const std::byte> in, std::span<const IndexRange> parts) {
  const std::size_t rec = P.registry.record_bytes(), n0 = P.size(), count = in.size() / rec;
  P.resize(n0 + count);
  std::vector<std::uint32_t> dest(count);
  std::iota(dest.begin(), dest.end(), static_cast<std::uint32_t>(n0));
  std::size_t first = 0;
  for (const auto& part : parts) {
    const std::size_t k = part.size() / rec;
    P.registry.unpack(in.subspan(part.lo, part.size()), std::span(dest).subspan(first, k));
    first += k;
  }
  return count;
}
}  // namespace

template <int Dim>
void Simulation<Dim>::redistribute(bool carry_keys) {
  const auto t0 = std::chrono::steady_clock::now();
  auto& P = *P_;
  const auto ranks = static_cast<std::size_t>(ranks_.size);
  const auto me = static_cast<std::size_t>(ranks_.rank);
  if (carry_keys && keys_.size() != P.size()) throw std::logic_error("redistribute: keys of another store");
  // The keys of the particles sent, in the order they are appended.
  auto exchange_keys = [&](const std::vector<std::vector<std::uint32_t>>& to) {
    std::vector<std::vector<std::byte>> bytes(ranks);
    for (std::size_t r = 0; r < ranks; ++r) {
      bytes[r].resize(to[r].size() * sizeof(std::uint64_t));
      for (std::size_t k = 0; k < to[r].size(); ++k)
        std::memcpy(bytes[r].data() + k * sizeof(std::uint64_t), &keys_[to[r][k]], sizeof(std::uint64_t));
    }
    std::vector<IndexRange> parts;
    const auto got = ranks_.exchange(bytes, parts);
    std::vector<std::uint64_t> keys(got.size() / sizeof(std::uint64_t));
    std::memcpy(keys.data(), got.data(), got.size());
    return keys;
  };
  rebalance(true);
  // Migration: each particle to the rank whose region it is in now.
  std::vector<std::vector<std::uint32_t>> to(ranks);
  std::vector<std::uint32_t> stay;
  std::vector<typename Bisection<Dim>::Cell> cells;  // of the particles that stay, then of those that arrive
  for (std::size_t i = 0; i < P.size(); ++i) {
    const auto r = static_cast<std::size_t>(owners_[i]);
    if (r == me) {
      stay.push_back(static_cast<std::uint32_t>(i));
      cells.push_back(cells_of_[i]);
    } else {
      to[r].push_back(static_cast<std::uint32_t>(i));
    }
  }
  std::vector<std::vector<std::byte>> send(ranks);
  for (std::size_t r = 0; r < ranks; ++r) P.registry.pack(to[r], send[r]);
  std::vector<IndexRange> parts;
  auto got = ranks_.exchange(send, parts);
  migrated_ += P.size() - stay.size();
  if (carry_keys) {
    const auto arriving = exchange_keys(to);
    for (std::size_t k = 0; k < stay.size(); ++k) keys_[k] = keys_[stay[k]];
    keys_.resize(stay.size());
    keys_.insert(keys_.end(), arriving.begin(), arriving.end());
  }
  if (stay.size() != P.size()) P.registry.compact(stay);
  const std::size_t arrived = append(P, got, parts);
  migrated_ += arrived;
  for (std::size_t i = P.size() - arrived; i < P.size(); ++i) cells.push_back(cell_of(i));
  // The halo: copies of the particles within reach of another rank's
  // region (its cells within H along every axis), for its passes.
  for (std::size_t q = 0; q < ranks; ++q) {
    to[q].clear();
    send[q].clear();
  }
  std::vector<int> near;
  for (std::size_t i = 0; i < P.size(); ++i) {
    const std::int64_t H = P.is_fluid(i) ? halo_fluid_ : halo_walls_;
    if (bisection_.inside(cells[i], H, ranks_.rank)) continue;  // far from the region's faces
    bisection_.near(cells[i], H, near);
    for (const int q : near)
      if (static_cast<std::size_t>(q) != me) to[static_cast<std::size_t>(q)].push_back(static_cast<std::uint32_t>(i));
  }
  for (std::size_t q = 0; q < ranks; ++q) P.registry.pack(to[q], send[q]);
  got = ranks_.exchange(send, parts);
  if (carry_keys) {
    const auto arriving = exchange_keys(to);
    keys_.insert(keys_.end(), arriving.begin(), arriving.end());
  }
  halo_count_ = append(P, got, parts);
  exchange_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

template <int Dim>
void Simulation<Dim>::drop_halo() {
  std::vector<std::uint32_t> keep;
  keep.reserve(P_->size());
  for (std::size_t i = 0; i < P_->size(); ++i)
    if (halo_[i] == 0) keep.push_back(static_cast<std::uint32_t>(i));
  if (keep.size() != P_->size()) {
    for (std::size_t k = 0; k < keep.size(); ++k) keys_[k] = keys_[keep[k]];
    keys_.resize(keep.size());
    P_->registry.compact(keep);
  }
  cells_match_store_ = false;
}

// Every rank's keys, gathered, give each particle its place in the whole
// store; then each rank's particles in turn go to every rank (one part's
// buffer at a time), or to rank `to` alone, and into their places: the
// store one rank holds, field for field. The part is freed: disperse()
// takes it back from the whole (on every rank: its region; on rank `to`
// alone: the places its own particles went to, while the others keep
// theirs, so nothing moves between the parts).
template <int Dim>
void Simulation<Dim>::assemble(int to) {
  if (!holds_part()) return;
  const std::size_t n = P_->size();
  std::vector<std::byte> key_bytes(n * sizeof(std::uint64_t));
  std::memcpy(key_bytes.data(), keys_.data(), key_bytes.size());
  std::vector<IndexRange> parts;
  const auto keys = ranks_.allgather(key_bytes, parts);
  std::vector<std::uint32_t> all(n);
  std::iota(all.begin(), all.end(), 0u);
  std::vector<std::byte> mine;
  if (to >= 0 && ranks_.rank != to) {
    P_->registry.pack(all, mine);
    ranks_.send(mine, to);
    return;
  }
  std::vector<std::pair<std::uint64_t, std::uint32_t>> order(keys.size() / sizeof(std::uint64_t));  // key, arrival
  for (std::size_t k = 0; k < order.size(); ++k) {
    std::memcpy(&order[k].first, keys.data() + k * sizeof(std::uint64_t), sizeof(std::uint64_t));
    order[k].second = static_cast<std::uint32_t>(k);
  }
  std::sort(order.begin(), order.end());
  std::vector<std::uint32_t> dest(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) dest[order[k].second] = static_cast<std::uint32_t>(k);
  auto whole = std::make_unique<Particles<Dim>>();
  whole->same_fields_as(*P_);
  P_->registry.pack(all, mine);
  P_.reset();
  whole->resize(order.size());
  std::vector<std::byte> buf;
  for (std::size_t r = 0; r < parts.size(); ++r) {
    const std::size_t first = parts[r].lo / sizeof(std::uint64_t), count = parts[r].size() / sizeof(std::uint64_t);
    if (r == static_cast<std::size_t>(ranks_.rank))
      buf.swap(mine);
    else if (to >= 0)
      buf = ranks_.receive(static_cast<int>(r));
    if (to < 0) ranks_.broadcast(buf, static_cast<int>(r));
    whole->registry.unpack(buf, std::span(dest).subspan(first, count));
    if (to >= 0 && r == static_cast<std::size_t>(ranks_.rank))
      own_places_.assign(dest.begin() + static_cast<std::ptrdiff_t>(first),
                         dest.begin() + static_cast<std::ptrdiff_t>(first + count));
  }
  whole_alone_ = to >= 0;
  P_ = std::move(whole);
  whole_ = true;
  cells_match_store_ = false;
  sample_cells_.reset();
}

// Each rank keeps its region of the whole store (what the outputs read, as
// they left it), or the rank the whole store was assembled on alone takes
// its own particles back from their places, in its part's order.
template <int Dim>
void Simulation<Dim>::disperse() {
  if (!whole_) return;
  whole_ = false;
  if (!whole_alone_) return keep_own_part();
  whole_alone_ = false;
  std::vector<std::byte> buf;
  P_->registry.pack(own_places_, buf);
  auto part = std::make_unique<Particles<Dim>>();
  part->same_fields_as(*P_);
  P_.reset();
  part->resize(own_places_.size());
  std::vector<std::uint32_t> place(own_places_.size());
  std::iota(place.begin(), place.end(), 0u);
  part->registry.unpack(buf, place);
  P_ = std::move(part);
  own_places_ = {};
  cells_match_store_ = false;
  sample_cells_.reset();
}

template <int Dim>
std::vector<std::vector<std::uint32_t>> Simulation<Dim>::neighbour_lists(std::vector<std::uint32_t>& ids) {
  if (whole_) throw std::logic_error("neighbour_lists: the whole store is out (disperse() first)");
  sort_by_cell(true);
  rates_valid_ = false;
  auto& P = *P_;
  const PositionsView<Dim> X = P.positions();
  std::vector<std::vector<std::uint32_t>> lists;
  ids.clear();
  for (std::size_t i = 0; i < P.size(); ++i) {
    if (decomposed_ && halo_[i] != 0) continue;
    ids.push_back(P.id[i]);
    auto& l = lists.emplace_back();
    cells_.for_each_neighbor(X, i, [&](std::size_t j, const Vec<Dim>&, Real) { l.push_back(P.id[j]); });
  }
  if (decomposed_) drop_halo();
  return lists;
}

// After the step, without a sort (the rates stay valid): the migration and
// the halo with their keys, then the store put in the keys' order (every
// array carried), which is the order of the one-rank store the shift's
// index bins; the halo leaves after the shift.
template <int Dim>
void Simulation<Dim>::gather_halo_in_place() {
  redistribute(true);
  auto& P = *P_;
  const std::size_t n = P.size();
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return keys_[a] < keys_[b]; });
  bool sorted = true;
  for (std::size_t k = 0; k < n && sorted; ++k) sorted = order[k] == k;
  if (!sorted) {
    std::vector<std::byte> buf;
    P.registry.pack(order, buf);
    std::vector<std::uint32_t> place(n);
    std::iota(place.begin(), place.end(), 0u);
    P.registry.unpack(buf, place);
    std::vector<std::uint64_t> keys(n);
    for (std::size_t k = 0; k < n; ++k) keys[k] = keys_[order[k]];
    keys_.swap(keys);
  }
  mark_halo(order);
}

// halo_: which particles of the store are another rank's: those the last
// redistribute() appended as the halo, placed by the reorder since
// (`order`: new index to old).
template <int Dim>
void Simulation<Dim>::mark_halo(std::span<const std::uint32_t> order) {
  const std::size_t n = P_->size(), own = n - halo_count_;
  halo_.resize(n);
  for (std::size_t i = 0; i < n; ++i) halo_[i] = order[i] >= own ? 1 : 0;
}

#define DAMSPH_DECOMPOSITION(D)                                                   \
  template typename Bisection<D>::Cell Simulation<D>::cell_of(std::size_t) const; \
  template void Simulation<D>::decompose();                                       \
  template void Simulation<D>::rebalance(bool);                                   \
  template void Simulation<D>::keep_own_part();                                   \
  template void Simulation<D>::redistribute(bool);                                \
  template void Simulation<D>::gather_halo_in_place();                            \
  template void Simulation<D>::drop_halo();                                       \
  template void Simulation<D>::mark_halo(std::span<const std::uint32_t>);         \
  template void Simulation<D>::assemble(int);                                     \
  template void Simulation<D>::disperse();                                        \
  template std::vector<std::vector<std::uint32_t>> Simulation<D>::neighbour_lists(std::vector<std::uint32_t>&);
DAMSPH_DECOMPOSITION(2)
DAMSPH_DECOMPOSITION(3)

}  // namespace damsph
