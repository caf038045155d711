// numerics.initial_settling (core/sim/settling.cpp): the mapping to CaseSpec, its
// defaults, and the errors for values out of the schema's bounds, each at its pointer.
#include <gtest/gtest.h>

#include "tests/api/case_fixtures.hpp"

namespace {

bool has_pointer(const std::vector<liqsph::api::Violation>& vs, const std::string& pointer) {
  for (const auto& v : vs)
    if (v.pointer == pointer) return true;
  return false;
}

TEST(InitialSettling, AbsentMeansAutoAndOffMeansNone) {
  auto doc = apitest::minimal_case();
  auto spec = liqsph::api::parse_case(doc);
  ASSERT_TRUE(spec.initial_settling.has_value());
  EXPECT_TRUE(spec.initial_settling->automatic);
  doc["numerics"]["initial_settling"] = "auto";
  EXPECT_TRUE(liqsph::api::parse_case(doc).initial_settling->automatic);
  doc["numerics"]["initial_settling"] = "off";
  EXPECT_FALSE(liqsph::api::parse_case(doc).initial_settling.has_value());
  doc["numerics"]["initial_settling"] = "sometimes";
  EXPECT_THROW(liqsph::api::parse_case(doc), liqsph::api::ValidationError);
}

TEST(InitialSettling, DefaultsAndGivenValues) {
  auto doc = apitest::minimal_case();
  doc["numerics"]["initial_settling"] = nlohmann::json::object();
  auto spec = liqsph::api::parse_case(doc);
  ASSERT_TRUE(spec.initial_settling.has_value());
  EXPECT_FALSE(spec.initial_settling->automatic);  // an object: always, for its duration
  EXPECT_DOUBLE_EQ(spec.initial_settling->duration, 2.0);
  EXPECT_DOUBLE_EQ(spec.initial_settling->damping_time, 0.1);
  doc["numerics"]["initial_settling"] = {{"duration", 2.5}, {"damping_time", 0.01}};
  spec = liqsph::api::parse_case(doc);
  EXPECT_DOUBLE_EQ(spec.initial_settling->duration, 2.5);
  EXPECT_DOUBLE_EQ(spec.initial_settling->damping_time, 0.01);
}

TEST(InitialSettling, OutOfBoundsValuesNameTheirPointer) {
  struct Bad { nlohmann::json value; const char* pointer; };
  const Bad bad[] = {
      {{{"duration", 0}}, "/numerics/initial_settling/duration"},
      {{{"duration", -1}}, "/numerics/initial_settling/duration"},
      {{{"duration", 1e5}}, "/numerics/initial_settling/duration"},
      {{{"damping_time", 0}}, "/numerics/initial_settling/damping_time"},
      {{{"damping_time", "fast"}}, "/numerics/initial_settling/damping_time"},
      {{{"steps", 10}}, "/numerics/initial_settling/steps"},
      {nlohmann::json(true), "/numerics/initial_settling"},
  };
  for (const auto& b : bad) {
    auto doc = apitest::minimal_case();
    doc["numerics"]["initial_settling"] = b.value;
    const auto vs = apitest::violations(doc);
    EXPECT_TRUE(has_pointer(vs, b.pointer)) << b.value.dump() << apitest::show(vs);
  }
}

// "auto", "off" or an object (and "off" or an object for artificial_viscosity): one message
// each, from the branch of the value's type, and none from the other branch.
TEST(InitialSettling, EachWrongShapeGetsOneClearMessage) {
  struct Bad { const char* section; const char* member; nlohmann::json value; const char* pointer; const char* message; };
  const Bad bad[] = {
      {"numerics", "initial_settling", 3, "/numerics/initial_settling", "must be \"auto\", \"off\" or an object (got 3)"},
      {"numerics", "initial_settling", "sometimes", "/numerics/initial_settling",
       "must be one of \"auto\", \"off\" (got \"sometimes\")"},
      {"numerics", "initial_settling", {{"duration", 0}}, "/numerics/initial_settling/duration", "must be > 0 (got 0)"},
      {"physics", "artificial_viscosity", "on", "/physics/artificial_viscosity", "must be \"off\" (got \"on\")"},
      {"physics", "artificial_viscosity", {{"alpha", -1}}, "/physics/artificial_viscosity/alpha", "must be >= 0 (got -1)"},
  };
  for (const auto& b : bad) {
    auto doc = apitest::minimal_case();
    if (!doc.contains(b.section)) doc[b.section] = nlohmann::json::object();
    doc[b.section][b.member] = b.value;
    const auto vs = apitest::violations(doc);
    ASSERT_EQ(vs.size(), 1u) << b.value.dump() << apitest::show(vs);
    EXPECT_EQ(vs[0].pointer, b.pointer);
    EXPECT_EQ(vs[0].message, b.message) << apitest::show(vs);
  }
}

}  // namespace
