// The schema's "default" keywords against the core's defaults (issue 13 §3): every member
// the schema gives a default must, when left out of a case, come out of the parser as that
// value. A row per default below reads it back from the CaseSpec of a case where the member's
// block exists and the member itself is absent; a default in the schema with no row here
// fails the coverage test, so the two cannot drift apart unseen. Enums that name a registry
// are compared with it.
#include <functional>
#include <map>
#include <set>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "api/case_parser.hpp"
#include "core/boundary/wall_treatment_kind.hpp"
#include "core/rheology/rheology.hpp"

namespace {

using nlohmann::json;
using liqsph::CaseSpec;

json base_case() {
  return json::parse(R"({
    "name": "defaults", "dimension": 2, "spacing": 0.05,
    "domain": {"min": [-0.3, -0.3], "max": [1.3, 1.0]},
    "materials": {"water": {"density": 1000, "sound_speed": 20}},
    "bodies": [{"name": "w", "kind": "fluid", "material": "water", "box": {"min": [0, 0], "max": [1, 0.5]}},
               {"name": "floor", "kind": "wall", "box": {"min": [-0.2, -0.2], "max": [1.2, 0]}}],
    "physics": {"gravity": [0, -9.81]},
    "numerics": {"end_time": 1.0}
  })");
}

struct Row {
  json patch;                                    // merged into base_case(): the block, without the member
  std::function<json(const CaseSpec&)> read;  // the member's value in the parsed case
};

const json kBingham = {{"model", "bingham"}, {"plastic_viscosity", 1.0}, {"yield_stress", {{"constant", 10}}}};

json with(json j, const json& more) {
  j.update(more);
  return j;
}

