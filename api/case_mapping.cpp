#include "api/case_mapping.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <type_traits>

#include "api/base_shaking_mapping.hpp"
#include "api/json_members.hpp"
#include "api/material_mapping.hpp"
#include "api/json_pointer.hpp"
#include "api/site_mapping.hpp"
#include "api/validation_error.hpp"
#include "core/kernels/lattice_stability.hpp"
#include "core/error.hpp"
#include "core/sim/probe_types.hpp"

namespace liqsph::api::detail {

using nlohmann::json;

using namespace members;

namespace {
// physics.slope's angle, from angle_deg or gradient_percent (rad)
double slope_angle(const json& slope) {
  if (slope.contains("angle_deg")) return slope["angle_deg"].get<double>() * std::numbers::pi / 180.0;
  return std::atan(slope.at("gradient_percent").get<double>() / 100.0);
}

Point slope_gravity(const json& slope) {
  const double g = value_or(slope, "g", 9.81);
  const double theta = slope_angle(slope);
  return {g * std::sin(theta), -g * std::cos(theta), 0.0};
}

void map_physics(const json& physics, CaseSpec& spec) {
  if (physics.contains("gravity")) spec.gravity = to_point(physics["gravity"]);
  if (physics.contains("slope")) spec.gravity = slope_gravity(physics["slope"]);
  spec.hydrostatic_start = value_or<std::string>(physics, "initial_pressure", "hydrostatic") == "hydrostatic";
  spec.density = value_or<std::string>(physics, "density", "continuity") == "summation"
                     ? DensityMethod::Summation
                     : DensityMethod::Continuity;
  const bool viscous = std::any_of(spec.materials.begin(), spec.materials.end(),
                                   [](const MaterialSpec& m) { return m.viscous(); });
  if (viscous) {
    const auto form = value_or<std::string>(section(physics, "viscosity"), "form", "morris");
    spec.viscosity = form == "stress" ? ViscosityForm::Stress : ViscosityForm::Morris;
    spec.viscosity_eta_factor = value_or(section(physics, "viscosity"), "eta_factor", 0.1);
    if (section(physics, "viscosity").contains("mean"))
      spec.viscosity_harmonic_mean = section(physics, "viscosity")["mean"].get<std::string>() == "harmonic";
  }
  // the default, and the defaults of an object's missing members: DualSPHysics's
  // alpha = 0.01 without the quadratic term (schema)
  const ArtificialViscositySpec av_default{0.01, 0.0, ArtificialViscositySpec{}.phi_factor};
  if (!physics.contains("artificial_viscosity")) {
    spec.artificial_viscosity = av_default;
  } else if (physics["artificial_viscosity"].is_object()) {
    const json& av = physics["artificial_viscosity"];
    ArtificialViscositySpec out = av_default;
    out.alpha = value_or(av, "alpha", out.alpha);
    out.beta = value_or(av, "beta", out.beta);
    out.phi_factor = value_or(av, "phi_factor", out.phi_factor);
    spec.artificial_viscosity = out;
  }
  if (physics.contains("xsph")) {
    XsphSpec out;
    out.epsilon = value_or(physics["xsph"], "epsilon", out.epsilon);
    out.over_walls = value_or<std::string>(physics["xsph"], "walls", "exclude") == "include";
    out.form = value_or<std::string>(physics["xsph"], "form", "position") == "velocity" ? XsphForm::Velocity
                                                                                        : XsphForm::Position;
    spec.xsph = out;
  }
  if (physics.contains("density_diffusion")) {
    const json& dd = physics["density_diffusion"];
    DensityDiffusionSpec out;
    out.form = value_or<std::string>(dd, "form", "fourtakas") == "molteni" ? DensityDiffusionForm::Molteni
                                                                           : DensityDiffusionForm::Fourtakas;
    out.delta = value_or(dd, "delta", out.delta);
    spec.density_diffusion = out;
  }
  if (physics.contains("shifting")) {
    const json& sh = physics["shifting"];
    ShiftingSpec out;
    out.coefficient = value_or(sh, "coefficient", out.coefficient);
    out.tensile_r = value_or(sh, "tensile_r", out.tensile_r);
    out.tensile_n = int_or(sh, "tensile_n", out.tensile_n, "/physics/shifting");
    out.surface_threshold = value_or(sh, "surface_threshold", out.surface_threshold);
    out.max_shift = value_or(sh, "max_shift", out.max_shift);
    out.max_speed = value_or<std::string>(sh, "speed", "particle") == "max";
    spec.shifting = out;
  }
  const json& walls = section(physics, "walls");
  if (walls.contains("lennard_jones")) {
    const json& lj = walls["lennard_jones"];
    LennardJonesSpec out;
    out.strength = lj.at("strength").get<double>();
    out.cutoff = value_or(lj, "cutoff", 0.0);
    out.n1 = int_or(lj, "n1", out.n1, "/physics/walls/lennard_jones");
    out.n2 = int_or(lj, "n2", out.n2, "/physics/walls/lennard_jones");
    spec.walls.lennard_jones = out;
  }
  spec.walls.sph_interaction = value_or(walls, "sph_interaction", true);
  // treatment by name (core/boundary/registry.cpp), or the older 'pressure' spelling of the
  // two it had: 'extrapolated' (adami) and 'zero' (zero_pressure); semantic_checks refuses both.
  // A case that names neither gets default_wall_treatment(), once the numerics are mapped.
  if (walls.contains("treatment"))
    spec.walls.treatment = wall_treatment_by_name(walls["treatment"].get<std::string>()).value_or(WallTreatmentKind::Adami);
  else if (walls.contains("pressure"))
    spec.walls.treatment = walls["pressure"].get<std::string>() == "zero" ? WallTreatmentKind::ZeroPressure
                                                                         : WallTreatmentKind::Adami;
  spec.walls.no_slip = value_or<std::string>(walls, "no_slip", "zero_velocity") ==
                               "morris_extrapolation"
                           ? NoSlip::MorrisExtrapolation
                           : NoSlip::ZeroVelocity;
  spec.walls.morris_beta_max = value_or(walls, "beta_max", 1.5);
}

KernelKind kernel_of(const std::string& name) {
  if (name == "cubic_spline") return KernelKind::CubicSpline;
  if (name == "wendland_c2") return KernelKind::WendlandC2;
  if (name == "gaussian") return KernelKind::Gaussian;
  return KernelKind::Quintic;
}

void map_numerics(const json& n, CaseSpec& spec) {
  spec.kernel = n.contains("kernel") ? kernel_of(n["kernel"].get<std::string>()) : default_kernel(spec.dimension);
  spec.smoothing_ratio = value_or(n, "smoothing_ratio", default_smoothing_ratio(spec.kernel, spec.dimension));
  TimeStepSpec ts;
  if (n.contains("time_step")) {
    const json& t = n["time_step"];
    ts.adaptive = t.at("mode").get<std::string>() == "adaptive";
    ts.fixed_dt = value_or(t, "dt", ts.fixed_dt);
    ts.cfl = value_or(t, "cfl", ts.cfl);
    ts.force = value_or(t, "force", ts.force);
    ts.viscous = value_or(t, "viscous", ts.viscous);
    ts.dt_max = value_or(t, "dt_max", ts.dt_max);
    ts.dt_min = value_or(t, "dt_min", ts.dt_min);
  }
  spec.time_step = ts;
  if (n.contains("viscosity_solver")) {
    const json& vs = n["viscosity_solver"];
    ViscositySolverSpec out;
    out.method = value_or<std::string>(vs, "method", "explicit") == "implicit" ? ViscositySolver::Implicit
                                                                                : ViscositySolver::Explicit;
    out.tolerance = value_or(vs, "tolerance", out.tolerance);
    out.max_iterations = int_or<long>(vs, "max_iterations", out.max_iterations, "/numerics/viscosity_solver");
    spec.viscosity_solver = out;
  }
  if (!n.contains("initial_settling") || n["initial_settling"] == "auto") {
    spec.initial_settling = SettlingSpec{};
    spec.initial_settling->automatic = true;
  } else if (n["initial_settling"].is_object()) {
    const json& st = n["initial_settling"];
    SettlingSpec out;
    out.duration = value_or(st, "duration", out.duration);
    out.damping_time = value_or(st, "damping_time", out.damping_time);
    spec.initial_settling = out;
  }
  spec.end_time = n.at("end_time").get<double>();
  spec.max_steps = int_or<long>(n, "max_steps", 100000000L, "/numerics");
  spec.threads = int_or(n, "threads", 0, "/numerics");
  spec.max_particles = int_or<long>(n, "max_particles", 2000000L, "/numerics");
  spec.cluster_pair_loop = value_or<std::string>(n, "pair_loop", "auto") == "auto";
  spec.pair_list_skin = value_or(n, "pair_list_skin", spec.pair_list_skin);
}


ProbeSpec map_probe(const json& p, std::size_t index) {
  ProbeSpec out;
  out.json_pointer = child_pointer("/probes", index);
  out.name = p.at("name").get<std::string>();
  const ProbeTypeInfo* type = probe_type_by_name(p.at("type").get<std::string>());
  if (!type)  // the schema's enum is the table's (api/registry_schema.cpp)
    throw ValidationError({{out.json_pointer + "/type", "enum", "unknown probe type " + p["type"].dump()}});
  out.kind = type->kind;
  if (p.contains("position")) out.position = to_point(p["position"]);
  if (p.contains("from")) out.from = to_point(p["from"]);
  if (p.contains("to")) out.to = to_point(p["to"]);
  // the type's numeric members, generically (core/sim/probe_types.cpp declares them)
  params::Values given;
  for (const params::Parameter& q : type->parameters) {
    const std::string key(q.name);
    if (!p.contains(key)) continue;
    given.set(q.name, q.integer ? static_cast<double>(int_or<long>(p, key.c_str(), 0, out.json_pointer))
                                : p[key].get<double>());
  }
  try {
    out.parameters = params::resolve(type->parameters, given, out.json_pointer);
  } catch (const CaseError& e) {  // the schema holds the same bounds: only a case that skipped it
    throw ValidationError({{e.where(), "range", e.what()}});
  }
  out.body = value_or<std::string>(p, "body", "");
  if (out.kind == ProbeKind::Particle)
    out.fields = string_list(p, "fields", {"displacement", "velocity"});
  else if (out.kind == ProbeKind::Line)
    out.fields = string_list(p, "fields", {"velocity"});
  return out;
}

}  // namespace

Point to_point(const json& array) {
  Point p{};
  for (std::size_t i = 0; i < 3 && i < array.size(); ++i) p[i] = array[i].get<double>();
  return p;
}

namespace {

// output.snapshot_times: a list (times beyond end_time set aside for a note, so that a
// shortened end_time needs no edit there) or {"every": T, "from": t0}: t0, t0 + T, ... up to
// end_time, and end_time itself. A grid too fine to be a case (semantic_checks refuses more
// than kMaxSnapshots) is not expanded.
std::vector<double> snapshot_times(const json& j, CaseSpec& spec) {
  const double end = spec.end_time, tol = 1e-9 * std::max(1.0, end);
  std::vector<double> out;
  if (j.is_object()) {
    const double every = j.at("every").get<double>(), from = j.value("from", 0.0);
    const double n = std::floor((end - from) / every + 1e-9);
    if (!(n >= 0) || n >= kMaxSnapshots) return out;
    for (long k = 0; k <= static_cast<long>(n); ++k) out.push_back(from + static_cast<double>(k) * every);
    if (out.empty() || out.back() < end - tol) out.push_back(end);
    return out;
  }
  for (double t : j.get<std::vector<double>>()) (t > end + tol ? spec.output.dropped_snapshot_times : out).push_back(t);
  std::sort(out.begin(), out.end());
  std::sort(spec.output.dropped_snapshot_times.begin(), spec.output.dropped_snapshot_times.end());
  return out;
}

}  // namespace

CaseSpec map_case(const json& doc, const std::vector<std::string>& material_order) {
  CaseSpec spec;
  spec.name = doc.at("name").get<std::string>();
  spec.dimension = int_or(doc, "dimension", 2, "");
  spec.spacing = doc.at("spacing").get<double>();

  const json& domain = doc.at("domain");
  spec.domain_min = to_point(domain.at("min"));
  spec.domain_max = to_point(domain.at("max"));
  for (const auto& axis : string_list(domain, "periodic", {}))
    spec.periodic[static_cast<std::size_t>(axis.at(0) - 'x')] = true;

  const json& materials = doc.at("materials");
  std::vector<std::string> names = material_order;
  const bool order_usable =
      names.size() == materials.size() &&
      std::all_of(names.begin(), names.end(), [&](const auto& n) { return materials.contains(n); });
  if (!order_usable) {
    names.clear();
    for (const auto& [name, unused] : materials.items()) {
      (void)unused;
      names.push_back(name);
    }
  }
  for (const auto& name : names) spec.materials.push_back(map_material(name, materials.at(name)));

  const json& bodies = doc.at("bodies");
  for (std::size_t i = 0; i < bodies.size(); ++i) spec.bodies.push_back(map_body(bodies[i], i));
  // Walls without a material take the one of the first fluid body.
  std::string first_fluid_material;
  for (const auto& b : spec.bodies)
    if (b.kind == BodyKind::Fluid) {
      first_fluid_material = b.material;
      break;
    }
  for (auto& b : spec.bodies)
    if (b.material.empty()) b.material = first_fluid_material;

  map_physics(section(doc, "physics"), spec);
  if (section(doc, "physics").contains("base_shaking"))
    spec.base_shaking = map_base_shaking(doc["physics"]["base_shaking"], spec.dimension, "/physics/base_shaking");
  map_numerics(doc.at("numerics"), spec);
  if (const json& walls = section(section(doc, "physics"), "walls"); !walls.contains("treatment") && !walls.contains("pressure"))
    spec.walls.treatment = default_wall_treatment(spec);

  const json& stability = section(doc, "stability");
  spec.limits.max_density_deviation = value_or(stability, "max_density_deviation", 0.1);
  spec.limits.max_speed = value_or(stability, "max_speed", 1e3);
  spec.limits.stop_on_wall_crossing = value_or(stability, "stop_on_wall_crossing", true);
  spec.limits.max_viscous_dt_ratio = value_or(stability, "max_viscous_dt_ratio", spec.limits.max_viscous_dt_ratio);

  if (doc.contains("probes")) {
    const json& probes = doc["probes"];
    for (std::size_t i = 0; i < probes.size(); ++i) spec.probes.push_back(map_probe(probes[i], i));
    for (auto& p : spec.probes)  // a force probe's body by index (semantic_checks says when none matches)
      for (std::size_t b = 0; b < spec.bodies.size(); ++b)
        if (p.kind == ProbeKind::Force && spec.bodies[b].name == p.body) p.body_index = static_cast<std::int32_t>(b);
  }

  if (doc.contains("water_table")) {
    const json& w = doc["water_table"];
    spec.water_table = WaterTableSpec{w.at("level").get<double>(), value_or(w, "density", 1000.0)};
  }
  if (doc.contains("site")) {
    const json& physics = section(doc, "physics");
    std::optional<double> slope;  // physics.slope, as a gradient in %
    if (physics.contains("slope")) {
      // the estimators take the slope's size; a level case (0 %) gives them none
      slope = std::abs(100.0 * std::tan(slope_angle(physics["slope"])));
      if (!(*slope > 0)) slope.reset();
    }
    spec.site = map_site(doc["site"], slope);
    spec.site_probe = value_or<std::string>(doc["site"], "probe", "");
    if (spec.site_probe.empty())
      for (const auto& p : spec.probes)
        if (p.kind == ProbeKind::Particle) {
          spec.site_probe = p.name;
          break;
        }
  }

  const json& output = section(doc, "output");
  if (output.contains("snapshot_times")) spec.output.snapshot_times = snapshot_times(output["snapshot_times"], spec);
  spec.output.probe_interval = value_or(output, "probe_interval", 0.0);
  spec.output.snapshot_fields = string_list(output, "snapshot_fields", {});
  return spec;
}

}  // namespace liqsph::api::detail
