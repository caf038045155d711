#pragma once
// Reference solutions the code provides: used by the studies (core/studies/quantity.hpp),
// the validation tests and the benchmarks.
#include <algorithm>
#include <cmath>
#include <numbers>

namespace liqsph::reference {

// Start-up Poiseuille flow between plates at y = 0 and y = L driven by a body force F
// (Morris et al. 1997 eq. 22; thesis eq. 3.29 with the sign of its steady term corrected:
// the steady profile is F/(2 nu) y (L - y), and the series decays it from 0 at t = 0).
inline double poiseuille_velocity(double y, double t, double F, double nu, double L, int terms = 200) {
  constexpr double pi = std::numbers::pi;
  double v = F / (2.0 * nu) * y * (L - y);
  for (int n = 0; n < terms; ++n) {
    const double k = 2.0 * n + 1.0;
    v -= 4.0 * F * L * L / (nu * pi * pi * pi * k * k * k) * std::sin(pi * y * k / L) *
         std::exp(-k * k * pi * pi * nu * t / (L * L));
  }
  return v;
}

// Steady plane Poiseuille flow of a Bingham fluid between plates at y = 0 and y = W driven
// by a body force F (Bird, Dai & Yarusso 1983; e.g. Shao & Lo 2003 for SPH): the shear
// stress grows linearly from 0 at the centre, tau = rho F |s| with s = y - W/2, so a plug
// |s| < s0 = tau_y / (rho F) moves rigidly and outside it
//   u(s) = rho F / (2 mu_B) (L^2 - s^2) - tau_y / mu_B (L - |s|),  L = W/2.
inline double bingham_poiseuille_velocity(double y, double F, double rho, double mu_b, double tau_y, double W) {
  const double L = 0.5 * W, s0 = tau_y / (rho * F);
  const double s = std::min(std::max(std::abs(y - L), s0), L);
  return rho * F / (2.0 * mu_b) * (L * L - s * s) - tau_y / mu_b * (L - s);
}

// Martin & Moyce (1952) as tabulated in the thesis, Tables 3.3-3.4, with the thesis's own
// SPH results for beta = 1 (alpha = 0).
struct DamBreakRow {
  double T, X_exp, h_exp, X_thesis, h_thesis;
};
inline constexpr DamBreakRow kMartinMoyce[] = {
    {0.71, 1.33, 0.90, 1.43, 0.901},
    {1.39, 2.25, 0.76, 2.29, 0.759},
    {2.10, 3.22, 0.57, 3.25, 0.605},
    {3.20, 4.80, 0.32, 4.52, 0.392},
};

}  // namespace liqsph::reference
