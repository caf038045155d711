#include "api/study_refine.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace liqsph::api {

using nlohmann::json;

namespace {

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// How far `length` is from a whole number of spacings `s`, as a fraction of one spacing.
double misfit(double length, double s) {
  const double n = length / s;
  return std::abs(n - std::round(n));
}

constexpr double kWhole = 1e-6;  // a length within this many spacings of a whole number is whole

// The lengths that must stay whole numbers of spacings: the fluid boxes' extents and the
// periodic lengths of the domain (a box wall's thickness follows its rows, below).
std::vector<double> whole_lengths(const CaseSpec& spec) {
  std::vector<double> out;
  for (const BodySpec& b : spec.bodies)
    if (const auto* box = std::get_if<BoxShape>(&b.shape); box && b.kind == BodyKind::Fluid)
      for (int d = 0; d < spec.dimension; ++d) out.push_back(box->max[d] - box->min[d]);
  for (int d = 0; d < spec.dimension; ++d)
    if (spec.periodic[d]) out.push_back(spec.domain_max[d] - spec.domain_min[d]);
  return out;
}

// The largest viscous kinematic viscosity of the case's materials (their Newtonian or plastic
// viscosity; a rheology's cap is not known here).
double max_nu(const CaseSpec& spec) {
  double nu = 0.0;
  for (const MaterialSpec& m : spec.materials)
    if (m.density > 0) nu = std::max(nu, m.dynamic_viscosity / m.density);
  return nu;
}

}  // namespace

RefinedCase refine_case(const json& base_doc, const CaseSpec& base, double target_factor, int exponent) {
  RefinedCase out;
  out.doc = base_doc;
  const double s0 = base.spacing;
  double s = s0 * target_factor;

  // snap the spacing so that the lengths the base holds whole stay whole
  std::vector<double> lengths;
  for (double L : whole_lengths(base))
    if (L > 0 && misfit(L, s0) < kWhole) lengths.push_back(L);
  if (!lengths.empty() && target_factor != 1.0) {
    const double ref = *std::min_element(lengths.begin(), lengths.end());
    const double n_target = ref / s;
    const long lo = std::max(1L, static_cast<long>(std::floor(n_target * 0.8)));
    const long hi = static_cast<long>(std::ceil(n_target * 1.25)) + 1;
    double best_misfit = std::numeric_limits<double>::infinity(), best_s = s;
    for (long n = lo; n <= hi; ++n) {
      const double cand = ref / static_cast<double>(n);
      double worst = 0.0;
      for (double L : lengths) worst = std::max(worst, misfit(L, cand));
      const bool better = worst < best_misfit - kWhole ||
                          (std::abs(worst - best_misfit) <= kWhole && std::abs(cand - s) < std::abs(best_s - s));
      if (better) best_misfit = worst, best_s = cand;
    }
    if (best_misfit < kWhole) {
      s = best_s;
    } else {
      out.notes.push_back("no spacing near " + fmt(s) + " m keeps every box and periodic length a whole number of "
                          "spacings; the geometry is filled at " + fmt(s) + " m as it comes");
    }
  }
  out.spacing = s;
  out.doc["spacing"] = s;
  const double f = s / s0;

  // box walls keep their rows, the face on a fluid box fixed
  const int D = base.dimension;
  json& bodies = out.doc["bodies"];
  std::vector<const BoxShape*> fluid_boxes;
  for (const BodySpec& b : base.bodies)
    if (b.kind == BodyKind::Fluid)
      if (const auto* box = std::get_if<BoxShape>(&b.shape)) fluid_boxes.push_back(box);
  json& domain = out.doc["domain"];
  for (std::size_t i = 0; i < base.bodies.size() && i < bodies.size(); ++i) {
    const BodySpec& b = base.bodies[i];
    const auto* box = std::get_if<BoxShape>(&b.shape);
    if (b.kind != BodyKind::Wall || !box || !bodies[i].contains("box")) continue;
    for (int d = 0; d < D; ++d) {
      const double thick = box->max[d] - box->min[d];
      const double rows = std::round(thick / s0);
      if (rows < 1 || misfit(thick, s0) > kWhole) continue;
      const double tol = 1e-9 * std::max(1.0, std::abs(thick)) + 1e-6 * s0;
      for (const BoxShape* fb : fluid_boxes) {
        if (std::abs(box->max[d] - fb->min[d]) < tol) {  // a wall below the fluid along d
          bodies[i]["box"]["min"][d] = box->max[d] - rows * s;
          break;
        }
        if (std::abs(box->min[d] - fb->max[d]) < tol) {  // above it
          bodies[i]["box"]["max"][d] = box->min[d] + rows * s;
          break;
        }
      }
      // the domain holds the walls (a spacing of margin, as the base had at least that)
      const double lo = bodies[i]["box"]["min"][d].get<double>(), hi = bodies[i]["box"]["max"][d].get<double>();
      if (!base.periodic[d]) {
        if (lo - s < domain["min"][d].get<double>()) domain["min"][d] = lo - s;
        if (hi + s > domain["max"][d].get<double>()) domain["max"][d] = hi + s;
      }
    }
  }

  // a Lennard-Jones cut-off given in metres is tied to the spacing (Monaghan 1994: r0 = dx)
  if (out.doc.contains("physics") && out.doc["physics"].contains("walls") &&
      out.doc["physics"]["walls"].contains("lennard_jones") &&
      out.doc["physics"]["walls"]["lennard_jones"].contains("cutoff")) {
    json& r0 = out.doc["physics"]["walls"]["lennard_jones"]["cutoff"];
    if (r0.is_number() && r0.get<double>() > 0) r0 = r0.get<double>() * f;
  }

  // a fixed time step scales with the spacing
  const bool adaptive = base.time_step.adaptive;
  if (adaptive) {
    out.time_step_exponent = 0;
  } else {
    int q = exponent;
    if (q == 0) {
      const double nu = max_nu(base), h = s0 * base.smoothing_ratio;
      q = (nu > 0 && base.time_step.fixed_dt >= 0.5 * 0.125 * h * h / nu) ? 2 : 1;
    }
    out.time_step_exponent = q;
    json& numerics = out.doc["numerics"];
    json& ts = numerics["time_step"];
    if (!ts.is_object()) ts = json::object();
    ts["mode"] = "fixed";
    ts["dt"] = base.time_step.fixed_dt * std::pow(f, q);
  }
  return out;
}

}  // namespace liqsph::api
