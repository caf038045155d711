#pragma once
// Yield stress (the thesis's minimum undrained shear strength tau_min):
//   tau_min = constant + ratio * max(p, 0).
// Constant: Cases 1-2, eq. 4.1 (gamma_sat h cos(theta) sin(theta) at mid-depth).
// Ratio: Case 3, eq. 4.2 (R = cos(theta) sin(theta)): strength grows with each particle's
// confining pressure. Tension (p < 0, which weakly compressible SPH shows near a free
// surface) gives no strength, as for a cohesionless soil.
#include <algorithm>

#include "core/case_spec.hpp"

namespace liqsph::rheology {

inline double yield_stress_at(const YieldStressSpec& y, double pressure) {
  return y.constant + y.ratio * std::max(pressure, 0.0);
}

}  // namespace liqsph::rheology
