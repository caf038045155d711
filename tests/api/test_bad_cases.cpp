// Table-driven corpus of invalid cases: each one must be refused with exactly the expected
// violation (JSON pointer + rule). The cases are JSON Patches (RFC 6902) of a valid base.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "api/case_parser.hpp"

namespace {

using liqsph::api::ValidationError;
using liqsph::api::Violation;
using nlohmann::json;

const char* kBase = R"({
  "name": "base", "spacing": 0.01,
  "domain": {"min": [0, 0], "max": [1, 1]},
  "materials": {"water": {"density": 1000, "sound_speed": 20}},
  "bodies": [
    {"name": "column", "kind": "fluid", "material": "water", "box": {"min": [0, 0], "max": [0.4, 0.4]}},
    {"name": "floor", "kind": "wall", "polyline": {"points": [[0, 0], [1, 0]]}}
  ],
  "physics": {"gravity": [0, -9.81]},
  "numerics": {"end_time": 1.0, "time_step": {"mode": "fixed", "dt": 1e-4}},
  "probes": [{"name": "p1", "type": "particle", "position": [0.2, 0.2]}],
  "output": {"snapshot_times": [0.5]}
})";

// Turns the base into a 3D case (every vector gets a z component).
const char* k3D = R"(
  {"op": "add", "path": "/dimension", "value": 3},
  {"op": "add", "path": "/domain/min/-", "value": 0}, {"op": "add", "path": "/domain/max/-", "value": 1},
  {"op": "add", "path": "/bodies/0/box/min/-", "value": 0}, {"op": "add", "path": "/bodies/0/box/max/-", "value": 0.4},
  {"op": "add", "path": "/physics/gravity/-", "value": 0}, {"op": "add", "path": "/probes/0/position/-", "value": 0.2})";

struct BadCase {
  const char* label;
  std::string patch;  // JSON Patch array applied to kBase, or raw text when `raw`
  const char* pointer;
  const char* rule;
  bool raw = false;
};

void PrintTo(const BadCase& c, std::ostream* os) { *os << c.label; }

std::vector<Violation> violations_of(const BadCase& c) {
  try {
    if (c.raw) {
      liqsph::api::parse_case(c.patch);
    } else {
      liqsph::api::parse_case(json::parse(kBase).patch(json::parse(c.patch)));
    }
  } catch (const ValidationError& e) {
    return e.violations();
  }
  return {};
}

std::string show(const std::vector<Violation>& vs) {
  std::string out;
  for (const auto& v : vs) out += "\n  '" + v.pointer + "' [" + v.rule + "] " + v.message;
  return out;
}

