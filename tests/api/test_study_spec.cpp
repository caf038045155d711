// Reading a study (api/study_spec.hpp, issue 10 §1): axes expand into member cases, each
// validated like any case; the refine ladder keeps the geometry; bad studies are refused with
// the pointer of each violation and, for a bad member, its axis values.
#include <gtest/gtest.h>

#include "tests/api/shipped_case.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "api/study_spec.hpp"
#include "api/study_table.hpp"
#include "api/validation_error.hpp"

namespace liqsph::api {
namespace {

using nlohmann::json;

using testing::shipped;

json tank() {
  return json::parse(R"({
    "name": "tank", "dimension": 2, "spacing": 0.05,
    "domain": {"min": [-0.3, -0.3], "max": [1.3, 1.0]},
    "materials": {"water": {"density": 1000, "sound_speed": 20}},
    "bodies": [
      {"name": "water", "kind": "fluid", "material": "water", "box": {"min": [0, 0], "max": [1.0, 0.5]}},
      {"name": "tank", "kind": "wall", "polyline": {"points": [[0, 0.8], [0, 0], [1.0, 0], [1.0, 0.8]]}, "layers": 3}
    ],
    "physics": {"gravity": [0, -9.81]},
    "numerics": {"end_time": 0.1, "time_step": {"mode": "fixed", "dt": 1e-4}},
    "probes": [{"name": "floor", "type": "particle", "position": [0.5, 0.025], "fields": ["pressure", "velocity"]}]
  })");
}

std::vector<Violation> violations_of(const json& study) {
  try {
    parse_study(study, shipped);
  } catch (const ValidationError& e) {
    return e.violations();
  }
  return {};
}

TEST(StudySpec, AGridExpandsEveryCombinationInOrder) {
  json s{{"base", tank()},
         {"axes", json::array({json{{"pointer", "/materials/water/sound_speed"}, {"values", {10, 20, 30}}},
                               json{{"name", "dt"}, {"pointer", "/numerics/time_step/dt"}, {"values", {1e-4, 5e-5}}}})}};
  const Study st = parse_study(s, shipped);
  ASSERT_EQ(st.members.size(), 6u);
  EXPECT_EQ(st.name, "tank-study");
  // the last axis varies fastest
  EXPECT_EQ(st.members[1].axis_values["/materials/water/sound_speed"], 10);
  EXPECT_EQ(st.members[1].axis_values["dt"], 5e-5);
  EXPECT_DOUBLE_EQ(st.members[1].spec.materials[0].sound_speed, 10.0);
  EXPECT_DOUBLE_EQ(st.members[1].spec.time_step.fixed_dt, 5e-5);
  EXPECT_DOUBLE_EQ(st.members[4].spec.materials[0].sound_speed, 30.0);
  EXPECT_DOUBLE_EQ(st.members[4].spec.time_step.fixed_dt, 1e-4);
  // default quantities: each probe, its final value
  ASSERT_EQ(st.quantities.size(), 1u);
  EXPECT_EQ(st.quantities[0].probe, "floor");
  // cheapest first: the halved dt costs twice the steps
  const auto order = st.run_order();
  EXPECT_LT(st.members[order[0]].estimated_particle_steps, st.members[order[5]].estimated_particle_steps);
  EXPECT_DOUBLE_EQ(st.members[order[0]].spec.time_step.fixed_dt, 1e-4);
}

TEST(StudySpec, ZipPairsTheValuesAndNeedsEqualLengths) {
  json s{{"base", tank()},
         {"combine", "zip"},
         {"axes", json::array({json{{"pointer", "/materials/water/sound_speed"}, {"values", {10, 20}}},
                               json{{"pointer", "/numerics/time_step/dt"}, {"values", {2e-4, 1e-4}}}})}};
  const Study st = parse_study(s, shipped);
  ASSERT_EQ(st.members.size(), 2u);
  EXPECT_DOUBLE_EQ(st.members[1].spec.materials[0].sound_speed, 20.0);
  EXPECT_DOUBLE_EQ(st.members[1].spec.time_step.fixed_dt, 1e-4);
  s["axes"][1]["values"] = {2e-4, 1e-4, 5e-5};
  const auto v = violations_of(s);
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].pointer, "/axes/1");
  EXPECT_EQ(v[0].rule, "zip");
}