// The schema's default pointers (properties path, "oneOf" kept as the walk sees it).
std::map<std::string, Row> rows() {
  auto mat = [](json m) { return json{{"materials", {{"water", m}}}}; };
  auto rheo = [&](json r) {
    json m = {{"density", 1000}, {"sound_speed", 20}, {"rheology", r}};
    return mat(m);
  };
  const json sine = {{"amplitude", {1, 0}}, {"frequency", 5}, {"duration", 1}};
  const json record = {{"samples", {{0, 0}, {1, 1}}}, {"units", {{"acceleration", "m/s2"}}}};
  const json lj = {{"strength", 1.0}};
  const json adaptive = {{"numerics", {{"time_step", {{"mode", "adaptive"}}}}}};
  const json residual = {{"method", "idriss_boulanger_2008"}, {"n1_60cs", 10}};
  std::map<std::string, Row> t;
  auto with_body = [](json wall) { return json{{"bodies", json::array({base_case()["bodies"][0], wall})}}; };
  auto add = [&](const char* p, json patch, std::function<json(const CaseSpec&)> read) {
    t[p] = Row{std::move(patch), std::move(read)};
  };
  // Rows without a reader: the residual-strength defaults are read through the ratio they
  // give (ResidualStrengthDefaultsAreTheNamedOnes), and a quantity belongs to studies
  // (schemas/study.schema.json), which a run never reads.
  add("/dimension", json::object(),
      [](const CaseSpec& s) { return json(s.dimension); });
  add("/physics/initial_pressure", json::object(),
      [](const CaseSpec& s) { return json(s.hydrostatic_start ? "hydrostatic" : "?"); });
  add("/physics/density", json::object(),
      [](const CaseSpec& s) { return json(s.density == liqsph::DensityMethod::Continuity ? "continuity" : "?"); });
  add("/physics/slope/g", {{"physics", {{"gravity", nullptr}, {"slope", {{"angle_deg", 90 - 1e-9}}}}}},
      [](const CaseSpec& s) { return json(std::round(1e6 * std::hypot(s.gravity[0], s.gravity[1])) / 1e6); });
  add("/physics/base_shaking/start", {{"physics", {{"base_shaking", {{"sinusoid", sine}}}}}},
      [](const CaseSpec& s) { return json(s.base_shaking->start); });
  add("/physics/base_shaking/sinusoid/phase_deg", {{"physics", {{"base_shaking", {{"sinusoid", sine}}}}}},
      [](const CaseSpec& s) { return json(s.base_shaking->sinusoid.phase); });
  add("/physics/base_shaking/record/scale", {{"physics", {{"base_shaking", {{"record", record}}}}}},
      [](const CaseSpec& s) { return json(s.base_shaking->record.acceleration[1][0]); });
  add("/physics/base_shaking/record/units/time", {{"physics", {{"base_shaking", {{"record", record}}}}}},
      [](const CaseSpec& s) { return json(s.base_shaking->record.time[1] == 1.0 ? "s" : "?"); });
  add("/physics/viscosity/form", {{"physics", {{"viscosity", json::object()}}}},
      [](const CaseSpec& s) { return json(s.viscosity.value_or(liqsph::ViscosityForm::Morris) == liqsph::ViscosityForm::Morris ? "morris" : "?"); });
  add("/physics/viscosity/eta_factor", json::object(),
      [](const CaseSpec& s) { return json(s.viscosity_eta_factor); });
  add("/physics/artificial_viscosity/oneOf/alpha", json::object(),
      [](const CaseSpec& s) { return json(s.artificial_viscosity->alpha); });
  add("/physics/artificial_viscosity/oneOf/beta", json::object(),
      [](const CaseSpec& s) { return json(s.artificial_viscosity->beta); });
  add("/physics/artificial_viscosity/oneOf/phi_factor", json::object(),
      [](const CaseSpec& s) { return json(s.artificial_viscosity->phi_factor); });
  add("/physics/xsph/epsilon", {{"physics", {{"xsph", json::object()}}}},
      [](const CaseSpec& s) { return json(s.xsph->epsilon); });
  add("/physics/xsph/form", {{"physics", {{"xsph", json::object()}}}},
      [](const CaseSpec& s) { return json(s.xsph->form == liqsph::XsphForm::Position ? "position" : "velocity"); });
  add("/physics/xsph/walls", {{"physics", {{"xsph", json::object()}}}},
      [](const CaseSpec& s) { return json(s.xsph->over_walls ? "include" : "exclude"); });
  add("/physics/density_diffusion/form", {{"physics", {{"density_diffusion", json::object()}}}},
      [](const CaseSpec& s) { return json(s.density_diffusion->form == liqsph::DensityDiffusionForm::Fourtakas ? "fourtakas" : "molteni"); });
  add("/physics/density_diffusion/delta", {{"physics", {{"density_diffusion", json::object()}}}},
      [](const CaseSpec& s) { return json(s.density_diffusion->delta); });
  add("/physics/shifting/coefficient", {{"physics", {{"shifting", json::object()}}}},
      [](const CaseSpec& s) { return json(s.shifting->coefficient); });
  add("/physics/shifting/tensile_r", {{"physics", {{"shifting", json::object()}}}},
      [](const CaseSpec& s) { return json(s.shifting->tensile_r); });
  add("/physics/shifting/tensile_n", {{"physics", {{"shifting", json::object()}}}},
      [](const CaseSpec& s) { return json(s.shifting->tensile_n); });
  add("/physics/shifting/surface_threshold", {{"physics", {{"shifting", json::object()}}}},
      [](const CaseSpec& s) { return json(s.shifting->surface_threshold); });
  add("/physics/shifting/speed", {{"physics", {{"shifting", json::object()}}}},
      [](const CaseSpec& s) { return json(s.shifting->max_speed ? "max" : "particle"); });
  add("/physics/shifting/max_shift", {{"physics", {{"shifting", json::object()}}}},
      [](const CaseSpec& s) { return json(s.shifting->max_shift); });
  add("/physics/walls/sph_interaction", json::object(),
      [](const CaseSpec& s) { return json(s.walls.sph_interaction); });
  add("/physics/walls/treatment", json::object(),
      [](const CaseSpec& s) { return json(liqsph::wall_treatment_info(s.walls.treatment).name); });
  add("/physics/walls/pressure", json::object(),
      [](const CaseSpec& s) { return json(s.walls.carries_pressure() ? "extrapolated" : "zero"); });
  add("/physics/walls/no_slip", json::object(),
      [](const CaseSpec& s) { return json(s.walls.no_slip == liqsph::NoSlip::ZeroVelocity ? "zero_velocity" : "morris_extrapolation"); });
  add("/physics/walls/beta_max", json::object(),
      [](const CaseSpec& s) { return json(s.walls.morris_beta_max); });
  add("/physics/walls/lennard_jones/cutoff", {{"physics", {{"walls", {{"lennard_jones", lj}}}}}},
      [](const CaseSpec& s) { return json(s.walls.lennard_jones->cutoff); });
  add("/physics/walls/lennard_jones/n1", {{"physics", {{"walls", {{"lennard_jones", lj}}}}}},
      [](const CaseSpec& s) { return json(s.walls.lennard_jones->n1); });
  add("/physics/walls/lennard_jones/n2", {{"physics", {{"walls", {{"lennard_jones", lj}}}}}},
      [](const CaseSpec& s) { return json(s.walls.lennard_jones->n2); });
  add("/numerics/max_steps", json::object(),
      [](const CaseSpec& s) { return json(s.max_steps); });
  add("/numerics/threads", json::object(),
      [](const CaseSpec& s) { return json(s.threads); });
  add("/numerics/max_particles", json::object(),
      [](const CaseSpec& s) { return json(s.max_particles); });
  add("/numerics/pair_loop", json::object(),
      [](const CaseSpec& s) { return json(s.cluster_pair_loop ? "auto" : "scalar"); });
  add("/numerics/pair_list_skin", json::object(), [](const CaseSpec& s) { return json(s.pair_list_skin); });
  add("/numerics/initial_settling/oneOf/duration", {{"numerics", {{"initial_settling", json::object()}}}},
      [](const CaseSpec& s) { return json(s.initial_settling->duration); });
  add("/numerics/initial_settling/oneOf/damping_time", {{"numerics", {{"initial_settling", json::object()}}}},
      [](const CaseSpec& s) { return json(s.initial_settling->damping_time); });
  add("/numerics/viscosity_solver/tolerance", {{"numerics", {{"viscosity_solver", {{"method", "implicit"}}}}}},
      [](const CaseSpec& s) { return json(s.viscosity_solver->tolerance); });
  add("/numerics/viscosity_solver/max_iterations", {{"numerics", {{"viscosity_solver", {{"method", "implicit"}}}}}},
      [](const CaseSpec& s) { return json(s.viscosity_solver->max_iterations); });
  add("/stability/max_density_deviation", json::object(),
      [](const CaseSpec& s) { return json(s.limits.max_density_deviation); });
  add("/stability/max_speed", json::object(),
      [](const CaseSpec& s) { return json(s.limits.max_speed); });
  add("/stability/stop_on_wall_crossing", json::object(),
      [](const CaseSpec& s) { return json(s.limits.stop_on_wall_crossing); });
  add("/stability/max_viscous_dt_ratio", json::object(),
      [](const CaseSpec& s) { return json(s.limits.max_viscous_dt_ratio); });
  add("/output/probe_interval", json::object(),
      [](const CaseSpec& s) { return json(s.output.probe_interval); });
  add("/output/snapshot_times/oneOf/from", {{"output", {{"snapshot_times", {{"every", 0.25}}}}}},
      [](const CaseSpec& s) { return json(s.output.snapshot_times.front()); });
  add("/water_table/density", {{"water_table", {{"level", 0.5}}}},
      [](const CaseSpec& s) { return json(s.water_table->density); });
  add("/definitions/material/gamma", json::object(),
      [](const CaseSpec& s) { return json(s.materials[0].gamma); });
  add("/definitions/material/dynamic_viscosity", json::object(),
      [](const CaseSpec& s) { return json(s.materials[0].dynamic_viscosity); });
  add("/definitions/rheology/yield_stress/oneOf/constant", rheo({{"model", "bingham"}, {"plastic_viscosity", 1.0}, {"yield_stress", {{"ratio", 0.1}}}}),
      [](const CaseSpec& s) { return json(s.materials[0].rheology->yield_stress.constant); });
  add("/definitions/rheology/yield_stress/oneOf/ratio", rheo(kBingham),
      [](const CaseSpec& s) { return json(s.materials[0].rheology->yield_stress.ratio); });
  add("/definitions/rheology/yield_stress/oneOf/pressure", rheo(kBingham),
      [](const CaseSpec& s) { return json(s.materials[0].rheology->yield_stress.effective ? "effective" : "total"); });
  add("/definitions/rheology/yield_stress/oneOf/residual_strength/void_redistribution", json::object(),
      nullptr);
  add("/definitions/rheology/yield_stress/oneOf/residual_strength/friction_angle_deg", json::object(),
      nullptr);
  add("/definitions/rheology/regularisation/kind", rheo(kBingham),
      [](const CaseSpec& s) { return json(s.materials[0].rheology->regularisation == liqsph::Regularisation::Bilinear ? "bilinear" : "?"); });
  add("/definitions/rheology/recovery/critical_strain", rheo(with(kBingham, {{"recovery", {{"A", 1}, {"B", 1}, {"C", 0}}}})),
      [](const CaseSpec& s) { return json(s.materials[0].rheology->recovery->critical_strain); });
  add("/definitions/rheology/recovery/law", rheo(with(kBingham, {{"recovery", {{"A", 1}, {"B", 1}, {"C", 0}}}})),
      [](const CaseSpec& s) { return json(s.materials[0].rheology->recovery->continuous ? "continuous" : "thesis"); });
  add("/definitions/body/layers", json::object(),
      [](const CaseSpec& s) { return json(s.bodies[1].layers); });
  add("/definitions/body/circle/filled", with_body({{"name", "pile"}, {"kind", "wall"}, {"circle", {{"center", {0.5, 0.8}}, {"radius", 0.1}}}}),
      [](const CaseSpec& s) { return json(std::get<liqsph::CircleShape>(s.bodies[1].shape).filled); });
  add("/definitions/body/polyline/closed", with_body({{"name", "tank"}, {"kind", "wall"}, {"polyline", {{"points", json::array({{0, 0.8}, {0, 0}, {1, 0}})}}}}),
      [](const CaseSpec& s) { return json(std::get<liqsph::PolylineShape>(s.bodies[1].shape).closed); });
  add("/definitions/time_step/cfl", adaptive,
      [](const CaseSpec& s) { return json(s.time_step.cfl); });
  add("/definitions/time_step/force", adaptive,
      [](const CaseSpec& s) { return json(s.time_step.force); });
  add("/definitions/time_step/viscous", adaptive,
      [](const CaseSpec& s) { return json(s.time_step.viscous); });
  add("/definitions/time_step/dt_max", adaptive,
      [](const CaseSpec& s) { return json(s.time_step.dt_max); });
  add("/definitions/time_step/dt_min", adaptive,
      [](const CaseSpec& s) { return json(s.time_step.dt_min); });
  add("/definitions/probe/samples", {{"probes", {{{"name", "l"}, {"type", "line"}, {"from", {0.1, 0.1}}, {"to", {0.9, 0.1}}}}}},
      [](const CaseSpec& s) { return json(static_cast<int>(s.probes[0].parameters["samples"])); });
  add("/definitions/probe/wall_x", {{"probes", {{{"name", "c"}, {"type", "column_height"}}}}},
      [](const CaseSpec& s) { return json(s.probes[0].parameters["wall_x"]); });
  add("/definitions/probe/strip_width", {{"probes", {{{"name", "c"}, {"type", "column_height"}}}}},
      [](const CaseSpec& s) { return json(s.probes[0].parameters["strip_width"]); });
  add("/definitions/quantity/reduction", json::object(),
      nullptr);
  return t;
}

