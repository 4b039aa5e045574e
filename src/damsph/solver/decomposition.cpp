// Stage 2 of several ranks: domain decomposition (Simulation::decompose(),
// docs/mpi.md).
//
// Space is cut into slabs of whole cell columns along x (the dam break's
// direction of travel), one a rank, balanced by the cost of their particles
// (a fluid particle 8, a wall particle 1) at every pass. (Balancing the
// passes' measured times instead was tried: docs/mpi.md.) Before each
// neighbour pass a rank sends the particles that crossed into another's
// slab (migration) and then copies of its particles within reach of
// another's slab (the halo: halo_fluid_ columns for fluid particles,
// halo_walls_ for walls); after the pass the halo goes. The halo is whole
// cells, every particle of a kind in the columns where a pass reads that
// kind (the cell list bins fluid and walls apart), so each cell's run in the
// sorted store (by cell, then id) is the one-rank run: the same candidates
// in the same order, the same sums.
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
std::int64_t Simulation<Dim>::column_of(std::size_t i) const {
  return cells_.cell_coord(P_->x[0][i], 0);
}

template <int Dim>
int Simulation<Dim>::owner_of(std::int64_t column) const {
  const auto it = std::upper_bound(slab_.begin(), slab_.end(), column);
  return static_cast<int>(it - slab_.begin()) - 1;
}