// cases/poiseuille.json has 40 particles across a 1 mm channel, box plates 4 rows deep and a
// periodic length of 20 spacings.
TEST(StudySpec, TheRefineLadderKeepsTheGeometryAndScalesAViscousDtAsDxSquared) {
  json s{{"base", "poiseuille"}, {"axes", json::array({json{{"refine", {{"levels", 4}, {"ratio", 1.2599}, {"base_level", "finest"}}}}})}};
  const Study st = parse_study(s, shipped);
  ASSERT_EQ(st.members.size(), 4u);
  const int across[] = {20, 26, 32, 40};  // snapped: the periodic 0.5 mm stays whole (10, 13, 16, 20)
  for (int k = 0; k < 4; ++k) {
    const CaseSpec& c = st.members[k].spec;
    const double s_k = 1e-3 / across[k];
    EXPECT_NEAR(c.spacing, s_k, 1e-15) << k;
    EXPECT_NEAR(st.members[k].axis_values["spacing"].get<double>(), s_k, 1e-15);
    EXPECT_NEAR(c.time_step.fixed_dt, 1e-4 * std::pow(s_k / 2.5e-5, 2), 1e-15) << k;
    for (const BodySpec& b : c.bodies) {
      const auto& box = std::get<BoxShape>(b.shape);
      if (b.kind == BodyKind::Fluid) {
        EXPECT_DOUBLE_EQ(box.max[1], 1e-3);
        EXPECT_DOUBLE_EQ(box.min[1], 0.0);
      } else if (box.max[1] <= 0) {
        EXPECT_NEAR(box.min[1], -4 * s_k, 1e-15);  // 4 rows, the face on the fluid fixed
        EXPECT_DOUBLE_EQ(box.max[1], 0.0);
      } else {
        EXPECT_DOUBLE_EQ(box.min[1], 1e-3);
        EXPECT_NEAR(box.max[1], 1e-3 + 4 * s_k, 1e-15);
      }
    }
    EXPECT_LE(c.domain_min[1], -4 * s_k);  // the domain holds the thicker coarse plates
    EXPECT_GE(c.domain_max[1], 1e-3 + 4 * s_k);
    EXPECT_DOUBLE_EQ(c.probes[0].position[1], 5e-4);  // probes stay put
  }
  EXPECT_TRUE(st.members[3].notes.empty());
}

TEST(StudySpec, AnAcousticDtScalesLinearly) {
  json base = tank();  // inviscid: the fixed dt is acoustic
  json s{{"base", base}, {"axes", json::array({json{{"refine", {{"levels", 3}, {"ratio", 2}}}}})}};
  const Study st = parse_study(s, shipped);
  ASSERT_EQ(st.members.size(), 3u);
  EXPECT_DOUBLE_EQ(st.members[0].spec.spacing, 0.05);  // base_level coarsest: the base first
  EXPECT_DOUBLE_EQ(st.members[2].spec.spacing, 0.0125);
  EXPECT_DOUBLE_EQ(st.members[2].spec.time_step.fixed_dt, 2.5e-5);
  EXPECT_EQ(st.members[2].spec.bodies[1].layers, 3);  // polyline walls keep their layers
}

TEST(StudySpec, ABadMemberIsNamedByItsAxisValuesAndThePointerOfItsViolation) {
  json s{{"base", tank()},
         {"axes", json::array({json{{"name", "dt"}, {"pointer", "/numerics/time_step/dt"}, {"values", {1e-4, -1}}}})}};
  const auto v = violations_of(s);
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].pointer, "/base/numerics/time_step/dt");
  EXPECT_NE(v[0].message.find("member 1 (dt = -1)"), std::string::npos) << v[0].message;
}

TEST(StudySpec, RefusesWhatCannotBeRun) {
  // an axis that is not a pointer (schema), an unknown probe, an unknown shipped case
  json s{{"base", tank()}, {"axes", json::array({json{{"pointer", "numerics"}, {"values", {1}}}})}};
  auto v = violations_of(s);
  ASSERT_FALSE(v.empty());
  EXPECT_EQ(v[0].pointer, "/axes/0/pointer");
  s = json{{"base", tank()},
           {"axes", json::array({json{{"pointer", "/numerics/end_time"}, {"values", {0.1}}}})},
           {"quantities", json::array({json{{"name", "p"}, {"probe", "nope"}}})}};
  v = violations_of(s);
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].pointer, "/quantities/0/probe");
  s = json{{"base", "no-such-case"}, {"axes", json::array({json{{"pointer", "/numerics/end_time"}, {"values", {0.1}}}})}};
  v = violations_of(s);
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].pointer, "/base");
  // a million members
  json axis{{"pointer", "/numerics/end_time"}, {"values", json::array()}};
  for (int i = 1; i <= 64; ++i) axis["values"].push_back(0.01 * i);
  s = json{{"base", tank()}, {"axes", json::array({axis, axis, axis, axis})}};
  v = violations_of(s);
  ASSERT_FALSE(v.empty());
  EXPECT_EQ(v.back().pointer, "/axes");
  EXPECT_EQ(v.back().rule, "limit");
}