const std::vector<BadCase>& corpus() {
  static const std::vector<BadCase> cases = {
      {"malformed_json", R"({"name": "x", "spacing": 0.01,, })", "", "syntax", true},
      {"root_not_object", "[1, 2]", "", "type", true},
      {"wrong_type", R"([{"op": "replace", "path": "/spacing", "value": "fine"}])", "/spacing", "type"},
      {"negative_spacing", R"([{"op": "replace", "path": "/spacing", "value": -0.01}])", "/spacing", "minimum"},
      {"missing_name", R"([{"op": "remove", "path": "/name"}])", "", "required"},
      {"missing_nested", R"([{"op": "remove", "path": "/domain/max"}])", "/domain", "required"},
      {"unknown_top_key", R"([{"op": "add", "path": "/colour", "value": "red"}])", "/colour", "additionalProperties"},
      {"unknown_key_deep", R"([{"op": "add", "path": "/physics/walls", "value": {"lennard_jones": {"strength": 1, "sigma": 2}}}])",
       "/physics/walls/lennard_jones/sigma", "additionalProperties"},
      {"unknown_key_escaped", R"([{"op": "add", "path": "/materials/water/mu~1rho", "value": 1}])",
       "/materials/water/mu~1rho", "additionalProperties"},
      {"bad_enum_kernel", R"([{"op": "add", "path": "/numerics/kernel", "value": "spline"}])", "/numerics/kernel", "enum"},
      {"bad_dimension", R"([{"op": "add", "path": "/dimension", "value": 4}])", "/dimension", "enum"},
      {"smoothing_ratio_too_big", R"([{"op": "add", "path": "/numerics/smoothing_ratio", "value": 5}])",
       "/numerics/smoothing_ratio", "maximum"},
      {"xsph_epsilon", R"([{"op": "add", "path": "/physics/xsph", "value": {"epsilon": 1.5}}])", "/physics/xsph/epsilon", "maximum"},
      {"layers_zero", R"([{"op": "add", "path": "/bodies/1/layers", "value": 0}])", "/bodies/1/layers", "minimum"},
      {"layers_fraction", R"([{"op": "add", "path": "/bodies/1/layers", "value": 1.5}])", "/bodies/1/layers", "type"},
      {"empty_materials", R"([{"op": "replace", "path": "/materials", "value": {}}])", "/materials", "minProperties"},
      {"empty_bodies", R"([{"op": "replace", "path": "/bodies", "value": []}])", "/bodies", "minItems"},
      {"polyline_one_point", R"([{"op": "remove", "path": "/bodies/1/polyline/points/1"}])", "/bodies/1/polyline/points", "minItems"},
      {"body_without_shape", R"([{"op": "remove", "path": "/bodies/0/box"}])", "/bodies/0", "oneOf"},
      {"body_two_shapes", R"([{"op": "add", "path": "/bodies/0/circle", "value": {"center": [0.5, 0.5], "radius": 0.1}}])",
       "/bodies/0", "oneOf"},
      {"fluid_without_material", R"([{"op": "remove", "path": "/bodies/0/material"}])", "/bodies/0", "required"},
      {"gravity_and_slope", R"([{"op": "add", "path": "/physics/slope", "value": {"angle_deg": 2}}])", "/physics", "not"},
      {"slope_angle_and_gradient", R"([{"op": "remove", "path": "/physics/gravity"},
        {"op": "add", "path": "/physics/slope", "value": {"angle_deg": 2, "gradient_percent": 3}}])", "/physics/slope", "oneOf"},
      {"both_viscosities", R"([{"op": "add", "path": "/materials/water/dynamic_viscosity", "value": 0.001},
        {"op": "add", "path": "/materials/water/kinematic_viscosity", "value": 1e-6}])", "/materials/water", "not"},
      {"fixed_dt_missing", R"([{"op": "remove", "path": "/numerics/time_step/dt"}])", "/numerics/time_step", "required"},
      {"fixed_dt_zero", R"([{"op": "replace", "path": "/numerics/time_step/dt", "value": 0}])", "/numerics/time_step/dt", "minimum"},
      {"fixed_with_cfl", R"([{"op": "add", "path": "/numerics/time_step/cfl", "value": 0.3}])", "/numerics/time_step/cfl", "additionalProperties"},
      {"line_probe_with_position", R"([{"op": "add", "path": "/probes/-", "value":
        {"name": "l", "type": "line", "from": [0, 0], "to": [1, 1], "position": [0, 0]}}])", "/probes/1/position", "additionalProperties"},
      {"line_probe_without_to", R"([{"op": "add", "path": "/probes/-", "value": {"name": "l", "type": "line", "from": [0, 0]}}])",
       "/probes/1", "required"},
      {"probe_type_enum", R"([{"op": "replace", "path": "/probes/0/type", "value": "sensor"}])", "/probes/0/type", "enum"},
      {"empty_probe_name", R"([{"op": "replace", "path": "/probes/0/name", "value": ""}])", "/probes/0/name", "minLength"},
      // ---- semantic checks ----
      {"vector_length", R"([{"op": "add", "path": "/bodies/0/box/min/-", "value": 0}])", "/bodies/0/box/min", "dimension"},
      {"domain_inverted", R"([{"op": "replace", "path": "/domain/max/0", "value": -1}])", "/domain", "bounds"},
      {"box_inverted", R"([{"op": "replace", "path": "/bodies/0/box/max", "value": [0.4, 0]}])", "/bodies/0/box", "bounds"},
      {"polyline_in_3d", std::string("[") + k3D + "]", "/bodies/1/polyline", "dimension"},
      {"circle_in_3d", std::string("[") + k3D + R"(, {"op": "remove", "path": "/bodies/1/polyline"},
        {"op": "add", "path": "/bodies/1/circle", "value": {"center": [0.5, 0.5, 0.5], "radius": 0.1}}])",
       "/bodies/1/circle", "dimension"},
      {"unknown_material", R"([{"op": "replace", "path": "/bodies/0/material", "value": "sand"}])", "/bodies/0/material", "reference"},
      {"no_fluid_body", R"([{"op": "replace", "path": "/bodies/0/kind", "value": "wall"}])", "/bodies", "fluid_required"},
      {"body_outside_domain", R"([{"op": "replace", "path": "/bodies/0/box/max", "value": [1.5, 0.4]}])", "/bodies/0/box", "inside_domain"},
      {"wall_point_outside", R"([{"op": "replace", "path": "/bodies/1/polyline/points/1", "value": [1, -0.1]}])",
       "/bodies/1/polyline/points/1", "inside_domain"},
      {"probe_outside_domain", R"([{"op": "replace", "path": "/probes/0/position", "value": [2, 0.2]}])", "/probes/0/position", "inside_domain"},
      {"line_end_outside", R"([{"op": "add", "path": "/probes/-", "value": {"name": "l", "type": "line", "from": [0, 0], "to": [0.5, 3]}}])",
       "/probes/1/to", "inside_domain"},
      {"unknown_probe_field", R"([{"op": "add", "path": "/probes/0/fields", "value": ["velocity", "vorticity"]}])",
       "/probes/0/fields/1", "unknown_field"},
      {"unknown_snapshot_field", R"([{"op": "add", "path": "/output/snapshot_fields", "value": ["temperature"]}])",
       "/output/snapshot_fields/0", "unknown_field"},
      {"duplicate_probe_name", R"([{"op": "add", "path": "/probes/-", "value": {"name": "p1", "type": "surge_front"}}])",
       "/probes/1/name", "duplicate"},
      {"snapshot_grid_after_end", R"([{"op": "replace", "path": "/output/snapshot_times", "value": {"every": 0.1, "from": 2}}])",
       "/output/snapshot_times/from", "range"},
      {"snapshot_grid_too_fine", R"([{"op": "replace", "path": "/output/snapshot_times", "value": {"every": 1e-9}}])",
       "/output/snapshot_times/every", "range"},
      {"snapshot_negative", R"([{"op": "replace", "path": "/output/snapshot_times", "value": [-0.1]}])",
       "/output/snapshot_times/0", "range"},
      {"periodic_z_in_2d", R"([{"op": "add", "path": "/domain/periodic", "value": ["z"]}])", "/domain/periodic/0", "dimension"},
      {"box_thinner_than_spacing", R"([{"op": "replace", "path": "/bodies/0/box/max", "value": [0.4, 0.004]}])",
       "/bodies/0", "too_small"},
      {"circle_smaller_than_spacing", R"([{"op": "add", "path": "/bodies/-", "value":
        {"name": "pile", "kind": "wall", "circle": {"center": [0.7, 0.5], "radius": 0.004}}}])", "/bodies/2", "too_small"},
      {"particle_cap", R"([{"op": "add", "path": "/numerics/max_particles", "value": 100}])", "/numerics/max_particles", "particle_cap"},
      {"adaptive_dt_order", R"([{"op": "replace", "path": "/numerics/time_step", "value": {"mode": "adaptive", "dt_min": 0.1, "dt_max": 0.01}}])",
       "/numerics/time_step", "bounds"},
      {"lennard_jones_exponents", R"([{"op": "add", "path": "/physics/walls", "value": {"lennard_jones": {"strength": 1, "n1": 4, "n2": 6}}}])",
       "/physics/walls/lennard_jones", "bounds"},
  };
  return cases;
}

