// Built with -ffp-contract=off (CMakeLists.txt): no FMA on any target, so
// the three builds of the kernel give the same bits.
#include "damsph/nsearch/near_batch.hpp"

#include <immintrin.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>

namespace damsph {
namespace {

constexpr std::uint32_t block = NearBatch<2>::block;
static_assert(NearBatch<3>::block == block && block == 32, "the hit mask is 32 bits");

// dx and r2 of candidates [b, b + count) into out (count = block on the fast
// path: a fixed trip count the compiler unrolls and vectorises), then the
// hit mask from Mask (one compare and mask extraction per vector).
template <int Dim, std::uint32_t (*Mask)(const Real*, Real)>
__attribute__((always_inline)) inline std::uint32_t select_body(const Real* const* x, std::uint32_t size,
                                                                const Vec<Dim>& p, Real r2max, std::uint32_t b,
                                                                std::uint32_t e, NearBatch<Dim>& out) {
  const std::uint32_t m = std::min(e - b, block);
  Real pc[Dim];
  const Real* __restrict xc[Dim];
  for (int d = 0; d < Dim; ++d) {
    pc[d] = p[d];
    xc[d] = x[d] + b;
  }
  Real* __restrict r2 = out.r2;
  Real* __restrict dx[Dim];
  for (int d = 0; d < Dim; ++d) dx[d] = out.dx[d];
  auto test = [&](std::uint32_t t) __attribute__((always_inline)) {
    Real s = 0;
    for (int d = 0; d < Dim; ++d) {
      dx[d][t] = pc[d] - xc[d][t];
      s += dx[d][t] * dx[d][t];
    }
    r2[t] = s;
  };
  if (size - b >= block) {
    // A full block (candidates past e are computed, then masked off).
    for (std::uint32_t t = 0; t < block; ++t) test(t);
  } else {
    // The store's last candidates: only those that exist.
    for (std::uint32_t t = 0; t < m; ++t) test(t);
    for (std::uint32_t t = m; t < block; ++t) r2[t] = r2max;  // no hit
  }
  const std::uint32_t live = m == block ? ~0u : (1u << m) - 1;
  out.mask = Mask(r2, r2max) & live;
  return b + m;
}

std::uint32_t mask_sse2(const Real* r2, Real r2max) {
  const __m128d lim = _mm_set1_pd(r2max);
  std::uint32_t mask = 0;
  for (std::uint32_t t = 0; t < block; t += 2)
    mask |= static_cast<std::uint32_t>(_mm_movemask_pd(_mm_cmplt_pd(_mm_load_pd(r2 + t), lim))) << t;
  return mask;
}
__attribute__((target("avx2"))) std::uint32_t mask_avx2(const Real* r2, Real r2max) {
  const __m256d lim = _mm256_set1_pd(r2max);
  std::uint32_t mask = 0;
  for (std::uint32_t t = 0; t < block; t += 4)
    mask |= static_cast<std::uint32_t>(_mm256_movemask_pd(_mm256_cmp_pd(_mm256_load_pd(r2 + t), lim, _CMP_LT_OQ))) << t;
  return mask;
}
__attribute__((target("avx512f"))) std::uint32_t mask_avx512(const Real* r2, Real r2max) {
  const __m512d lim = _mm512_set1_pd(r2max);
  std::uint32_t mask = 0;
  for (std::uint32_t t = 0; t < block; t += 8)
    mask |= static_cast<std::uint32_t>(_mm512_cmp_pd_mask(_mm512_load_pd(r2 + t), lim, _CMP_LT_OQ)) << t;
  return mask;
}

template <int Dim>
std::uint32_t select_baseline(const Real* const* x, std::uint32_t size, const Vec<Dim>& p, Real r2max, std::uint32_t b,
                              std::uint32_t e, NearBatch<Dim>& out) {
  return select_body<Dim, mask_sse2>(x, size, p, r2max, b, e, out);
}
template <int Dim>
__attribute__((target("avx2"))) std::uint32_t select_avx2(const Real* const* x, std::uint32_t size, const Vec<Dim>& p,
                                                          Real r2max, std::uint32_t b, std::uint32_t e,
                                                          NearBatch<Dim>& out) {
  return select_body<Dim, mask_avx2>(x, size, p, r2max, b, e, out);
}
template <int Dim>
__attribute__((target("avx512f"))) std::uint32_t select_avx512(const Real* const* x, std::uint32_t size,
                                                               const Vec<Dim>& p, Real r2max, std::uint32_t b,
                                                               std::uint32_t e, NearBatch<Dim>& out) {
  return select_body<Dim, mask_avx512>(x, size, p, r2max, b, e, out);
}

// select_append's portable builds: the selection, then the hits copied.
template <int Dim, std::uint32_t (*Mask)(const Real*, Real)>
__attribute__((always_inline)) inline std::uint32_t append_body(const Real* const* x, std::uint32_t size,
                                                                const Vec<Dim>& p, Real r2max, std::uint32_t skip,
                                                                std::uint32_t b, std::uint32_t e,
                                                                const NearHits<Dim>& out, std::uint32_t& n) {
  NearBatch<Dim> blk;
  const std::uint32_t next = select_body<Dim, Mask>(x, size, p, r2max, b, e, blk);
  if (skip >= b && skip < next) blk.mask &= ~(1u << (skip - b));
  std::uint32_t k = n;
  for (std::uint32_t mask = blk.mask; mask != 0; mask &= mask - 1, ++k) {
    const auto t = static_cast<std::uint32_t>(__builtin_ctz(mask));
    out.j[k] = b + t;
    out.r2[k] = blk.r2[t];
    for (int d = 0; d < Dim; ++d) out.dx[d][k] = blk.dx[d][t];
  }
  n = k;
  return next;
}

template <int Dim>
std::uint32_t append_baseline(const Real* const* x, std::uint32_t size, const Vec<Dim>& p, Real r2max,
                              std::uint32_t skip, std::uint32_t b, std::uint32_t e, const NearHits<Dim>& out,
                              std::uint32_t& n) {
  return append_body<Dim, mask_sse2>(x, size, p, r2max, skip, b, e, out, n);
}
template <int Dim>
__attribute__((target("avx2"))) std::uint32_t append_avx2(const Real* const* x, std::uint32_t size, const Vec<Dim>& p,
                                                          Real r2max, std::uint32_t skip, std::uint32_t b,
                                                          std::uint32_t e, const NearHits<Dim>& out, std::uint32_t& n) {
  return append_body<Dim, mask_avx2>(x, size, p, r2max, skip, b, e, out, n);
}

// AVX-512: eight candidates a vector; dx and r2 with the scalar test's
// operations in its order (r2 = 0 + dx0^2 + dx1^2 (+ dx2^2), no FMA), the
// hits compacted in registers and stored whole (the lanes past the hits are
// scratch the next vector overwrites).
template <int Dim>
__attribute__((target("avx512f"))) std::uint32_t append_avx512(const Real* const* x, std::uint32_t size,
                                                               const Vec<Dim>& p, Real r2max, std::uint32_t skip,
                                                               std::uint32_t b, std::uint32_t e,
                                                               const NearHits<Dim>& out, std::uint32_t& n) {
  const std::uint32_t m = std::min(e - b, block);
  if (size - b < block) return append_body<Dim, mask_avx512>(x, size, p, r2max, skip, b, e, out, n);
  const __m512d lim = _mm512_set1_pd(r2max);
  __m512d pc[Dim];
  for (int d = 0; d < Dim; ++d) pc[d] = _mm512_set1_pd(p[d]);
  const __m512i lane = _mm512_set_epi32(0, 0, 0, 0, 0, 0, 0, 0, 7, 6, 5, 4, 3, 2, 1, 0);
  std::uint32_t k = n;
  for (std::uint32_t t = 0; t < m; t += 8) {
    __m512d dx[Dim];
    __m512d r2 = _mm512_setzero_pd();
    for (int d = 0; d < Dim; ++d) {
      dx[d] = _mm512_sub_pd(pc[d], _mm512_loadu_pd(x[d] + b + t));
      r2 = _mm512_add_pd(r2, _mm512_mul_pd(dx[d], dx[d]));
    }
    auto hit = static_cast<std::uint32_t>(_mm512_cmp_pd_mask(r2, lim, _CMP_LT_OQ));
    if (m - t < 8) hit &= (1u << (m - t)) - 1;
    const std::uint32_t first = b + t;
    if (skip >= first && skip < first + 8) hit &= ~(1u << (skip - first));
    const auto mask8 = static_cast<__mmask8>(hit);
    for (int d = 0; d < Dim; ++d) _mm512_storeu_pd(out.dx[d] + k, _mm512_maskz_compress_pd(mask8, dx[d]));
    _mm512_storeu_pd(out.r2 + k, _mm512_maskz_compress_pd(mask8, r2));
    const __m512i idx = _mm512_add_epi32(_mm512_set1_epi32(static_cast<int>(first)), lane);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(out.j + k),
                        _mm512_castsi512_si256(_mm512_maskz_compress_epi32(static_cast<__mmask16>(hit), idx)));
    k += static_cast<std::uint32_t>(__builtin_popcount(hit));
  }
  n = k;
  return b + m;
}

using Target = SimdTarget;

Target pick_target() {
  const char* forced = std::getenv("DAMSPH_SIMD");
  if (forced && std::strcmp(forced, "baseline") == 0) return Target::baseline;
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f")) return Target::avx512;
  if (__builtin_cpu_supports("avx2")) return Target::avx2;
  return Target::baseline;
}

Target current_target() {
  static const Target t = pick_target();
  return t;
}

// The build of a kernel for the target chosen at start-up.
template <class F>
F by_target(F avx512, F avx2, F baseline) {
  switch (current_target()) {
    case Target::avx512: return avx512;
    case Target::avx2: return avx2;
    default: return baseline;
  }
}

}  // namespace