TEST(StudySpec, WhatOnlyARunWouldShowIsRefusedBeforeIt) {
  // a pointer past the end of an array: one clear problem, not an array padded with nulls
  json s{{"base", tank()}, {"axes", json::array({json{{"pointer", "/bodies/7/box/min"}, {"values", {json::array({0, 0})}}}})}};
  auto v = violations_of(s);
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].pointer, "/axes/0/pointer");
  EXPECT_NE(v[0].message.find("which has 2 items"), std::string::npos) << v[0].message;
  // a value at a time after the end, a field the probe does not record, a reference the case cannot have
  s = json{{"base", tank()},
           {"axes", json::array({json{{"pointer", "/numerics/end_time"}, {"values", {0.1}}}})},
           {"quantities", json::array({json{{"name", "late"}, {"probe", "floor"}, {"reduction", "at_time"}, {"time", 99}},
                                       json{{"name", "d"}, {"probe", "floor"}, {"field", "density"}},
                                       json{{"name", "mm"}, {"reference", "martin_moyce"}},
                                       json{{"name", "pz"}, {"reference", "poiseuille"}}})}};
  v = violations_of(s);
  ASSERT_EQ(v.size(), 4u);
  EXPECT_EQ(v[0].pointer, "/quantities/0/time");
  EXPECT_EQ(v[1].pointer, "/quantities/1/field");
  EXPECT_EQ(v[2].pointer, "/quantities/2/reference");
  EXPECT_EQ(v[3].pointer, "/quantities/3/reference");
  // a component past the recorded quantity's width (pressure has 1, velocity 2 in 2D);
  // the last component of each, and a norm, are fine
  s = json{{"base", tank()},
           {"axes", json::array({json{{"pointer", "/numerics/end_time"}, {"values", {0.1}}}})},
           {"quantities", json::array({json{{"name", "p1"}, {"probe", "floor"}, {"component", 1}},
                                       json{{"name", "v5"}, {"probe", "floor"}, {"field", "velocity"}, {"component", 5}},
                                       json{{"name", "p0"}, {"probe", "floor"}, {"component", 0}},
                                       json{{"name", "v1"}, {"probe", "floor"}, {"field", "velocity"}, {"component", 1}},
                                       json{{"name", "vn"}, {"probe", "floor"}, {"field", "velocity"}, {"component", "norm"}}})}};
  v = violations_of(s);
  ASSERT_EQ(v.size(), 2u);
  EXPECT_EQ(v[0].pointer, "/quantities/0/component");
  EXPECT_NE(v[0].message.find("component 1 is beyond the 1 of probe 'floor'"), std::string::npos) << v[0].message;
  EXPECT_EQ(v[1].pointer, "/quantities/1/component");
  EXPECT_NE(v[1].message.find("component 5 is beyond the 2 of probe 'floor' 'velocity' (0 to 1)"), std::string::npos)
      << v[1].message;
  // a ratio so close to 1 that two levels snap to one spacing
  s = json{{"base", tank()}, {"axes", json::array({json{{"refine", {{"levels", 3}, {"ratio", 1.0001}}}}})}};
  v = violations_of(s);
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].pointer, "/axes/0/refine");
}

// A Lennard-Jones cut-off given in metres is one spacing by convention: it scales.
TEST(StudySpec, TheRefineLadderScalesALennardJonesCutOff) {
  json s{{"base", "dam-break"}, {"axes", json::array({json{{"refine", {{"levels", 2}, {"ratio", 2}, {"base_level", "finest"}}}}})}};
  const Study st = parse_study(s, shipped);
  EXPECT_DOUBLE_EQ(st.members[0].spec.walls.lennard_jones->cutoff, 0.01);
  EXPECT_DOUBLE_EQ(st.members[1].spec.walls.lennard_jones->cutoff, 0.005);
}

TEST(StudySpec, AReferenceQuantityGetsASnapshotAtTheEnd) {
  json s{{"base", tank()},
         {"axes", json::array({json{{"pointer", "/numerics/end_time"}, {"values", {0.05, 0.1}}}})},
         {"quantities", json::array({json{{"name", "p_err"}, {"reference", "hydrostatic"}}})}};
  const Study st = parse_study(s, shipped);
  for (const auto& m : st.members) {
    ASSERT_FALSE(m.spec.output.snapshot_times.empty());
    EXPECT_DOUBLE_EQ(m.spec.output.snapshot_times.back(), m.spec.end_time);
  }
}