void collect(const json& node, const std::string& path, std::map<std::string, json>& out) {
  if (node.is_object()) {
    if (node.contains("properties"))
      for (const auto& [k, v] : node["properties"].items())
        if (v.is_object() && v.contains("default")) out[path + "/" + k] = v["default"];
    for (const auto& [k, v] : node.items()) collect(v, k == "properties" ? path : path + "/" + k, out);
  } else if (node.is_array()) {
    for (const auto& v : node) collect(v, path, out);
  }
}

std::map<std::string, json> schema_defaults() {
  std::map<std::string, json> out;
  collect(json::parse(liqsph::api::case_schema_text()), "", out);
  return out;
}

TEST(SchemaDefaults, EveryDefaultHasItsCoreCounterpart) {
  const auto defaults = schema_defaults();
  const auto table = rows();
  EXPECT_GT(defaults.size(), 60u);
  for (const auto& [pointer, value] : defaults) EXPECT_TRUE(table.count(pointer)) << pointer << " has no row here";
  for (const auto& [pointer, row] : table) EXPECT_TRUE(defaults.count(pointer)) << pointer << " is not a schema default";
}

TEST(SchemaDefaults, TheParserGivesTheSchemasDefaults) {
  const auto defaults = schema_defaults();
  for (const auto& [pointer, row] : rows()) {
    if (!row.read || !defaults.count(pointer)) continue;
    json doc = base_case();
    doc.merge_patch(row.patch);
    CaseSpec spec;
    try {
      spec = liqsph::api::parse_case(doc.dump());
    } catch (const std::exception& e) {
      ADD_FAILURE() << pointer << ": the fixture does not parse: " << e.what();
      continue;
    }
    const json got = row.read(spec), want = defaults.at(pointer);
    if (want.is_number() && got.is_number())
      EXPECT_DOUBLE_EQ(got.get<double>(), want.get<double>()) << pointer;
    else
      EXPECT_EQ(got, want) << pointer;
  }
}

