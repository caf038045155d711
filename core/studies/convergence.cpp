#include "core/studies/convergence.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace liqsph::studies {
namespace {

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

std::vector<std::size_t> order_by_h(const std::vector<Level>& levels) {
  std::vector<std::size_t> idx(levels.size());
  std::iota(idx.begin(), idx.end(), 0);
  std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return levels[a].h < levels[b].h; });
  return idx;
}

// Celik et al. 2008, eqs. 1-4, on three levels sorted finest first.
ConvergenceEstimate three_level(const Level* l, double safety_factor) {
  const double h1 = l[0].h, h2 = l[1].h, h3 = l[2].h;
  const double f1 = l[0].value, f2 = l[1].value, f3 = l[2].value;
  const double r21 = h2 / h1, r32 = h3 / h2;
  const double e21 = f2 - f1, e32 = f3 - f2;
  ConvergenceEstimate out;

  const double scale = std::max({std::abs(f1), std::abs(f2), std::abs(f3), std::numeric_limits<double>::min()});
  const double round_off = 64 * std::numeric_limits<double>::epsilon() * scale;
  if (std::abs(e21) <= round_off && std::abs(e32) <= round_off) {
    out.converged = true;
    out.extrapolated = f1;
    out.warnings.push_back("the three values agree to round-off: no order can be observed");
    return out;
  }
  if (std::abs(e21) <= round_off) {
    // the two finest agree: the finest is as good as the extrapolation can make it
    out.extrapolated = f1;
    out.observed_order = std::numeric_limits<double>::infinity();
    out.warnings.push_back("the two finest values agree to round-off while the coarsest differs: the order is unbounded");
    return out;
  }

  const double ratio = e32 / e21;
  const double s = ratio > 0 ? 1.0 : -1.0;
  out.oscillatory = s < 0;
  // eqs. 3a-3c by fixed-point iteration from the constant-ratio value
  double p = std::abs(std::log(std::abs(ratio))) / std::log(r21);
  for (int it = 0; it < 200; ++it) {
    const double num = std::pow(r21, p) - s, den = std::pow(r32, p) - s;
    const double q = (num > 0 && den > 0) ? std::log(num / den) : 0.0;
    const double next = std::abs(std::log(std::abs(ratio)) + q) / std::log(r21);
    if (!std::isfinite(next)) break;
    const bool done = std::abs(next - p) < 1e-12 * std::max(1.0, p);
    p = next;
    if (done) break;
  }
  out.observed_order = p;
  const double r21p = std::pow(r21, p), r32p = std::pow(r32, p);
  out.extrapolated = (r21p * f1 - f2) / (r21p - 1.0);
  const double tiny = std::numeric_limits<double>::min();
  out.gci_fine = safety_factor * std::abs(e21 / std::max(std::abs(f1), tiny)) / (r21p - 1.0);
  out.gci_coarse = safety_factor * std::abs(e32 / std::max(std::abs(f2), tiny)) / (r32p - 1.0);
  out.asymptotic_ratio = out.gci_coarse / (r21p * out.gci_fine);
  if (out.oscillatory)
    out.warnings.push_back("the value oscillates with refinement (e32/e21 = " + fmt(ratio) +
                           "): the order and the GCI are only indicative");
  if (p < 0.5 || p > 6)
    out.warnings.push_back("the observed order " + fmt(p) + " is far from any scheme's formal order");
  return out;
}

}  // namespace

ConvergenceEstimate richardson(std::vector<Level> levels, double safety_factor, double asymptotic_tolerance) {
  if (levels.size() < 3) throw std::invalid_argument("richardson: needs three or more levels");
  std::sort(levels.begin(), levels.end(), [](const Level& a, const Level& b) { return a.h < b.h; });
  for (const Level& l : levels)
    if (!(l.h > 0) || !std::isfinite(l.h) || !std::isfinite(l.value))
      throw std::invalid_argument("richardson: spacings must be positive and values finite");
  for (std::size_t i = 1; i < levels.size(); ++i)
    if (levels[i].h == levels[i - 1].h)
      throw std::invalid_argument("richardson: two levels share the spacing " + fmt(levels[i].h));

  ConvergenceEstimate out = three_level(levels.data(), safety_factor);
  if (out.converged || !std::isfinite(out.observed_order)) return out;
  if (levels.size() < 4) {
    out.warnings.push_back("three levels: the asymptotic range is not checked (a fourth, coarser level would)");
    return out;
  }
  const ConvergenceEstimate coarser = three_level(levels.data() + 1, safety_factor);
  if (coarser.converged || !std::isfinite(coarser.observed_order)) return out;
  out.coarser_order = coarser.observed_order;
  const double drift = std::abs(out.observed_order - coarser.observed_order);
  out.asymptotic = drift <= asymptotic_tolerance * out.observed_order && !out.oscillatory && !coarser.oscillatory;
  if (!out.asymptotic)
    out.warnings.push_back("not in the asymptotic range: the observed order is " + fmt(out.observed_order) +
                           " on the finest three levels and " + fmt(coarser.observed_order) +
                           " on the next three; refine further before trusting the extrapolation");
  return out;
}

std::vector<std::size_t> pareto_front(const std::vector<CostPoint>& points) {
  std::vector<std::size_t> front;
  for (std::size_t i = 0; i < points.size(); ++i) {
    bool dominated = false;
    for (std::size_t j = 0; j < points.size() && !dominated; ++j) {
      if (j == i) continue;
      const bool no_worse = points[j].error <= points[i].error && points[j].cost <= points[i].cost;
      const bool better = points[j].error < points[i].error || points[j].cost < points[i].cost;
      dominated = no_worse && better;
    }
    if (!dominated) front.push_back(i);
  }
  std::sort(front.begin(), front.end(), [&](std::size_t a, std::size_t b) { return points[a].cost < points[b].cost; });
  return front;
}

NextLevel next_level(const ConvergenceEstimate& estimate, const std::vector<Level>& levels,
                     const std::vector<double>& costs, double ratio) {
  if (levels.size() < 2 || costs.size() != levels.size())
    throw std::invalid_argument("next_level: needs two or more levels, each with its cost");
  if (!(ratio > 1)) throw std::invalid_argument("next_level: the refinement ratio must exceed 1");
  const auto idx = order_by_h(levels);
  const Level& fine = levels[idx[0]];
  const Level& medium = levels[idx[1]];
  const double c1 = costs[idx[0]], c2 = costs[idx[1]];
  NextLevel out;
  out.h = fine.h / ratio;
  const double p = estimate.observed_order;
  out.predicted_error = std::isfinite(p) ? std::abs(fine.value - estimate.extrapolated) / std::pow(ratio, p) : 0.0;
  out.cost_exponent = (c1 > 0 && c2 > 0) ? std::log(c1 / c2) / std::log(medium.h / fine.h) : 0.0;
  out.predicted_cost = c1 * std::pow(ratio, out.cost_exponent);
  return out;
}

}  // namespace liqsph::studies
