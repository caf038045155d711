#pragma once
// Morris, Fox & Zhu (1997): a wall particle B seen from a fluid particle A takes the
// velocity v_B = v_w - (d_B/d_A)(v_A - v_w), extrapolated so that the velocity vanishes on
// the wall surface rather than at B. Then v_A - v_B = beta (v_A - v_w) with
// beta = min(beta_max, 1 + d_B/d_A); d = distance to the surface (d_A from B's normal).
#include "core/vec.hpp"

namespace liqsph {

template <int D>
inline double no_slip_beta(const Vec<D>& normal_B, double depth_B, const Vec<D>& x_AB, double beta_max) {
  const double dA = normal_B.dot(x_AB) - depth_B;
  return dA * (beta_max - 1.0) > depth_B ? 1.0 + depth_B / dA : beta_max;
}

}  // namespace liqsph