class BadCaseTest : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadCaseTest, ReportsExactlyTheExpectedViolation) {
  const BadCase& c = GetParam();
  const auto vs = violations_of(c);
  ASSERT_EQ(vs.size(), 1u) << c.label << show(vs);
  EXPECT_EQ(vs[0].pointer, c.pointer) << c.label << show(vs);
  EXPECT_EQ(vs[0].rule, c.rule) << c.label << show(vs);
  EXPECT_FALSE(vs[0].message.empty());
}

INSTANTIATE_TEST_SUITE_P(Corpus, BadCaseTest, ::testing::ValuesIn(corpus()),
                         [](const auto& info) { return std::string(info.param.label); });

// JSON parsers keep the last of a repeated member; the case parser names each repeat.
TEST(BadCases, AMemberGivenTwiceIsNamedAtItsPointer) {
  std::string text = kBase;
  text.insert(text.find("\"spacing\""), "\"spacing\": 0.02, ");
  text.insert(text.find("\"kind\": \"fluid\""), "\"kind\": \"wall\", ");
  ASSERT_EQ(json::parse(text)["spacing"], 0.01) << "nlohmann keeps the last";
  const auto vs = violations_of({"twice", text, "", "", true});
  ASSERT_EQ(vs.size(), 2u) << show(vs);
  EXPECT_EQ(vs[0].pointer, "/spacing");
  EXPECT_EQ(vs[1].pointer, "/bodies/0/kind");
  for (const auto& v : vs) {
    EXPECT_EQ(v.rule, "duplicate_key");
    EXPECT_NE(v.message.find("is given twice in this object"), std::string::npos) << v.message;
  }
}

TEST(BadCases, CorpusIsLarge) { EXPECT_GE(corpus().size(), 25u); }

