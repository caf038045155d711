#pragma once
// The Tait equation of state (eq. 3.23), p = B ((rho/rho0)^gamma - 1), both ways: the pressure
// of a density (the EOS pass, walls that carry a density) and the density of a pressure (the
// hydrostatic start, walls that carry a pressure).
#include <cmath>

namespace liqsph {

inline double tait_pressure(double rho, double rho0, double B, double gamma) {
  const double s = rho / rho0;
  if (gamma == 7.0) {  // the usual exponent, without std::pow
    const double s2 = s * s, s3 = s2 * s;
    return B * (s3 * s3 * s - 1.0);
  }
  return B * (std::pow(s, gamma) - 1.0);
}

inline double tait_density(double rho0, double B, double gamma, double p) {
  return rho0 * std::pow(1.0 + p / B, 1.0 / gamma);
}

}  // namespace liqsph
