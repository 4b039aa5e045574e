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

// One particle's query over the binned positions (CellList's order): its
// place, the position arrays and the squared radius, and the walk of one
// index range in blocks by select_near(), the particle itself taken out.
template <int Dim>
struct NearQuery {
  Vec<Dim> p;
  const Real* xs[Dim];
  Real r2max;
  std::uint32_t size, self;
  SelectNear<Dim> select = near_selector<Dim>();

  template <class Neighbors>
  NearQuery(const Neighbors& nb, const PositionsView<Dim>& x, std::size_t i)
      : r2max(nb.radius() * nb.radius()),
        size(static_cast<std::uint32_t>(x[0].size())),
        self(static_cast<std::uint32_t>(i)) {
    for (int d = 0; d < Dim; ++d) {
      p[d] = x[d][i];
      xs[d] = x[d].data();
    }
  }
  // f(b0, batch) for each block of [b, e), with its hit mask.
  template <class F>
  DAMSPH_INLINE void blocks(std::uint32_t b, std::uint32_t e, NearBatch<Dim>& batch, F&& f) const {
    while (b < e) {
      const std::uint32_t b0 = b;
      b = select(xs, size, p, r2max, b, e, batch);
      if (self >= b0 && self < b) batch.mask &= ~(1u << (self - b0));
      f(b0, batch);
    }
  }
  // f(j, dx, r2) for each neighbour in [b, e), in index order.
  template <class F>
  DAMSPH_INLINE void each(std::uint32_t b, std::uint32_t e, NearBatch<Dim>& batch, F&& f) const {
    blocks(b, e, batch, [&](std::uint32_t b0, const NearBatch<Dim>& blk) DAMSPH_INLINE {
      for (std::uint32_t mask = blk.mask; mask != 0; mask &= mask - 1) {
        const auto t = static_cast<std::uint32_t>(__builtin_ctz(mask));
        Vec<Dim> dx;
        for (int d = 0; d < Dim; ++d) dx[d] = blk.dx[d][t];
        f(b0 + t, dx, blk.r2[t]);
      }
    });
  }
};

// The rate pass's walk for a list that exposes its row ranges (CellList):
// the fluid neighbours appended straight into a batch (select_append),
// before_block() run before each block of fluid candidates (to evaluate the
// batch if one more block might not fit), and on_wall(j, dx, r2) for each
// wall neighbour, after the fluid ones of the rows before it; the rows and
// row ends beyond the radius are left out (CellList::for_each_row_range's
// Cull). The batch receives the neighbours, their order and their dx and r2
// bits of for_each_neighbor_batched().
template <int Dim, class Neighbors, class FB, class FW>
DAMSPH_INLINE inline void for_each_near_appended(const Neighbors& nb, const PositionsView<Dim>& x, std::size_t i,
                                                 const NearHits<Dim>& hits, std::uint32_t& n, FB&& before_block,
                                                 FW&& on_wall) {
  const NearQuery<Dim> q(nb, x, i);
  const SelectAppend<Dim> append = append_selector<Dim>();
  NearBatch<Dim> batch;
  nb.template for_each_row_range<true>(q.p, true, [&](std::uint32_t b, std::uint32_t e, bool wall) DAMSPH_INLINE {
    if (wall) {
      q.each(b, e, batch, on_wall);
      return;
    }
    while (b < e) {
      before_block();
      b = append(q.xs, q.size, q.p, q.r2max, q.self, b, e, hits, n);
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
    const NearQuery<Dim> q(nb, x, i);
    NearBatch<Dim> batch;
    nb.for_each_row_range(q.p, walls, [&](std::uint32_t b, std::uint32_t e, bool wall) DAMSPH_INLINE {
      if (wall)
        q.each(b, e, batch, on_wall);
      else
        q.each(b, e, batch, on_fluid);
    });
  } else {
    for_each_neighbor_by_kind<Dim>(nb, x, kind, i, walls, on_fluid, on_wall);
  }
}

}  // namespace damsph
