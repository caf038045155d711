#pragma once
// Lanes of doubles for the cluster pair loop (pair_forces_clusters.hpp), as GCC's vector
// extensions: the arithmetic is written once, compiled to AVX2 (4 lanes) where the build has
// it (LIQSPH_ISA) and to SSE2 (2 lanes) in a baseline build. Comparisons give lane masks of
// all ones or zero, and `m ? a : b` selects lane by lane; masked lanes may hold inf or NaN,
// which a select drops.
#include <cstdint>
#include <cstring>

#if defined(__AVX__)
#include <immintrin.h>
#else
#include <emmintrin.h>
#endif

namespace liqsph::simd {

#if defined(__AVX__)
inline constexpr int kLanes = 4;
#else
inline constexpr int kLanes = 2;
#endif

using Lanes = double __attribute__((vector_size(8 * kLanes)));
using LaneMask = std::int64_t __attribute__((vector_size(8 * kLanes)));

[[gnu::always_inline]] inline Lanes load(const double* p) {
  Lanes v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
[[gnu::always_inline]] inline void store(double* p, Lanes v) { std::memcpy(p, &v, sizeof v); }
[[gnu::always_inline]] inline Lanes splat(double x) { return Lanes{} + x; }
[[gnu::always_inline]] inline Lanes select(LaneMask m, Lanes a, double b) { return m ? a : splat(b); }
[[gnu::always_inline]] inline Lanes zero_unless(LaneMask m, Lanes a) { return m ? a : Lanes{}; }

[[gnu::always_inline]] inline Lanes sqrt(Lanes x) {
#if defined(__AVX__)
  return (Lanes)_mm256_sqrt_pd((__m256d)x);
#else
  return (Lanes)_mm_sqrt_pd((__m128d)x);
#endif
}

[[gnu::always_inline]] inline bool any(LaneMask m) {
#if defined(__AVX__)
  return _mm256_movemask_pd((__m256d)m) != 0;
#else
  return _mm_movemask_pd((__m128d)m) != 0;
#endif
}

[[gnu::always_inline]] inline double sum(Lanes v) {
  double s = v[0];
  for (int l = 1; l < kLanes; ++l) s += v[l];
  return s;
}

// {0, 1, ..., kLanes - 1}: a lane's place in its cluster
[[gnu::always_inline]] inline LaneMask lane_index() {
  LaneMask m;
  for (int l = 0; l < kLanes; ++l) m[l] = l;
  return m;
}

}  // namespace liqsph::simd
