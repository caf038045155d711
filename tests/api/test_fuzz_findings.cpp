// Reproducers of what the fuzzer (tests/fuzz/fuzz_case_parser) found in the case parser,
// one test per finding; the input that found it is kept as tests/fuzz/corpus/
// fuzz_case_parser/crash-<what>.
#include <string>

#include <gtest/gtest.h>

#include "api/case_parser.hpp"

namespace {

using liqsph::api::ValidationError;
using nlohmann::json;

// A valid Bingham case; the tests below break one member of it.
json bingham_case() {
  return json::parse(R"({
    "name": "mud", "spacing": 0.01,
    "domain": {"min": [0, 0], "max": [1, 1]},
    "materials": {"mud": {"density": 1800, "sound_speed": 20,
                          "rheology": {"model": "bingham", "plastic_viscosity": 10, "yield_stress": {"constant": 50}}}},
    "bodies": [
      {"name": "column", "kind": "fluid", "material": "mud", "box": {"min": [0, 0], "max": [0.4, 0.4]}},
      {"name": "floor", "kind": "wall", "polyline": {"points": [[0, 0], [1, 0]]}}
    ],
    "numerics": {"end_time": 0.1, "time_step": {"mode": "fixed", "dt": 1e-4}}
  })");
}

std::vector<liqsph::api::Violation> violations_of(const json& doc) {
  try {
    liqsph::api::parse_case(doc.dump());
  } catch (const ValidationError& e) {
    return e.violations();
  }
  return {};
}

TEST(FuzzFindings, BinghamBaseCaseIsValid) { EXPECT_TRUE(violations_of(bingham_case()).empty()); }

// found by fuzzing (crash-unknown-member-in-oneof): an unknown member of the object form of
// yield_stress (a oneOf branch) was reported at a pointer cut out of valijson's message,
// "/materials/mud/rheology/yield_stress/properties' or 'additionalProperties' constraints: 'x",
// which names nothing in the document.
TEST(FuzzFindings, UnknownMemberInsideOneOfBranchIsReportedAtTheMember) {
  auto doc = bingham_case();
  doc["materials"]["mud"]["rheology"]["yield_stress"]["x"] = 0;
  const auto vs = violations_of(doc);
  ASSERT_FALSE(vs.empty());
  bool at_member = false;
  for (const auto& v : vs) {
    EXPECT_TRUE(v.pointer.empty() || doc.contains(json::json_pointer(v.pointer)))
        << "violation at '" << v.pointer << "' [" << v.rule << "]: " << v.message;
    at_member |= v.pointer == "/materials/mud/rheology/yield_stress/x" && v.rule == "additionalProperties";
  }
  EXPECT_TRUE(at_member) << liqsph::api::format_violations(vs);
}

}  // namespace
