#pragma once
// Lanes of doubles for the cluster pair loop (pair_forces_clusters.hpp), as GCC's vector
// extensions: the arithmetic is written once and compiled for the build's instruction set
// (LIQSPH_ISA). Comparisons give lane masks of all ones or zero, and `m ? a : b` selects lane
// by lane; masked lanes may hold inf or NaN, which a select drops.
//
// Two widths:
// - Lanes: one cluster's kLanes slots (4 doubles with AVX, 2 in a baseline build), the
//   layout of cluster_pairs.hpp;
// - Wide<I>: what the pair loop computes at once, I particles i each against the kLanes of
//   one cluster. With AVX-512 the loop takes I = 2 (kIPerWide): two particles i in the two
//   halves of 8 doubles, the "2xMM" layout of GROMACS's kernels (Pall & Hess 2013), so that
//   a cluster stays 4 wide (a cell holds about 2 particles, and a cluster at most two cells
//   of a row) while a vector holds 8. Elsewhere it takes I = 1, where Wide is Lanes: GCC
//   splits comparisons on a vector wider than the hardware's into scalars. Both compile on
//   every build (tests/sim/cluster_pair_test.cpp runs both).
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
#if defined(__AVX512F__) && defined(__AVX__)
inline constexpr int kIPerWide = 2;
#else
inline constexpr int kIPerWide = 1;
#endif

using Lanes = double __attribute__((vector_size(8 * kLanes)));
using LaneMask = std::int64_t __attribute__((vector_size(8 * kLanes)));
template <int I>
struct WideOf {
  typedef double type __attribute__((vector_size(8 * kLanes * I)));
  typedef std::int64_t mask __attribute__((vector_size(8 * kLanes * I)));
};
template <int I = kIPerWide>
using Wide = typename WideOf<I>::type;
template <int I = kIPerWide>
using WideMask = typename WideOf<I>::mask;
using Pair = Wide<2>;
using PairMask = WideMask<2>;

[[gnu::always_inline]] inline Lanes load(const double* p) {
  Lanes v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
[[gnu::always_inline]] inline void store(double* p, Lanes v) { std::memcpy(p, &v, sizeof v); }
template <class V = Lanes>
[[gnu::always_inline]] inline V splat(double x) {
  return V{} + x;
}
template <class V, class M>
[[gnu::always_inline]] inline V zero_unless(M m, V a) {
  return m ? a : V{};
}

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

// A Pair's halves, and a Pair of two halves (GCC's shuffles, not the intrinsics: GCC 12
// warns of the undefined vectors inside those)
template <class P>
[[gnu::always_inline]] inline auto low(P v) {
#if defined(__AVX__)
  return __builtin_shufflevector(v, v, 0, 1, 2, 3);
#else
  return __builtin_shufflevector(v, v, 0, 1);
#endif
}
template <class P>
[[gnu::always_inline]] inline auto high(P v) {
#if defined(__AVX__)
  return __builtin_shufflevector(v, v, 4, 5, 6, 7);
#else
  return __builtin_shufflevector(v, v, 2, 3);
#endif
}
[[gnu::always_inline]] inline Pair join(Lanes a, Lanes b) {
#if defined(__AVX__)
  return __builtin_shufflevector(a, b, 0, 1, 2, 3, 4, 5, 6, 7);
#else
  return __builtin_shufflevector(a, b, 0, 1, 2, 3);
#endif
}

[[gnu::always_inline]] inline Pair sqrt(Pair x) {
#if defined(__AVX512F__)
  return (Pair)_mm512_mask_sqrt_pd((__m512d)x, (__mmask8)0xff, (__m512d)x);  // not _mm512_sqrt_pd: see low()
#else
  return join(sqrt(low(x)), sqrt(high(x)));
#endif
}
[[gnu::always_inline]] inline bool any(PairMask m) {
#if defined(__AVX512F__)
  return _mm512_test_epi64_mask((__m512i)m, (__m512i)m) != 0;
#else
  return any(low(m)) || any(high(m));
#endif
}

// Wide<I>: p[k], particle i number k's value, in its part of the lanes
template <int I>
[[gnu::always_inline]] inline Wide<I> per_i(const double* p) {
  static_assert(I == 1 || I == 2);
  if constexpr (I == 1)
    return splat(p[0]);
  else
    return join(splat(p[0]), splat(p[1]));
}
// Wide<I>: one cluster's kLanes values from p, in each particle i's part
template <int I>
[[gnu::always_inline]] inline Wide<I> per_j(const double* p) {
  static_assert(I == 1 || I == 2);
  if constexpr (I == 1)
    return load(p);
  else
    return join(load(p), load(p));
}
// the cluster's kLanes sums: the parts of every particle i added
[[gnu::always_inline]] inline Lanes to_j(Lanes v) { return v; }
[[gnu::always_inline]] inline Lanes to_j(Pair v) { return low(v) + high(v); }
// particle i number k's sum over its part of the lanes
template <class V>
[[gnu::always_inline]] inline double i_sum(V v, int k) {
  double s = v[k * kLanes];
  for (int l = 1; l < kLanes; ++l) s += v[k * kLanes + l];
  return s;
}
// a lane's place in its cluster, in each particle i's part
template <int I>
[[gnu::always_inline]] inline WideMask<I> wide_lane_index() {
  WideMask<I> m;
  for (int l = 0; l < kLanes * I; ++l) m[l] = l % kLanes;
  return m;
}
// particle i number k's place li + k in its cluster, in its part of the lanes
template <int I>
[[gnu::always_inline]] inline WideMask<I> wide_i_index(int li) {
  WideMask<I> m;
  for (int l = 0; l < kLanes * I; ++l) m[l] = li + l / kLanes;
  return m;
}

}  // namespace liqsph::simd