SimdTarget simd_target() { return current_target(); }

template <int Dim>
SelectNear<Dim> near_selector() {
  static const SelectNear<Dim> fn = by_target(&select_avx512<Dim>, &select_avx2<Dim>, &select_baseline<Dim>);
  return fn;
}

template <int Dim>
std::uint32_t select_near(const Real* const* x, std::uint32_t size, const Vec<Dim>& p, Real r2max, std::uint32_t b,
                          std::uint32_t e, NearBatch<Dim>& out) {
  return near_selector<Dim>()(x, size, p, r2max, b, e, out);
}

template std::uint32_t select_near<2>(const Real* const*, std::uint32_t, const Vec<2>&, Real, std::uint32_t,
                                      std::uint32_t, NearBatch<2>&);
template std::uint32_t select_near<3>(const Real* const*, std::uint32_t, const Vec<3>&, Real, std::uint32_t,
                                      std::uint32_t, NearBatch<3>&);

template <int Dim>
SelectAppend<Dim> append_selector() {
  static const SelectAppend<Dim> fn = by_target(&append_avx512<Dim>, &append_avx2<Dim>, &append_baseline<Dim>);
  return fn;
}
template SelectAppend<2> append_selector<2>();
template SelectAppend<3> append_selector<3>();
template SelectNear<2> near_selector<2>();
template SelectNear<3> near_selector<3>();

const char* near_batch_target() {
  switch (current_target()) {
    case Target::avx512: return "avx512f";
    case Target::avx2: return "avx2";
    default: return "baseline";
  }
}

}  // namespace damsph
