#include "core/sim/output_schedule.hpp"

#include <cmath>

namespace liqsph {

double next_probe_after(double last, double interval, double t, double tol) {
  if (!(interval > 0)) return t;
  const double next = last + interval;
  const double behind = t - tol - next;
  if (behind < 0) return next;
  const double jumped = next + (std::floor(behind / interval) + 1) * interval;
  return std::isfinite(jumped) && jumped > t - tol ? jumped : t;
}

}  // namespace liqsph
