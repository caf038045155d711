#include "api/status_json.hpp"

#include <type_traits>

#include "core/run_summary_fields.hpp"

#include "api/site_mapping.hpp"

#include <algorithm>
#include <cmath>

namespace liqsph::api {

using nlohmann::json;

namespace {
// JSON has no NaN/Inf; a monitor that saw one reports null rather than breaking the document.
json num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
}  // namespace

int progress_percent(const Progress& p) {
  if (!(p.end_time > 0)) return 0;
  return std::clamp(static_cast<int>(std::floor(100.0 * p.time / p.end_time)), 0, 100);
}

json progress_json(const Progress& p) {
  const auto& m = p.monitors;
  return {{"time", num(p.time)},
          {"end_time", num(p.end_time)},
          {"dt", num(p.dt)},
          {"step", p.step},
          {"elapsed_s", num(p.elapsed_s)},
          {"eta_s", num(p.eta_s)},
          {"particle_steps_per_second", num(p.particle_steps_per_second)},
          {"progress", progress_percent(p)},
          {"monitors",
           {{"max_density_deviation", num(m.max_density_deviation)},
            {"max_speed", num(m.max_speed)},
            {"max_acceleration", num(m.max_acceleration)},
            {"max_sound_speed", num(m.max_sound_speed)},
            {"max_kinematic_viscosity", num(m.max_kinematic_viscosity)},
            {"non_finite", m.non_finite},
            {"left_domain", m.left_domain},
            {"wall_crossings", m.wall_crossings},
            {"viscous_dt_ratio", num(m.viscous_dt_ratio)}}}};
}

// Steps per limit and the one that set most (core/sim/time_step_report.hpp).
nlohmann::json time_step_json(const TimeStepReport& r) {
  nlohmann::json steps = nlohmann::json::object();
  for (std::size_t k = 0; k < kStepLimits; ++k) steps[step_limit_name(static_cast<StepLimit>(k))] = r.steps[k];
  return {{"limited_by", step_limit_name(r.dominant())}, {"steps", steps}};
}

json summary_json(const RunSummary& s) {
  json modules = json::array();
  for (const auto& m : s.modules) modules.push_back({{"name", m.name}, {"seconds", num(m.seconds)}, {"calls", m.calls}});
  // every scalar field by name (core/run_summary_fields.hpp), numbers through num()
  auto member = [](json& into) {
    return [&into](const char* name, const auto& value, const char*) {
      using T = std::decay_t<decltype(value)>;
      if constexpr (std::is_floating_point_v<T>) into[name] = num(value);
      else into[name] = value;
    };
  };
  json out = json::object();
  for_each_summary_field(s, member(out));
  json viscosity = {{"unit", "Pa s"}};
  for_each_viscosity_field(s.viscosity, member(viscosity));
  out["viscosity"] = viscosity;
  out["time_step"] = time_step_json(s.time_steps);
  out["modules"] = modules;
  // a case with a site block: the empirical estimates beside the SPH displacement (issue 12 §4)
  if (s.lateral_spread) {
    const auto& r = *s.lateral_spread;
    out["lateral_spread_estimates"] =
        estimates_json(r.estimates, r.has_sph ? std::optional<double>(r.sph_displacement) : std::nullopt, r.probe);
  }
  return out;
}

json header_json(const RunHeader& h) {
  json probes = json::array();
  for (const auto& p : h.probes) {
    json q = json::array();
    for (const auto& x : p.quantities) q.push_back({{"name", x.name}, {"unit", x.unit}, {"width", x.width}});
    json entry{{"name", p.name}, {"kind", p.kind}, {"quantities", q}};
    // where a line probe samples (its depth profile's heights), or a particle probe's start
    if (!p.coordinates.empty()) {
      json pts = json::array();
      for (std::size_t i = 0; i + 2 < p.coordinates.size(); i += 3)
        pts.push_back({num(p.coordinates[i]), num(p.coordinates[i + 1]), num(p.coordinates[i + 2])});
      entry["coordinates"] = pts;
    }
    probes.push_back(entry);
  }
  return {{"case_name", h.case_name},
          {"dimension", h.dimension},
          {"fluid_particles", h.fluid_particles},
          {"wall_particles", h.wall_particles},
          {"spacing", h.spacing},
          {"smoothing_length", h.smoothing_length},
          {"modules", h.modules},
          {"probes", probes}};
}

json probe_samples_json(const RunHeader& h, const std::vector<ProbeSample>& samples) {
  json out = json::array();
  for (const auto& s : samples) {
    if (s.probe >= h.probes.size()) continue;
    const auto& layout = h.probes[s.probe];
    json values = json::object();
    std::size_t at = 0;
    for (const auto& q : layout.quantities) {
      if (at + static_cast<std::size_t>(q.width) > s.values.size()) break;
      if (q.width == 1) {
        values[q.name] = num(s.values[at]);
      } else {
        json arr = json::array();
        for (int k = 0; k < q.width; ++k) arr.push_back(num(s.values[at + k]));
        values[q.name] = arr;
      }
      at += static_cast<std::size_t>(q.width);
    }
    out.push_back({{"probe", layout.name}, {"time", num(s.time)}, {"values", values}});
  }
  return {{"samples", out}};
}

json snapshot_json(const SnapshotView& snap, std::size_t index) {
  json fields = json::array();
  for (const auto& f : snap.fields)
    fields.push_back({{"name", f.name}, {"unit", f.unit}, {"components", f.components}});
  return {{"index", index}, {"time", num(snap.time)}, {"step", snap.step}, {"fields", fields}};
}

json violations_json(const std::vector<Violation>& violations) {
  json out = json::array();
  for (const auto& v : violations) out.push_back({{"pointer", v.pointer}, {"rule", v.rule}, {"message", v.message}});
  return out;
}

std::string dump(const json& j, int indent) {
  return j.dump(indent, ' ', false, json::error_handler_t::replace);
}

}  // namespace liqsph::api
