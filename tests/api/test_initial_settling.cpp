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

}  // namespace
