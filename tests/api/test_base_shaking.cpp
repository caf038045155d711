// physics.base_shaking from JSON (api/base_shaking_mapping.cpp): units, defaults, and a
// record checked as any input, each problem at its pointer and line.
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "api/case_parser.hpp"
#include "tests/api/case_fixtures.hpp"

namespace {

using nlohmann::json;

json tank_case() {
  return json::parse(R"({
    "name": "shaken", "dimension": 2, "spacing": 0.05,
    "domain": {"min": [-0.3, -0.3], "max": [1.3, 1.0]},
    "materials": {"water": {"density": 1000, "sound_speed": 20}},
    "bodies": [{"name": "w", "kind": "fluid", "material": "water", "box": {"min": [0, 0], "max": [1, 0.5]}}],
    "physics": {"gravity": [0, -9.81]},
    "numerics": {"end_time": 1.0}
  })");
}

bool mentions(const std::vector<liqsph::api::Violation>& v, const std::string& pointer, const std::string& text) {
  for (const auto& x : v)
    if (x.pointer == pointer && x.message.find(text) != std::string::npos) return true;
  return false;
}

TEST(BaseShakingMapping, SinusoidTakesItsDefaults) {
  json doc = tank_case();
  doc["physics"]["base_shaking"] = {{"sinusoid", {{"amplitude", {1.0, 0}}, {"frequency", 5}, {"duration", 10}}}};
  const auto spec = liqsph::api::parse_case(doc.dump());
  ASSERT_TRUE(spec.base_shaking);
  const auto& s = spec.base_shaking->sinusoid;
  EXPECT_EQ(spec.base_shaking->form, liqsph::BaseShakingSpec::Form::Sinusoid);
  EXPECT_DOUBLE_EQ(s.amplitude[0], 1.0);
  EXPECT_DOUBLE_EQ(s.ramp, 0.2);  // one period
  EXPECT_DOUBLE_EQ(spec.base_shaking->start, 0.0);
  // a motion shorter than two periods gets half its duration as the taper
  doc["physics"]["base_shaking"]["sinusoid"]["duration"] = 0.3;
  EXPECT_DOUBLE_EQ(liqsph::api::parse_case(doc.dump()).base_shaking->sinusoid.ramp, 0.15);
  // a case without the block has none
  EXPECT_FALSE(liqsph::api::parse_case(tank_case().dump()).base_shaking);
}

TEST(BaseShakingMapping, RecordUnitsAreConverted) {
  json doc = tank_case();
  doc["physics"]["base_shaking"] = {
      {"record", {{"csv", "# station X\ntime_ms,ax_gal,ay_gal\n0,0,0\n10,100,-50\n\n20;0;0\n"},
                  {"units", {{"time", "ms"}, {"acceleration", "gal"}}}}}};
  auto spec = liqsph::api::parse_case(doc.dump());
  ASSERT_TRUE(spec.base_shaking);
  const auto& r = spec.base_shaking->record;
  ASSERT_EQ(r.time.size(), 3u);
  EXPECT_DOUBLE_EQ(r.time[1], 0.01);
  EXPECT_DOUBLE_EQ(r.acceleration[1][0], 1.0);
  EXPECT_DOUBLE_EQ(r.acceleration[1][1], -0.5);

  doc["physics"]["base_shaking"] = {
      {"record", {{"samples", {{0, 0}, {0.5, 0.1}, {1.0, 0}}}, {"units", {{"acceleration", "g"}}}, {"scale", 2}}}};
  spec = liqsph::api::parse_case(doc.dump());
  EXPECT_NEAR(spec.base_shaking->record.acceleration[1][0], 0.2 * 9.80665, 1e-12);
  EXPECT_EQ(spec.base_shaking->record.acceleration[1][1], 0.0);
}

TEST(BaseShakingMapping, RecordProblemsNameTheirLine) {
  json doc = tank_case();
  auto record = [&](const std::string& csv) {
    doc["physics"]["base_shaking"] = {{"record", {{"csv", csv}, {"units", {{"acceleration", "m/s2"}}}}}};
    return apitest::violations(doc);
  };
  const std::string p = "/physics/base_shaking/record/csv";
  EXPECT_TRUE(mentions(record("t,a\n0,0\n0.1,1\n0.1,2\n"), p, "line 4: time 0.1 is not after"));
  EXPECT_TRUE(mentions(record("0,0\n0.1,nan\n"), p, "line 2 holds a value that is not a finite number"));
  EXPECT_TRUE(mentions(record("0,0\n0.1,1,2\n"), p, "line 2 has 3 values, the first row 2"));
  EXPECT_TRUE(mentions(record("t,ax,ay,az\n0,0,0,0\n0.1,1,2,3\n"), p, "line 2 has 4 values: a row is the time and 1 to 2"));
  EXPECT_TRUE(mentions(record("0,0\n0.1,abc\n"), p, "line 2: 'abc' is not a number"));
  EXPECT_TRUE(mentions(record("0,0\n"), p, "at least two"));
  EXPECT_TRUE(mentions(record("-1,0\n0.1,1\n"), p, "is negative"));
  EXPECT_TRUE(mentions(record("0,0\n0.1,5000\n"), p, "check the acceleration unit"));
  // the units are part of the record: none given is a schema error
  doc["physics"]["base_shaking"] = {{"record", {{"csv", "0,0\n1,1\n"}}}};
  EXPECT_FALSE(apitest::violations(doc).empty());
}

TEST(BaseShakingMapping, TheServiceReadsNoFiles) {
  json doc = tank_case();
  doc["physics"]["base_shaking"] = {{"record", {{"file", "../../etc/passwd"}, {"units", {{"acceleration", "g"}}}}}};
  EXPECT_TRUE(mentions(apitest::violations(doc), "/physics/base_shaking/record/file", "the service"));
}

TEST(BaseShakingMapping, BadSinusoidsAreRefusedWhereTheyAre) {
  json doc = tank_case();
  doc["physics"]["base_shaking"] = {
      {"sinusoid", {{"amplitude", {1.0, 0, 0}}, {"frequency", 5}, {"duration", 1}, {"ramp", 0.8}}}};
  const auto v = apitest::violations(doc);
  EXPECT_TRUE(mentions(v, "/physics/base_shaking/sinusoid/ramp", "longer than half the duration")) << v.size();
  doc["physics"]["base_shaking"]["sinusoid"]["ramp"] = 0.1;
  EXPECT_TRUE(mentions(apitest::violations(doc), "/physics/base_shaking/sinusoid/amplitude", "components but the case is 2D"));
  doc["physics"]["base_shaking"]["sinusoid"]["amplitude"] = {1.0, 0};
  doc["physics"]["base_shaking"]["sinusoid"]["frequency"] = 0;
  EXPECT_FALSE(apitest::violations(doc).empty());
  // a fixed step too long for the shaking: 40 steps per period at 5 Hz is 5 ms
  doc["physics"]["base_shaking"]["sinusoid"]["frequency"] = 5;
  doc["numerics"]["time_step"] = {{"mode", "fixed"}, {"dt", 0.01}};
  EXPECT_TRUE(mentions(apitest::violations(doc), "/numerics/time_step/dt", "does not resolve the base shaking"));
}

}  // namespace
