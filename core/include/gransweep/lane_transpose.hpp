// Moving records in and out of SIMD lanes a block at a time. The contact loop reads,
// for each of the kLanes pairs of a pack, runs of consecutive doubles (a contact's
// history, a particle's motion) and needs them field by field across lanes: a
// transpose. With 4 lanes (AVX) that is one load per record and 8 shuffles per 4x4
// block, where gathering lane by lane costs a load and an insert per double. Elsewhere
// the same functions go double by double.
#pragma once

#include <array>

#include "gransweep/lanes.hpp"

#if defined(__AVX__)
#include <immintrin.h>
#endif

namespace gransweep {

// rows[l] points to lane l's record; out[f] = {rows[0][f], ..., rows[kLanes-1][f]}.
[[gnu::always_inline]] inline void load_transposed4(const double* const* rows,
                                                    std::array<DoubleLanes, 4>& out) {
#if defined(__AVX__)
  if constexpr (kLanes == 4) {
    const __m256d r0 = _mm256_loadu_pd(rows[0]), r1 = _mm256_loadu_pd(rows[1]);
    const __m256d r2 = _mm256_loadu_pd(rows[2]), r3 = _mm256_loadu_pd(rows[3]);
    const __m256d t0 = _mm256_unpacklo_pd(r0, r1), t1 = _mm256_unpackhi_pd(r0, r1);
    const __m256d t2 = _mm256_unpacklo_pd(r2, r3), t3 = _mm256_unpackhi_pd(r2, r3);
    out[0] = DoubleLanes(_mm256_permute2f128_pd(t0, t2, 0x20));
    out[1] = DoubleLanes(_mm256_permute2f128_pd(t1, t3, 0x20));
    out[2] = DoubleLanes(_mm256_permute2f128_pd(t0, t2, 0x31));
    out[3] = DoubleLanes(_mm256_permute2f128_pd(t1, t3, 0x31));
    return;
  }
#endif
  for (int f = 0; f < 4; ++f)
    out[f] = DoubleLanes([&](auto l) { return rows[static_cast<int>(l)][f]; });
}

// The same for records of two doubles.
[[gnu::always_inline]] inline void load_transposed2(const double* const* rows,
                                                    std::array<DoubleLanes, 2>& out) {
#if defined(__AVX__)
  if constexpr (kLanes == 4) {
    const __m256d r02 = _mm256_loadu2_m128d(rows[2], rows[0]);  // {0: f0 f1, 2: f0 f1}
    const __m256d r13 = _mm256_loadu2_m128d(rows[3], rows[1]);
    out[0] = DoubleLanes(_mm256_unpacklo_pd(r02, r13));
    out[1] = DoubleLanes(_mm256_unpackhi_pd(r02, r13));
    return;
  }
#endif
  for (int f = 0; f < 2; ++f)
    out[f] = DoubleLanes([&](auto l) { return rows[static_cast<int>(l)][f]; });
}

// The inverse of load_transposed4, for the first `used` lanes only.
[[gnu::always_inline]] inline void store_transposed4(const std::array<DoubleLanes, 4>& in,
                                                     double* const* rows, int used) {
#if defined(__AVX__)
  if constexpr (kLanes == 4) {
    const __m256d f0 = static_cast<__m256d>(in[0]), f1 = static_cast<__m256d>(in[1]);
    const __m256d f2 = static_cast<__m256d>(in[2]), f3 = static_cast<__m256d>(in[3]);
    const __m256d t0 = _mm256_unpacklo_pd(f0, f1), t1 = _mm256_unpackhi_pd(f0, f1);
    const __m256d t2 = _mm256_unpacklo_pd(f2, f3), t3 = _mm256_unpackhi_pd(f2, f3);
    const __m256d r[4] = {
        _mm256_permute2f128_pd(t0, t2, 0x20), _mm256_permute2f128_pd(t1, t3, 0x20),
        _mm256_permute2f128_pd(t0, t2, 0x31), _mm256_permute2f128_pd(t1, t3, 0x31)};
    for (int l = 0; l < used; ++l) _mm256_storeu_pd(rows[l], r[l]);
    return;
  }
#endif
  for (int l = 0; l < used; ++l)
    for (int f = 0; f < 4; ++f) rows[l][f] = in[f][l];
}

// The inverse of load_transposed2, for the first `used` lanes only.
[[gnu::always_inline]] inline void store_transposed2(const std::array<DoubleLanes, 2>& in,
                                                     double* const* rows, int used) {
#if defined(__AVX__)
  if constexpr (kLanes == 4) {
    const __m256d f0 = static_cast<__m256d>(in[0]), f1 = static_cast<__m256d>(in[1]);
    const __m256d lo = _mm256_unpacklo_pd(f0, f1);  // lanes 0 and 2
    const __m256d hi = _mm256_unpackhi_pd(f0, f1);  // lanes 1 and 3
    const __m128d r[4] = {_mm256_castpd256_pd128(lo), _mm256_castpd256_pd128(hi),
                          _mm256_extractf128_pd(lo, 1), _mm256_extractf128_pd(hi, 1)};
    for (int l = 0; l < used; ++l) _mm_storeu_pd(rows[l], r[l]);
    return;
  }
#endif
  for (int l = 0; l < used; ++l)
    for (int f = 0; f < 2; ++f) rows[l][f] = in[f][l];
}

}  // namespace gransweep