// A study that names no quantities takes the base case's defaults (schemas/case.schema.json,
// "quantities"), checked as its own: a bad one is named under /base/quantities.
TEST(StudySpec, TheBaseCasesDefaultQuantitiesServeAStudyThatNamesNone) {
  json base = tank();
  base["quantities"] = json::array({{{"name", "peak_floor_pressure"}, {"probe", "floor"}, {"field", "pressure"},
                                     {"reduction", "max"}}});
  const Study st = parse_study(json{{"base", base}, {"axes", json::array({{{"pointer", "/spacing"}, {"values", {0.05}}}})}},
                               shipped);
  ASSERT_EQ(st.quantities.size(), 1u);
  EXPECT_EQ(st.quantities[0].name, "peak_floor_pressure");
  EXPECT_EQ(st.quantities[0].reduction, studies::Reduction::Max);
  // the study's own list wins
  const Study own = parse_study(json{{"base", base},
                                     {"axes", json::array({{{"pointer", "/spacing"}, {"values", {0.05}}}})},
                                     {"quantities", json::array({{{"name", "v"}, {"probe", "floor"}, {"field", "velocity"}}})}},
                                shipped);
  ASSERT_EQ(own.quantities.size(), 1u);
  EXPECT_EQ(own.quantities[0].name, "v");
  base["quantities"][0]["probe"] = "nowhere";
  auto v = violations_of(json{{"base", base}, {"axes", json::array({{{"pointer", "/spacing"}, {"values", {0.05}}}})}});
  ASSERT_FALSE(v.empty());
  EXPECT_EQ(v[0].pointer, "/base/quantities/0/probe");
  base["quantities"][0] = {{"name", "x"}, {"probe", "floor"}, {"reduction", "sometimes"}};
  v = violations_of(json{{"base", base}, {"axes", json::array({{{"pointer", "/spacing"}, {"values", {0.05}}}})}});
  ASSERT_FALSE(v.empty());
  EXPECT_EQ(v[0].pointer.rfind("/base/quantities/0", 0), 0u) << v[0].pointer;
}

// Every shipped case's default quantities name probes and fields the case records.
TEST(StudySpec, EveryShippedCasesDefaultQuantitiesAreValid) {
  int with = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(std::string(LIQSPH_SOURCE_DIR) + "/cases")) {
    if (entry.path().extension() != ".json") continue;
    std::ifstream in(entry.path());
    std::stringstream ss;
    ss << in.rdbuf();
    const json c = json::parse(ss.str());
    if (!c.contains("quantities")) continue;
    ++with;
    const json study{{"base", c}, {"axes", json::array({{{"pointer", "/description"}, {"values", {"x"}}}})}};
    const auto v = violations_of(study);
    EXPECT_TRUE(v.empty()) << entry.path().filename() << ": " << (v.empty() ? "" : v[0].pointer + " " + v[0].message);
  }
  EXPECT_GE(with, 30);  // the lateral-spreading, thickness-slope, mudflow and dam-break families
}

TEST(StudyTable, AnArrayAxisValueIsOneCsvField) {
  // /output/snapshot_times as an axis: its value [0.05, 0.1] has a comma, so the CSV quotes it
  // (RFC 4180) and every row keeps as many fields as the header.
  json s{{"base", tank()},
         {"axes", json::array({json{{"pointer", "/output/snapshot_times"}, {"values", json::parse("[[0.05, 0.1], [0.1]]")}}})}};
  const Study st = parse_study(s, shipped);
  std::vector<MemberResult> rows;
  for (std::size_t k = 0; k < st.members.size(); ++k) {
    MemberResult r;
    r.index = k;
    r.axis_values = st.members[k].axis_values;
    r.outcome = "completed";
    rows.push_back(r);
  }
  const std::string csv = study_table_csv(st, rows);
  auto fields = [](const std::string& line) {  // RFC 4180: commas inside quotes do not split
    std::size_t n = 1;
    bool quoted = false;
    for (char c : line) {
      if (c == '"') quoted = !quoted;
      else if (c == ',' && !quoted) ++n;
    }
    return n;
  };
  std::istringstream in(csv);
  std::string header, line;
  std::getline(in, header);
  int lines = 0;
  while (std::getline(in, line)) {
    EXPECT_EQ(fields(line), fields(header)) << line;
    ++lines;
  }
  EXPECT_EQ(lines, 2);
  EXPECT_NE(csv.find("\"[0.05,0.1]\""), std::string::npos) << csv;
}

}  // namespace
}  // namespace liqsph::api
