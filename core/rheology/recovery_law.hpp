#pragma once
// Recovery of rigidity, thesis eq. 4.4: the plastic viscosity eta_y as a function of the
// accumulated strain invariant gamma (eq. 4.3),
//   eta_y = A             if gamma <= gamma_c
//   eta_y = B gamma + C   if gamma >  gamma_c          (thesis law, `continuous` false)
//   eta_y = max(A, B gamma + C)  above gamma_c         (continuous variant)
// Table 4.4's Models 1 and 2 have B gamma_c + C = 0, so the thesis law drops below A (to
// ~0) just past gamma_c and climbs back above A within A/B of strain (9e-6 for Model 1).
// The continuous variant removes that dip. A line that would go negative (possible with
// other B, C) is floored at 0: a negative viscosity would feed energy into the flow.
// An optional max_viscosity bounds the line (the law itself is unbounded).
#include <algorithm>

#include "core/case_spec.hpp"

namespace liqsph::rheology {

inline double recovered_viscosity(const RecoverySpec& r, double strain) {
  if (strain <= r.critical_strain) return r.A;
  double line = std::max(0.0, r.B * strain + r.C);
  if (r.continuous) line = std::max(r.A, line);
  return r.max_viscosity > 0 ? std::min(line, r.max_viscosity) : line;
}

}  // namespace liqsph::rheology