template <int Dim>
void Simulation<Dim>::decompose() {
  if (decomposed_) return;
  // How far a pass reads, in columns: a query spans q = split() each way.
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

// Each particle's column into columns_, then slab r: columns [slab_[r],
// slab_[r + 1]), split by the particles' cost (integers: every rank gets the
// same slabs). reduce: this rank holds its part only, so the columns' costs
// are summed over the ranks.
template <int Dim>
void Simulation<Dim>::rebalance(bool reduce) {
  columns_.resize(P_->size());
  for (std::size_t i = 0; i < P_->size(); ++i) columns_[i] = column_of(i);
  if (frozen_split_ && !slab_.empty()) return;
  const auto t0 = std::chrono::steady_clock::now();
  const auto columns = static_cast<std::size_t>(cells_.cells_along(0));
  std::vector<std::uint64_t> cost(columns, 0);
  for (std::size_t i = 0; i < P_->size(); ++i) cost[static_cast<std::size_t>(columns_[i])] += P_->is_fluid(i) ? 8 : 1;
  if (reduce) ranks_.sum(cost);
  const std::vector<std::size_t> weights(cost.begin(), cost.end());
  const auto parts = split_balanced(weights, ranks_.size);
  slab_.resize(parts.size() + 1);
  for (std::size_t r = 0; r < parts.size(); ++r) slab_[r] = static_cast<std::int64_t>(parts[r].lo);
  slab_.back() = static_cast<std::int64_t>(columns);
  split_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// From the whole store (set-up, a checkpoint read, a health check on the
// whole): this rank keeps the particles of its slab, keyed by their place.
template <int Dim>
void Simulation<Dim>::keep_own_part() {
  auto& P = *P_;
  rebalance(false);
  std::vector<std::uint32_t> keep;
  for (std::size_t i = 0; i < P.size(); ++i)
    if (owner_of(columns_[i]) == ranks_.rank) keep.push_back(static_cast<std::uint32_t>(i));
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
  // Migration: each particle to the rank whose slab it is in now.
  std::vector<std::vector<std::uint32_t>> to(ranks);
  std::vector<std::uint32_t> stay;
  std::vector<std::int64_t> columns;  // of the particles that stay, then of those that arrive
  for (std::size_t i = 0; i < P.size(); ++i) {
    const auto r = static_cast<std::size_t>(owner_of(columns_[i]));
    if (r == me) {
      stay.push_back(static_cast<std::uint32_t>(i));
      columns.push_back(columns_[i]);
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
  for (std::size_t i = P.size() - arrived; i < P.size(); ++i) columns.push_back(column_of(i));
  // The halo: copies of the particles within reach of another rank's slab,
  // for its passes. Only the columns that near: a slab's own
  // particles lie in [slab_[me], slab_[me + 1]).
  for (std::size_t q = 0; q < ranks; ++q) {
    to[q].clear();
    send[q].clear();
  }
  const std::int64_t my_lo = slab_[me], my_hi = slab_[me + 1];
  for (std::size_t i = 0; i < P.size(); ++i) {
    const std::int64_t c = columns[i], H = P.is_fluid(i) ? halo_fluid_ : halo_walls_;
    if (c - my_lo >= H && my_hi - 1 - c >= H) continue;  // inside, far from the faces
    for (std::size_t q = 0; q < ranks; ++q) {
      const std::int64_t lo = slab_[q], hi = slab_[q + 1];
      if (q != me && lo != hi && ((c >= lo - H && c < lo) || (c >= hi && c < hi + H)))
        to[q].push_back(static_cast<std::uint32_t>(i));
    }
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
// buffer at a time) and into their places: the store one rank holds, field
// for field. The part itself is freed: disperse() takes it back from the
// whole.
template <int Dim>
void Simulation<Dim>::assemble() {
  if (!holds_part()) return;
  const std::size_t n = P_->size();
  std::vector<std::byte> key_bytes(n * sizeof(std::uint64_t));
  std::memcpy(key_bytes.data(), keys_.data(), key_bytes.size());
  std::vector<IndexRange> parts;
  const auto keys = ranks_.allgather(key_bytes, parts);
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
  std::vector<std::byte> mine;
  std::vector<std::uint32_t> all(n);
  std::iota(all.begin(), all.end(), 0u);
  P_->registry.pack(all, mine);
  P_.reset();
  whole->resize(order.size());
  std::vector<std::byte> buf;
  for (std::size_t r = 0; r < parts.size(); ++r) {
    const std::size_t first = parts[r].lo / sizeof(std::uint64_t), count = parts[r].size() / sizeof(std::uint64_t);
    if (r == static_cast<std::size_t>(ranks_.rank)) buf.swap(mine);
    ranks_.broadcast(buf, static_cast<int>(r));
    whole->registry.unpack(buf, std::span(dest).subspan(first, count));
  }
  P_ = std::move(whole);
  whole_ = true;
  cells_match_store_ = false;
  sample_cells_.reset();
}

// Each rank keeps its slab of the whole store (what the outputs read, as
// they left it).
template <int Dim>
void Simulation<Dim>::disperse() {
  if (!whole_) return;
  whole_ = false;
  keep_own_part();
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
  mark_halo();
}

// halo_: which particles of the store are another rank's (by their column
// now, as the last redistribute() placed them).
template <int Dim>
void Simulation<Dim>::mark_halo() {
  halo_.resize(P_->size());
  for (std::size_t i = 0; i < P_->size(); ++i) halo_[i] = owner_of(column_of(i)) != ranks_.rank ? 1 : 0;
}

#define DAMSPH_DECOMPOSITION(D)                                      \
  template std::int64_t Simulation<D>::column_of(std::size_t) const; \
  template int Simulation<D>::owner_of(std::int64_t) const;          \
  template void Simulation<D>::decompose();                          \
  template void Simulation<D>::rebalance(bool);                      \
  template void Simulation<D>::keep_own_part();                      \
  template void Simulation<D>::redistribute(bool);                   \
  template void Simulation<D>::gather_halo_in_place();               \
  template void Simulation<D>::drop_halo();                          \
  template void Simulation<D>::mark_halo();                          \
  template void Simulation<D>::assemble();                           \
  template void Simulation<D>::disperse();                           \
  template std::vector<std::vector<std::uint32_t>> Simulation<D>::neighbour_lists(std::vector<std::uint32_t>&);
DAMSPH_DECOMPOSITION(2)
DAMSPH_DECOMPOSITION(3)

}  // namespace damsph
