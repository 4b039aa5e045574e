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

// The instruction set the selection kernel runs with: "avx512f", "avx2" or
// "baseline".
const char* near_batch_target();

// A search that exposes its contiguous row ranges (CellList).
template <class N, int Dim>
concept HasRowRanges = requires(const N& nb, const Vec<Dim>& p, void (*f)(std::uint32_t, std::uint32_t, bool)) {
  nb.for_each_row_range(p, true, f);
  nb.radius();
};

// for_each_neighbor_by_kind() (cell_list.hpp) with the distance test done by
// select_near(), for a list that exposes its row ranges (CellList); other
// searches take the plain traversal. Same neighbours, same order, same dx
// and r2, so the same sums.
template <int Dim, class Neighbors, class FF, class FW>
DAMSPH_INLINE inline void for_each_neighbor_batched(const Neighbors& nb, const PositionsView<Dim>& x,
                                                    std::span<const std::uint8_t> kind, std::size_t i, bool walls,
                                                    FF&& on_fluid, FW&& on_wall) {
  if constexpr (HasRowRanges<Neighbors, Dim>) {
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
    auto range = [&](std::uint32_t b, std::uint32_t e, auto& f) DAMSPH_INLINE {
      while (b < e) {
        const std::uint32_t b0 = b;
        b = select(xs, size, p, r2max, b, e, batch);
        for (std::uint32_t mask = batch.mask; mask != 0; mask &= mask - 1) {
          const auto t = static_cast<std::uint32_t>(__builtin_ctz(mask));
          const std::size_t j = b0 + t;
          if (j == i) continue;
          Vec<Dim> dx;
          for (int d = 0; d < Dim; ++d) dx[d] = batch.dx[d][t];
          f(j, dx, batch.r2[t]);
        }
      }
    };
    nb.for_each_row_range(p, walls, [&](std::uint32_t b, std::uint32_t e, bool wall) DAMSPH_INLINE {
      if (wall)
        range(b, e, on_wall);
      else
        range(b, e, on_fluid);
    });
  } else {
    for_each_neighbor_by_kind<Dim>(nb, x, kind, i, walls, on_fluid, on_wall);
  }
}

}  // namespace damsph