TEST(BadCases, SyntaxErrorNamesLineAndColumn) {
  try {
    liqsph::api::parse_case(std::string("{\n  \"name\": \"x\",\n  oops\n}"));
    FAIL() << "accepted malformed JSON";
  } catch (const ValidationError& e) {
    ASSERT_EQ(e.violations().size(), 1u);
    EXPECT_NE(e.violations()[0].message.find("line 3"), std::string::npos) << e.violations()[0].message;
    EXPECT_NE(e.violations()[0].message.find("column"), std::string::npos);
  }
}

// A number no double can hold is a syntax error too, not an escaping library exception.
TEST(BadCases, OverflowingNumberIsASyntaxError) {
  try {
    liqsph::api::parse_case(std::string(R"({"name": "x", "spacing": 1e999})"));
    FAIL() << "accepted 1e999";
  } catch (const ValidationError& e) {
    ASSERT_EQ(e.violations().size(), 1u);
    EXPECT_EQ(e.violations()[0].rule, "syntax");
    EXPECT_NE(e.violations()[0].message.find("1e999"), std::string::npos) << e.violations()[0].message;
  }
}

TEST(BadCases, AllSchemaViolationsReported) {
  auto doc = json::parse(kBase);
  doc["spacing"] = -1;
  doc["numerics"]["kernel"] = "spline";
  doc["numerics"].erase("end_time");
  doc["bodies"][0]["box"]["extra"] = 1;
  doc["bodies"][1]["polyline"]["points"][1] = {"a", 0};
  doc["colour"] = "red";
  doc["shade"] = "dark";
  const auto vs = liqsph::api::schema_violations(doc);
  const std::vector<std::pair<std::string, std::string>> expected = {
      {"/spacing", "minimum"},
      {"/numerics/kernel", "enum"},
      {"/numerics", "required"},
      {"/bodies/0/box/extra", "additionalProperties"},
      {"/bodies/1/polyline/points/1/0", "type"},
      {"/colour", "additionalProperties"},
      {"/shade", "additionalProperties"},
  };
  EXPECT_EQ(vs.size(), expected.size()) << show(vs);
  for (const auto& [pointer, rule] : expected) {
    bool found = false;
    for (const auto& v : vs) found = found || (v.pointer == pointer && v.rule == rule);
    EXPECT_TRUE(found) << pointer << " [" << rule << "] missing from" << show(vs);
  }
}

TEST(BadCases, AllSemanticViolationsReported) {
  auto doc = json::parse(kBase);
  doc["bodies"][0]["material"] = "sand";
  doc["probes"][0]["position"] = {5, 5};
  doc["probes"].push_back({{"name", "p1"}, {"type", "line"}, {"from", {0, 0}}, {"to", {1, 1, 1}},
                           {"fields", {"velocity", "heat"}}});
  doc["output"]["snapshot_times"] = {0.5, 9.0, -1.0};
  try {
    liqsph::api::parse_case(doc);
    FAIL() << "accepted an invalid case";
  } catch (const ValidationError& e) {
    const std::vector<std::pair<std::string, std::string>> expected = {
        {"/bodies/0/material", "reference"},   {"/probes/0/position", "inside_domain"},
        {"/probes/1/name", "duplicate"},       {"/probes/1/to", "dimension"},
        {"/probes/1/fields/1", "unknown_field"}, {"/output/snapshot_times/2", "range"},
    };  // (9.0 s, beyond end_time, is not taken: a note, not a violation)
    const auto& vs = e.violations();
    EXPECT_EQ(vs.size(), expected.size()) << show(vs);
    for (const auto& [pointer, rule] : expected) {
      bool found = false;
      for (const auto& v : vs) found = found || (v.pointer == pointer && v.rule == rule);
      EXPECT_TRUE(found) << pointer << " [" << rule << "] missing from" << show(vs);
    }
    const std::string what = e.what();
    EXPECT_NE(what.find("6 problems"), std::string::npos) << what;
    EXPECT_NE(what.find("/probes/1/fields/1 [unknown_field]"), std::string::npos) << what;
  }
}

TEST(BadCases, MessagesAreReadable) {
  auto doc = json::parse(kBase);
  doc["spacing"] = -0.5;
  doc["numerics"]["max_particles"] = 10;
  auto vs = liqsph::api::schema_violations(doc);
  ASSERT_EQ(vs.size(), 1u);
  EXPECT_EQ(vs[0].message, "must be >= 1e-06 (got -0.5)");
  doc["spacing"] = 0.01;
  try {
    liqsph::api::parse_case(doc);
    FAIL();
  } catch (const ValidationError& e) {
    ASSERT_EQ(e.violations().size(), 1u);
    EXPECT_NE(e.violations()[0].message.find("about 1700 particles"), std::string::npos)
        << e.violations()[0].message;
  }
}

}  // namespace
