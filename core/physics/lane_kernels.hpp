#pragma once
// The kernels on SIMD lanes, for the cluster pair loop (pair_forces_clusters.hpp):
// dshape(q)/q and shape(q) as kernels.hpp writes them for one q, for a vector V of q
// (simd_lanes.hpp's Lanes or Wide), with the pieces of a
// piecewise kernel chosen by lane. Lanes past the support are masked by the caller. A kernel
// with no specialisation here (the Gaussian) takes the scalar loop.
#include "core/kernels/kernels.hpp"
#include "core/physics/simd_lanes.hpp"

namespace liqsph {

template <class K>
struct LaneShape {
  static constexpr bool defined = false;
};
template <int D>
struct LaneShape<kernels::WendlandC2<D>> {
  static constexpr bool defined = true;
  template <class V>
  static V dshape_over_q(V q) {
    const V t = 1.0 - 0.5 * q;
    if constexpr (D == 1)
      return -3.0 * t * t;
    else
      return -5.0 * t * t * t;
  }
  template <class V>
  static V shape(V q) {
    const V t = 1.0 - 0.5 * q;
    if constexpr (D == 1)
      return t * t * t * (1.5 * q + 1.0);
    else
      return t * t * t * t * (2.0 * q + 1.0);
  }
};
template <int D>
struct LaneShape<kernels::Quintic<D>> {
  static constexpr bool defined = true;
  template <class V>
  static V dshape_over_q(V q) {
    // q >= 1: the outer two pieces over q; inside, kernels.hpp's polynomial
    const V a = 3.0 - q, b = 2.0 - q;
    const V a2 = a * a, b2 = b * b;
    const V outer = (-5.0 * a2 * a2 + simd::zero_unless(q < 2.0, 30.0 * b2 * b2)) / q;
    return q < 1.0 ? -120.0 + q * q * (120.0 - 50.0 * q) : outer;
  }
  template <class V>
  static V shape(V q) {
    const V a = 3.0 - q, b = 2.0 - q, c = 1.0 - q;
    const V a2 = a * a, b2 = b * b, c2 = c * c;
    return a2 * a2 * a - simd::zero_unless(q < 2.0, 6.0 * b2 * b2 * b) + simd::zero_unless(q < 1.0, 15.0 * c2 * c2 * c);
  }
};
template <int D>
struct LaneShape<kernels::CubicSpline<D>> {
  static constexpr bool defined = true;
  template <class V>
  static V dshape_over_q(V q) {
    const V b = 2.0 - q;
    return q < 1.0 ? -3.0 + 2.25 * q : -0.75 * b * b / q;
  }
  template <class V>
  static V shape(V q) {
    const V b = 2.0 - q;
    return q < 1.0 ? 1.0 - 1.5 * q * q + 0.75 * q * q * q : 0.25 * b * b * b;
  }
};

// Whether the kernel has lanes (LaneShape), so the cluster loops can take it.
inline bool kernel_has_lanes(KernelKind kernel) {
  bool lanes = false;
  kernels::with_kernel<2>(kernel, [&](auto k) { lanes = LaneShape<decltype(k)>::defined; });
  return lanes;
}

// Morris et al. 1997's no-slip factor (core/boundary/morris_no_slip.hpp) on lanes
template <int D, class V>
V lane_no_slip_beta(const V (&normal)[D], V depth, const V (&x_ab)[D], double beta_max) {
  V d_a = -depth;
  for (int d = 0; d < D; ++d) d_a += normal[d] * x_ab[d];
  return d_a * (beta_max - 1.0) > depth ? 1.0 + depth / d_a : simd::splat<V>(beta_max);
}

}  // namespace liqsph
