#pragma once
// What the yield-stress models (bingham.cpp, herschel_bulkley.cpp) share of the shared
// regularisation block: Papanastasiou's factor, the floor of the unregularised law, and the
// names the module list gives them.
#include <cmath>
#include <string>

#include "core/case_spec.hpp"

namespace liqsph::rheology {

inline constexpr double kShearRateFloor = 1e-12;  // 1/s, regularisation "none"

// (1 - exp(-m gd)) / gd of Papanastasiou 1987, which tends to m at rest: written as
// m (1 - e^{-x}) / x with x = m gd, -expm1 keeping it exact for small x.
inline double papanastasiou_factor(double m, double gd) {
  const double x = m * gd;
  return x > 1e-8 ? -std::expm1(-x) / gd : m * (1.0 - 0.5 * x);
}

// "bilinear", "papanastasiou" or "unregularised", and the yield stress's kind, as
// "<model>[<regularisation>,yield=<constant|pressure>" for describe() to close.
inline std::string describe_yield_model(const char* model, const RheologySpec& r) {
  std::string s = std::string(model) + "[";
  s += r.regularisation == Regularisation::Bilinear        ? "bilinear"
       : r.regularisation == Regularisation::Papanastasiou ? "papanastasiou"
                                                           : "unregularised";
  return s + (r.yield_stress.ratio > 0 ? ",yield=pressure" : ",yield=constant");
}

}  // namespace liqsph::rheology