// The residual-strength defaults read through the ratio they produce: void redistribution
// 'significant' and phi' = 30 degrees give the same ratio as the case that names them.
TEST(SchemaDefaults, ResidualStrengthDefaultsAreTheNamedOnes) {
  auto ratio = [](json rs) {
    json doc = base_case();
    doc["water_table"] = {{"level", 0.5}};
    doc["materials"]["water"]["rheology"] = {{"model", "bingham"}, {"plastic_viscosity", 1.0},
                                             {"yield_stress", {{"residual_strength", rs}}}};
    return liqsph::api::parse_case(doc.dump()).materials[0].rheology->yield_stress.ratio;
  };
  const auto d = schema_defaults();
  const std::string p = "/definitions/rheology/yield_stress/oneOf/residual_strength/";
  const json base = {{"method", "idriss_boulanger_2008"}, {"n1_60cs", 10}};
  EXPECT_EQ(ratio(base), ratio(with(base, {{"void_redistribution", d.at(p + "void_redistribution")},
                                             {"friction_angle_deg", d.at(p + "friction_angle_deg")}})));
}

TEST(SchemaDefaults, EnumsNameTheRegistries) {
  const json schema = json::parse(liqsph::api::case_schema_text());
  const json& models = schema["definitions"]["rheology"]["properties"]["model"]["enum"];
  std::set<std::string> in_schema(models.begin(), models.end());
  const auto names = liqsph::rheology::model_names();
  EXPECT_EQ(in_schema, std::set<std::string>(names.begin(), names.end()));
}

}  // namespace
