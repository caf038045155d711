// Convergence analysis of a study (issue 10 §2-§3): the observed order, the Richardson
// extrapolated value and Roache's grid convergence index (GCI) from three members, the
// Pareto front of error against cost, and the predicted error and cost of one more level.
//
// The three-level procedure is the one the ASME Journal of Fluids Engineering prescribes
// (Celik et al. 2008, "Procedure for estimation and reporting of uncertainty due to
// discretization in CFD applications"), which admits a non-constant refinement ratio:
//   p = |ln|e32/e21| + q(p)| / ln r21,  q(p) = ln((r21^p - s) / (r32^p - s)),
//   s = sign(e32/e21),  e21 = f2 - f1,  e32 = f3 - f2,
// with member 1 the finest (h1 < h2 < h3), r21 = h2/h1, r32 = h3/h2. Then
//   f_ext = (r21^p f1 - f2) / (r21^p - 1),  GCI21 = Fs |(f1 - f2) / f1| / (r21^p - 1),
// Fs = 1.25 for three levels (Roache 1998). Roache's asymptotic-range check, GCI32 ~ r21^p
// GCI21, is reported, but with three levels it only measures f1/f2 (p is fitted so that
// e32 = r^p e21), so it cannot tell a pre-asymptotic ladder from a converged one. With a
// fourth, coarser level the order is observed twice (levels 1-3 and 2-4) and the ladder is
// in the asymptotic range when the two agree within the tolerance (as a fraction of p);
// with three the range is reported as unchecked.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace liqsph::studies {

// One member's quantity at its characteristic spacing h (any length, e.g. the particle
// spacing): the three finest of a ladder go into richardson().
struct Level {
  double h = 0.0;
  double value = 0.0;
};

struct ConvergenceEstimate {
  double observed_order = 0.0;     // p
  double extrapolated = 0.0;       // f_ext from the two finest levels
  double gci_fine = 0.0;           // GCI21, a fraction of |f1| (0.01 = 1 %)
  double gci_coarse = 0.0;         // GCI32
  double asymptotic_ratio = 0.0;   // Roache's GCI32 / (r21^p GCI21) (= f1/f2 for a constant ratio)
  std::optional<double> coarser_order;  // p of levels 2-4, when a fourth level was given
  bool asymptotic = false;         // the two observed orders agree (needs four levels)
  bool oscillatory = false;        // e32 / e21 < 0: the value does not converge monotonically
  bool converged = false;          // the three values agree to round-off: p is undefined
  std::vector<std::string> warnings;  // why the estimate should not be trusted, if it should not
};

// Three or more levels in any order (sorted by h here; the three finest give the estimate,
// the fourth finest checks the asymptotic range). Throws std::invalid_argument when fewer
// than three are given, two share a spacing, or a spacing is not positive.
ConvergenceEstimate richardson(std::vector<Level> levels, double safety_factor = 1.25,
                               double asymptotic_tolerance = 0.1);

// A member as the cost-accuracy analysis sees it.
struct CostPoint {
  double error = 0.0;  // against the reference (or the GCI), >= 0
  double cost = 0.0;   // e.g. wall seconds, > 0
};

// Indices of the members no other member beats in both error and cost (ties in both keep
// every tied member), in increasing cost.
std::vector<std::size_t> pareto_front(const std::vector<CostPoint>& points);

// What one more refinement by `ratio` (the next h = h1 / ratio) should give: the error
// falls as h^p, and the cost follows the power law of the two finest members' costs in h
// (cost ~ h^-k, k = ln(c1 / c2) / ln(h2 / h1)).
struct NextLevel {
  double h = 0.0;
  double predicted_error = 0.0;   // |f1 - f_ext| scaled by ratio^-p
  double predicted_cost = 0.0;
  double cost_exponent = 0.0;     // k
};
NextLevel next_level(const ConvergenceEstimate& estimate, const std::vector<Level>& levels,
                     const std::vector<double>& costs, double ratio);

}  // namespace liqsph::studies
