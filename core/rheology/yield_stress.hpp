#pragma once
// Yield stress (the thesis's minimum undrained shear strength tau_min):
//   tau_min = constant + ratio * max(p, 0).
// Constant: Cases 1-2, eq. 4.1 (gamma_sat h cos(theta) sin(theta) at mid-depth).
// Ratio: Case 3, eq. 4.2 (R = cos(theta) sin(theta)): strength grows with each particle's
// confining pressure. Tension (p < 0, which weakly compressible SPH shows near a free
// surface) gives no strength, as for a cohesionless soil.
#include <algorithm>
#include <cmath>

#include "core/case_spec.hpp"

namespace liqsph::rheology {

// The thesis's eqs. 4.1-4.2, the minimum undrained strength from the ground's inclination
// theta = atan(gradient) (Hamada & Wakamatsu's reading: the strength that just holds the slope
// at rest):
//   eq. 4.1  tau_min = gamma h cos(theta) sin(theta), at the depth h of unit weight gamma (Pa);
//   eq. 4.2  R = cos(theta) sin(theta), the ratio tau_min / p (1).
inline double slope_yield_stress(double gradient, double unit_weight, double depth) {
  const double theta = std::atan(gradient);
  return unit_weight * depth * std::cos(theta) * std::sin(theta);
}
inline double slope_yield_ratio(double gradient) {
  const double theta = std::atan(gradient);
  return std::cos(theta) * std::sin(theta);
}

// pore_pressure: u below the water table (0 without one); read only by an effective ratio.
inline double yield_stress_at(const YieldStressSpec& y, double pressure, double pore_pressure = 0.0) {
  return y.constant + y.ratio * std::max(y.effective ? pressure - pore_pressure : pressure, 0.0);
}

// u = rho_w |g_y| (level - y) below the table, 0 above it (WaterTableSpec).
inline double hydrostatic_pore_pressure(const WaterTableSpec& w, double gravity_y, double y) {
  return y < w.level ? w.density * std::abs(gravity_y) * (w.level - y) : 0.0;
}

}  // namespace liqsph::rheology
