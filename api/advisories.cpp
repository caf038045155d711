#include "api/advisories.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/kernels/kernels.hpp"
#include "core/kernels/lattice_stability.hpp"
#include "core/physics/xsph.hpp"
#include "core/rheology/rheology.hpp"

namespace liqsph::api::detail {
namespace {

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

// lattice_min_stiffness for the case's kernel and dimension (a few milliseconds)
double min_stiffness(KernelKind kernel, int dimension, double ratio) {
  const int k = dimension == 3 ? 13 : 25;
  switch (kernel) {
    case KernelKind::Quintic:
      return dimension == 3 ? lattice_min_stiffness<kernels::Quintic<3>>(ratio, k)
                            : lattice_min_stiffness<kernels::Quintic<2>>(ratio, k);
    case KernelKind::CubicSpline:
      return dimension == 3 ? lattice_min_stiffness<kernels::CubicSpline<3>>(ratio, k)
                            : lattice_min_stiffness<kernels::CubicSpline<2>>(ratio, k);
    case KernelKind::WendlandC2:
      return dimension == 3 ? lattice_min_stiffness<kernels::WendlandC2<3>>(ratio, k)
                            : lattice_min_stiffness<kernels::WendlandC2<2>>(ratio, k);
    case KernelKind::Gaussian:
      return dimension == 3 ? lattice_min_stiffness<kernels::Gaussian<3>>(ratio, k)
                            : lattice_min_stiffness<kernels::Gaussian<2>>(ratio, k);
  }
  return 0.0;
}

}  // namespace

std::vector<std::string> advisories(const CaseSpec& spec) {
  std::vector<std::string> out;
  if (const auto& dropped = spec.output.dropped_snapshot_times; !dropped.empty()) {
    std::string list;
    for (std::size_t n = 0; n < dropped.size() && n < 5; ++n) list += (n ? ", " : "") + fmt(dropped[n]);
    if (dropped.size() > 5) list += ", ...";
    out.push_back("/output/snapshot_times: " + std::to_string(dropped.size()) + " time" + (dropped.size() == 1 ? "" : "s") +
                  " beyond end_time = " + fmt(spec.end_time) + " s (" + list + " s) " + (dropped.size() == 1 ? "is" : "are") +
                  " not taken (the run still ends with a snapshot at end_time); {\"every\": T} keeps a grid of "
                  "snapshots whatever the end time");
  }
  // base shaking that never acts within the run, or with no amplitude
  if (spec.base_shaking) {
    const BaseShakingSpec& b = *spec.base_shaking;
    if (b.start >= spec.end_time)
      out.push_back("/physics/base_shaking/start " + fmt(b.start) + " s is at or after end_time = " + fmt(spec.end_time) +
                    " s: the run ends before the shaking begins");
    double peak = 0;
    if (b.form == BaseShakingSpec::Form::Sinusoid)
      for (double a : b.sinusoid.amplitude) peak = std::max(peak, std::abs(a));
    else
      for (const auto& a : b.record.acceleration)
        for (double c : a) peak = std::max(peak, std::abs(c));
    if (peak == 0)
      out.push_back("/physics/base_shaking: the acceleration is zero throughout; the case runs as if unshaken");
  }
  // a fixed dt past the explicit viscous limit (the run's monitor, viscous_time_step, stops it
  // at its first step): nu_max from the materials at rest, a Bingham cap included
  const bool implicit = spec.viscosity_solver && spec.viscosity_solver->method == ViscositySolver::Implicit;
  if (!spec.time_step.adaptive && !implicit && spec.limits.max_viscous_dt_ratio > 0) {
    const double h = spec.spacing * spec.smoothing_ratio;
    for (const MaterialSpec& m : spec.materials) {
      const double mu = rheology::viscosity_at_rest(m);
      const double limit = spec.limits.max_viscous_dt_ratio * h * h * m.density / mu;
      if (mu > 0 && spec.time_step.fixed_dt > limit)
        out.push_back("/numerics/time_step/dt " + fmt(spec.time_step.fixed_dt) + " s is above the explicit viscous limit " +
                      fmt(spec.limits.max_viscous_dt_ratio) + " h^2 rho / mu = " + fmt(limit) + " s of material '" + m.name +
                      "' (mu = " + fmt(mu) + " Pa s at rest): the run stops at its first step (monitor "
                      "viscous_time_step); take dt below it, an adaptive step, or numerics.viscosity_solver 'implicit'");
    }
  }
  double g2 = 0;
  for (int d = 0; d < spec.dimension; ++d) g2 += spec.gravity[d] * spec.gravity[d];
  const bool gravity = g2 > 0;
  // a fixed dt past the first step's acoustic and force bounds (Morris et al. 1997 eqs. 9-10,
  // with the adaptive step's constants) by more than the shipped cases go: dam-break.json runs
  // at 1.45 times the lesser (the most of any), and stopped unstable at 1.74 times (at t = 0.1 s)
  if (!spec.time_step.adaptive) {
    const TimeStepSpec& ts = spec.time_step;
    const double h = spec.spacing * spec.smoothing_ratio;
    double c0 = 0.0;
    for (const MaterialSpec& m : spec.materials) c0 = std::max(c0, m.sound_speed);
    const double cfl = c0 > 0 ? ts.cfl * h / c0 : HUGE_VAL;
    const double force = gravity ? ts.force * std::sqrt(h / std::sqrt(g2)) : HUGE_VAL;
    const double bound = std::min(cfl, force);
    if (ts.fixed_dt > 1.5 * bound)
      out.push_back("/numerics/time_step/dt " + fmt(ts.fixed_dt) + " s is " + fmt(ts.fixed_dt / bound) +
                    " times the first step's bound " + fmt(bound) + " s (" +
                    (cfl <= force ? "acoustic, " + fmt(ts.cfl) + " h / c0" : "force, " + fmt(ts.force) + " sqrt(h / |g|)") +
                    "; Morris et al. 1997). The shipped cases run at up to 1.45 times it, and the dam break stops "
                    "unstable (exit 3) at 1.74 times: take a smaller dt, or time_step.mode 'adaptive', which keeps "
                    "within the bounds");
  }
  const bool walls = std::any_of(spec.bodies.begin(), spec.bodies.end(),
                                 [](const BodySpec& b) { return b.kind == BodyKind::Wall; });
  if (gravity && walls && spec.walls.sph_interaction && !spec.walls.carries_pressure())
    out.push_back(
        "/physics/walls: zero-pressure walls are the thesis's (Liu & Liu's): with p_w = 0 a wall supplies only the "
        "p_i/rho_i^2 half of the pressure term, so the fluid rows by the walls must carry more than the hydrostatic "
        "pressure (+58 % measured on the floor rows of a settled tank) and still water does not come to rest "
        "(bench/RESULTS.md, 'Still water at rest'); an extrapolated pressure ('adami', 'generalized_adami') holds it");
  if (gravity && walls && !spec.walls.sph_interaction)
    out.push_back("/physics/walls/sph_interaction false: the walls enter no SPH sum, so the fluid by them lacks half "
                  "its kernel support and leans on the Lennard-Jones force alone; still water does not come to rest "
                  "by such walls (true, the default, with the extrapolated pressure holds it)");
  if (gravity && (spec.kernel != KernelKind::Gaussian) && min_stiffness(spec.kernel, spec.dimension, spec.smoothing_ratio) < -1e-6)
    out.push_back("/numerics/smoothing_ratio " + fmt(spec.smoothing_ratio) + " lies outside the " +
                  kernels::kernel_name(spec.kernel) + " kernel's stable lattice window in " + std::to_string(spec.dimension) +
                  "D (core/kernels/lattice_stability.hpp): under a pressure its start lattice is unstable, so a "
                  "scene at rest leaves rest within seconds; the default for this kernel is " +
                  fmt(default_smoothing_ratio(spec.kernel, spec.dimension)) +
                  (spec.kernel == KernelKind::Quintic && spec.smoothing_ratio == 1.1
                       ? " (1.1 is the thesis's: the shipped cases that reproduce its figures keep it on purpose)"
                       : ""));
  if (gravity && spec.dimension == 3 && spec.kernel == KernelKind::Quintic)
    out.push_back("/numerics/kernel 'quintic' in 3D: no smoothing ratio holds still water at rest (at its best, 1.32, "
                  "a bulk mode grows past 1e-3 sqrt(g H) within seconds; bench/RESULTS.md, 'Still water in 3D'); "
                  "the 3D default 'wendland_c2' at 1.05 does");
  if (spec.xsph && spec.xsph->form == XsphForm::Velocity && spec.xsph->epsilon > 0) {
    // core/physics/xsph.hpp: nu = epsilon M2 / (2 D dt)
    const double h = spec.spacing * spec.smoothing_ratio;
    const double per_dt = spec.dimension == 3 ? xsph_velocity_form_viscosity<3>(spec.kernel, h, spec.xsph->epsilon, 1.0)
                                              : xsph_velocity_form_viscosity<2>(spec.kernel, h, spec.xsph->epsilon, 1.0);
    std::string at;
    if (!spec.time_step.adaptive) {
      at = ", at dt = " + fmt(spec.time_step.fixed_dt) + " s: " + fmt(per_dt / spec.time_step.fixed_dt) + " m^2/s";
      for (const MaterialSpec& m : spec.materials)
        at += ", " + fmt(m.density * per_dt / spec.time_step.fixed_dt) + " Pa s in '" + m.name + "' (its own mu at rest " +
              fmt(rheology::viscosity_at_rest(m)) + " Pa s)";
    }
    out.push_back("/physics/xsph/form 'velocity' (Liu & Liu 2003) adds a numerical viscosity nu = epsilon M2 / (2 D dt) = " +
                  fmt(per_dt) + " m^2 / dt" + at +
                  "; it grows as the spacing squared and doubles when dt halves, so the answer depends on the step "
                  "(core/physics/xsph.hpp)");
  }
  return out;
}

std::vector<std::string> document_advisories(const nlohmann::json& doc) {
  std::vector<std::string> out;
  const auto materials = doc.find("materials");
  if (materials == doc.end() || !materials->is_object()) return out;
  for (const auto& [name, m] : materials->items()) {
    // a viscosity beside a rheology that does not read it (every model but 'newtonian' takes
    // its own parameters: core/rheology/registry.cpp)
    if (m.is_object() && m.contains("rheology") && m["rheology"].is_object() &&
        m["rheology"].value("model", "") != "newtonian")
      for (const char* member : {"kinematic_viscosity", "dynamic_viscosity"})
        if (m.contains(member))
          out.push_back("/materials/" + name + "/" + member + ": not used: the rheology '" +
                        m["rheology"].value("model", "") + "' sets this material's viscosity from its own parameters");
    static const nlohmann::json::json_pointer at("/rheology/yield_stress/residual_strength");
    if (!m.is_object() || !m.contains(at)) continue;
    const nlohmann::json* rs = &m.at(at);
    if (rs->value("method", "") == "olson_stark_2002" && rs->value("n1_60", 0.0) > 12.0)
      out.push_back("/materials/" + name + "/rheology/yield_stress/residual_strength/n1_60 " +
                    fmt(rs->value("n1_60", 0.0)) +
                    ": Olson & Stark (2002) fitted S_r/sigma'_v0 = 0.03 + 0.0075 (N1)60 to flow failures with "
                    "(N1)60 <= 12; above that the line is extrapolated, and soil that dense rarely flows");
  }
  return out;
}

}  // namespace liqsph::api::detail
