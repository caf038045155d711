#pragma once
// delta-SPH density diffusion, the Fourtakas hydrostatic part of the fused pair loop
// (pair_terms.hpp, which describes the forms and their sources), kept apart so that another
// loop over pairs can share it and a test can hold it to the closed form.
#include <algorithm>
#include <cmath>

namespace liqsph {

// The Fourtakas hydrostatic density at j on the Tait profile through i (pair_terms.hpp):
//   rho^H_j|i = rho0 (u_i + k g.x_ij)^e,  u_i = (rho_i/rho0)^(gamma-1), k = -(gamma-1)/c0^2,
//   e = 1/(gamma-1)
// (gamma = 1: rho_i exp(-g.x_ij / c0^2)). Since rho0 u_i^e = rho_i it is rho_i times
//   (1 + g1 y)^(1/g1),  g1 = gamma - 1,  y = s_i g.x_ij,  s_i = -1 / (c0^2 u_i),
// which is exp(y) at g1 = 0. The slope s_i is per particle (one pow per particle, not per
// pair); the ratio is a binomial series in y, since y is of order g h / c0^2 (1e-5 to 1e-3).

// s_i = -1 / (c0^2 u_i)
inline double hydrostatic_slope(double rho, double rho0, double gamma, double c0) {
  const double g1 = gamma - 1.0;
  const double u = g1 != 0.0 ? std::pow(rho / rho0, g1) : 1.0;
  return -1.0 / (c0 * c0 * u);
}

// (1 + g1 y)^(1/g1) (exp(y) for g1 = 0). The series sum_k c_k y^k, c_k = prod_{m<k} (1 - m g1)
// / k!, to y^5 where max(1, |g1|) |y| <= 2e-3: the first term left out, c_6 y^6, is then below
// 2e-18 for gamma up to 7 (c_6 = -866 at g1 = 6), under the round-off of the 1 it is added
// to. Larger |y| (a coarse, slow case) takes the closed form.
inline double hydrostatic_ratio(double y, double g1) {
  if (std::abs(y) * std::max(1.0, std::abs(g1)) <= 2e-3) {
    const double c2 = 0.5 * (1.0 - g1), c3 = c2 * (1.0 - 2.0 * g1) / 3.0, c4 = c3 * (1.0 - 3.0 * g1) / 4.0,
                 c5 = c4 * (1.0 - 4.0 * g1) / 5.0;
    return 1.0 + y * (1.0 + y * (c2 + y * (c3 + y * (c4 + y * c5))));
  }
  if (g1 == 0.0) return std::exp(y);
  return std::pow(std::max(0.0, 1.0 + g1 * y), 1.0 / g1);
}

}  // namespace liqsph
