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
  const double g1 = gamma - 1.0, r = rho / rho0;
  double u = 1.0;
  if (g1 == 6.0) {  // the usual gamma = 7, without std::pow
    const double r2 = r * r;
    u = r2 * r2 * r2;
  } else if (g1 != 0.0) {
    u = std::pow(r, g1);
  }
  return -1.0 / (c0 * c0 * u);
}

// (1 + g1 y)^(1/g1) (exp(y) for g1 = 0), for one g1: the series sum_k c_k y^k,
// c_k = prod_{m<k} (1 - m g1) / k!, to y^5 where max(1, |g1|) |y| <= 2e-3. The first term left
// out, c_6 y^6, is then below 2e-18 for gamma up to 7 (c_6 = -866 at g1 = 6), under the
// round-off of the 1 it is added to. Larger |y| (a coarse, slow case) takes the closed form.
// The coefficients are set once per particle i, and the series is summed by Estrin's scheme
// (1 + y) + y^2 ((c2 + c3 y) + y^2 (c4 + c5 y)), whose dependency chain is half of Horner's.
class HydrostaticSeries {
 public:
  explicit HydrostaticSeries(double g1 = 0.0) : g1_(g1), limit_(2e-3 / std::max(1.0, std::abs(g1))) {
    c2_ = 0.5 * (1.0 - g1);
    c3_ = c2_ * (1.0 - 2.0 * g1) / 3.0;
    c4_ = c3_ * (1.0 - 3.0 * g1) / 4.0;
    c5_ = c4_ * (1.0 - 4.0 * g1) / 5.0;
  }
  double g1() const { return g1_; }
  // |y| up to which the series holds
  double limit() const { return limit_; }
  // The series alone, for a double or for the lanes of a vector (pair_forces_clusters.hpp)
  template <class T>
  T series(T y) const {
    const T y2 = y * y;
    return (1.0 + y) + y2 * ((c2_ + c3_ * y) + y2 * (c4_ + c5_ * y));
  }
  double ratio(double y) const {
    if (std::abs(y) <= limit_) return series(y);
    if (g1_ == 0.0) return std::exp(y);
    return std::pow(std::max(0.0, 1.0 + g1_ * y), 1.0 / g1_);
  }

 private:
  double g1_, limit_, c2_ = 0, c3_ = 0, c4_ = 0, c5_ = 0;
};

// One ratio for an exponent met once: the series' coefficients are set up on every call,
// which is fine off the hot path (the pair loop keeps one series per particle, and calls
// this only where two materials of different gamma meet) and in the tests.
inline double hydrostatic_ratio(double y, double g1) { return HydrostaticSeries(g1).ratio(y); }

}  // namespace liqsph
