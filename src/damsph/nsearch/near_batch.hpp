// Candidate selection for the pair loop: the distance test over one
// contiguous index range of a cell row, done for a block of candidates at a
// time (a loop the compiler vectorises, no branch per candidate), leaving
// the neighbours in index order in a small batch on the stack.
//
// The kernel is compiled for several x86-64 targets (SSE2, AVX2, AVX-512)
// and picked once at start-up; every target computes dx and r2 with the same
// IEEE operations in the same order (no FMA contraction: the file is built
// with -ffp-contract=off), so the selection and its dx, r2 are the same bits
// on every CPU. DAMSPH_SIMD=baseline forces the SSE2 build (for the test
// that compares them).
#pragma once

#include <cstdint>
#include <span>

#include "damsph/core/types.hpp"
#include "damsph/nsearch/cell_list.hpp"

namespace damsph {

template <int Dim>
struct NearBatch {
  // Candidates tested per call.
  static constexpr std::uint32_t block = 32;
  std::uint32_t mask = 0;           // bit t: candidate b + t is a neighbour
  alignas(64) Real r2[block];       // |p - x_(b+t)|^2
  alignas(64) Real dx[Dim][block];  // p - x_(b+t)
};

// Tests the candidates b + t, t < min(e - b, block), against r2 < r2max:
// dx, r2 and the hit mask of the block into `out`; returns the next
// candidate to test. x: the binned positions, one array of `size` values
// per axis.
template <int Dim>
std::uint32_t select_near(const Real* const* x, std::uint32_t size, const Vec<Dim>& p, Real r2max, std::uint32_t b,
                          std::uint32_t e, NearBatch<Dim>& out);

// select_near's build for this CPU, for a caller that makes many calls (the
// pair loop fetches it once per particle, not once per cell row).
template <int Dim>
using SelectNear = std::uint32_t (*)(const Real* const*, std::uint32_t, const Vec<Dim>&, Real, std::uint32_t,
                                     std::uint32_t, NearBatch<Dim>&);
template <int Dim>
SelectNear<Dim> near_selector();

// Where select_append() writes the neighbours it finds: index, r2 and dx
// arrays of a batch (FluidBatch), filled from `n` on.
template <int Dim>
struct NearHits {
  std::uint32_t* j;
  Real* r2;
  Real* dx[Dim];
};

// The same test over candidates b + t, t < min(e - b, block), with the hits
// (all but `skip`) appended in index order at out[n...] and n advanced:
// the AVX-512 build compacts each vector of candidates in registers, so the
// misses are never stored. It may write scratch values up to 8 entries past
// the new n, so the arrays must hold n + block entries. Same dx and r2 bits
// as select_near's. Returns the next candidate to test.
template <int Dim>
using SelectAppend = std::uint32_t (*)(const Real* const*, std::uint32_t, const Vec<Dim>&, Real, std::uint32_t,
                                       std::uint32_t, std::uint32_t, const NearHits<Dim>&, std::uint32_t&);
template <int Dim>
SelectAppend<Dim> append_selector();

// The x86-64 instruction set chosen once per run for the vectorised code
// (this kernel and the pair loop's batch maths): AVX-512 or AVX2 where the
// CPU has them, else the baseline (SSE2); DAMSPH_SIMD=baseline forces it.
enum class SimdTarget { baseline, avx2, avx512 };
SimdTarget simd_target();

// The instruction set the selection kernel runs with: "avx512f", "avx2" or
// "baseline".
const char* near_batch_target();

// A search that exposes its contiguous row ranges (CellList).
template <class N, int Dim>
concept HasRowRanges = requires(const N& nb, const Vec<Dim>& p, void (*f)(std::uint32_t, std::uint32_t, bool)) {
  nb.for_each_row_range(p, true, f);
  nb.radius();
};

// The row ranges of a query for a list that exposes them (CellList), each
// tested in blocks by select_near(): on_fluid_block(b0, batch) gets each
// block of fluid candidates from b0 with its hit mask (the particle itself
// taken out), on_wall(j, dx, r2) each wall neighbour. Blocks and neighbours
// come in index order within each range and in the traversal's range order.
template <int Dim, class Neighbors, class FB, class FW>
DAMSPH_INLINE inline void for_each_near_block(const Neighbors& nb, const PositionsView<Dim>& x, std::size_t i,
                                              bool walls, FB&& on_fluid_block, FW&& on_wall) {
  Vec<Dim> p;
  const Real* xs[Dim];
  for (int d = 0; d < Dim; ++d) {
    p[d] = x[d][i];
    xs[d] = x[d].data();
  }
  const Real r2max = nb.radius() * nb.radius();
  const auto size = static_cast<std::uint32_t>(x[0].size());
  NearBatch<Dim> batch;
  const SelectNear<Dim> select = near_selector<Dim>();
  auto blocks = [&](std::uint32_t b, std::uint32_t e, auto&& f) DAMSPH_INLINE {
    while (b < e) {
      const std::uint32_t b0 = b;
      b = select(xs, size, p, r2max, b, e, batch);
      if (i >= b0 && i < b) batch.mask &= ~(1u << (i - b0));
      f(b0, batch);
    }
  };
  nb.for_each_row_range(p, walls, [&](std::uint32_t b, std::uint32_t e, bool wall) DAMSPH_INLINE {
    if (wall)
      blocks(b, e, [&](std::uint32_t b0, const NearBatch<Dim>& blk) DAMSPH_INLINE {
        for (std::uint32_t mask = blk.mask; mask != 0; mask &= mask - 1) {
          const auto t = static_cast<std::uint32_t>(__builtin_ctz(mask));
          Vec<Dim> dx;
          for (int d = 0; d < Dim; ++d) dx[d] = blk.dx[d][t];
          on_wall(b0 + t, dx, blk.r2[t]);
        }
      });
    else
      blocks(b, e, on_fluid_block);
  });
}

// for_each_near_block() with the fluid neighbours appended straight into a
// batch (select_append): before_block() runs before each block of fluid
// candidates (to evaluate the batch if one more block might not fit), and
// on_wall(j, dx, r2) gets each wall neighbour. The batch receives the same
// neighbours in the same order as for_each_near_block's blocks give.
template <int Dim, class Neighbors, class FB, class FW>
DAMSPH_INLINE inline void for_each_near_appended(const Neighbors& nb, const PositionsView<Dim>& x, std::size_t i,
                                                 const NearHits<Dim>& hits, std::uint32_t& n, FB&& before_block,
                                                 FW&& on_wall) {
  Vec<Dim> p;
  const Real* xs[Dim];
  for (int d = 0; d < Dim; ++d) {
    p[d] = x[d][i];
    xs[d] = x[d].data();
  }
  const Real r2max = nb.radius() * nb.radius();
  const auto size = static_cast<std::uint32_t>(x[0].size());
  const auto self = static_cast<std::uint32_t>(i);
  NearBatch<Dim> batch;
  const SelectNear<Dim> select = near_selector<Dim>();
  const SelectAppend<Dim> append = append_selector<Dim>();
  nb.for_each_row_range(p, true, [&](std::uint32_t b, std::uint32_t e, bool wall) DAMSPH_INLINE {
    if (wall) {
      while (b < e) {
        const std::uint32_t b0 = b;
        b = select(xs, size, p, r2max, b, e, batch);
        if (self >= b0 && self < b) batch.mask &= ~(1u << (self - b0));
        for (std::uint32_t mask = batch.mask; mask != 0; mask &= mask - 1) {
          const auto t = static_cast<std::uint32_t>(__builtin_ctz(mask));
          Vec<Dim> dx;
          for (int d = 0; d < Dim; ++d) dx[d] = batch.dx[d][t];
          on_wall(b0 + t, dx, batch.r2[t]);
        }
      }
    } else {
      while (b < e) {
        before_block();
        b = append(xs, size, p, r2max, self, b, e, hits, n);
      }
    }
  });
}

// for_each_neighbor_by_kind() (cell_list.hpp) with the distance test done by
// select_near(), for a list that exposes its row ranges (CellList); other
// searches take the plain traversal. Same neighbours, same order, same dx
// and r2, so the same sums.
template <int Dim, class Neighbors, class FF, class FW>
DAMSPH_INLINE inline void for_each_neighbor_batched(const Neighbors& nb, const PositionsView<Dim>& x,
                                                    std::span<const std::uint8_t> kind, std::size_t i, bool walls,
                                                    FF&& on_fluid, FW&& on_wall) {
  if constexpr (HasRowRanges<Neighbors, Dim>) {
    for_each_near_block<Dim>(
        nb, x, i, walls,
        [&](std::uint32_t b0, const NearBatch<Dim>& blk) DAMSPH_INLINE {
          for (std::uint32_t mask = blk.mask; mask != 0; mask &= mask - 1) {
            const auto t = static_cast<std::uint32_t>(__builtin_ctz(mask));
            Vec<Dim> dx;
            for (int d = 0; d < Dim; ++d) dx[d] = blk.dx[d][t];
            on_fluid(b0 + t, dx, blk.r2[t]);
          }
        },
        on_wall);
  } else {
    for_each_neighbor_by_kind<Dim>(nb, x, kind, i, walls, on_fluid, on_wall);
  }
}

}  // namespace damsph
