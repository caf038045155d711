// physics.walls.treatment (issue 13 §1): the schema's names are the registry's
// (core/boundary/registry.cpp), the older 'pressure' spelling maps onto two of them, and the
// combinations a treatment cannot take are refused where they are.
#include <set>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "api/case_parser.hpp"
#include "tests/api/case_fixtures.hpp"
#include "core/boundary/wall_treatment_kind.hpp"

namespace {

using nlohmann::json;

json walled_case(const json& walls) {
  json doc = json::parse(R"({
    "name": "walled", "dimension": 2, "spacing": 0.05,
    "domain": {"min": [-0.3, -0.3], "max": [1.3, 1.0]},
    "materials": {"water": {"density": 1000, "sound_speed": 20, "kinematic_viscosity": 1e-6}},
    "bodies": [{"name": "w", "kind": "fluid", "material": "water", "box": {"min": [0, 0], "max": [1, 0.5]}},
               {"name": "floor", "kind": "wall", "box": {"min": [-0.2, -0.2], "max": [1.2, 0]}}],
    "physics": {"gravity": [0, -9.81]},
    "numerics": {"end_time": 1.0}
  })");
  doc["physics"]["walls"] = walls;
  return doc;
}

bool at(const std::vector<liqsph::api::Violation>& v, const std::string& pointer) {
  for (const auto& x : v)
    if (x.pointer == pointer) return true;
  return false;
}

TEST(WallTreatments, TheSchemaNamesEveryRegisteredTreatment) {
  const json schema = json::parse(liqsph::api::case_schema_text());
  const json& e = schema["properties"]["physics"]["properties"]["walls"]["properties"]["treatment"]["enum"];
  std::set<std::string> in_schema(e.begin(), e.end()), registered;
  for (const auto& t : liqsph::wall_treatments()) registered.insert(t.name);
  EXPECT_EQ(in_schema, registered);
}

TEST(WallTreatments, NamesAndTheOlderSpellingMapOntoTheRegistry) {
  using liqsph::WallTreatmentKind;
  // a case that names none gets generalized_adami, or adami where it asks for Morris's
  // no-slip or the implicit solve, which generalized_adami does not take
  EXPECT_EQ(liqsph::api::parse_case(walled_case(json::object()).dump()).walls.treatment,
            WallTreatmentKind::GeneralizedAdami);
  EXPECT_EQ(liqsph::api::parse_case(walled_case({{"no_slip", "morris_extrapolation"}}).dump()).walls.treatment,
            WallTreatmentKind::Adami);
  json implicit = walled_case(json::object());
  implicit["numerics"]["viscosity_solver"] = {{"method", "implicit"}};
  EXPECT_EQ(liqsph::api::parse_case(implicit.dump()).walls.treatment, WallTreatmentKind::Adami);
  EXPECT_EQ(liqsph::api::parse_case(walled_case({{"pressure", "zero"}}).dump()).walls.treatment,
            WallTreatmentKind::ZeroPressure);
  for (const auto& t : liqsph::wall_treatments()) {
    json doc = walled_case({{"treatment", t.name}});
    doc["physics"]["density_diffusion"] = json::object();  // which mdbc needs
    EXPECT_EQ(liqsph::api::parse_case(doc.dump()).walls.treatment, t.kind) << t.name;
  }
}

TEST(WallTreatments, ConflictsAreRefusedAtTheirPointer) {
  EXPECT_TRUE(at(apitest::violations(walled_case({{"treatment", "adami"}, {"pressure", "zero"}})), "/physics/walls/pressure"));
  EXPECT_TRUE(at(apitest::violations(walled_case({{"treatment", "mdbc"}, {"no_slip", "morris_extrapolation"}})),
                 "/physics/walls/no_slip"));
  json implicit = walled_case({{"treatment", "generalized_adami"}});
  implicit["numerics"]["viscosity_solver"] = {{"method", "implicit"}};
  EXPECT_TRUE(at(apitest::violations(implicit), "/physics/walls/treatment"));
  EXPECT_FALSE(apitest::violations(walled_case({{"treatment", "adami"}, {"no_slip", "morris_extrapolation"}})).size());
  EXPECT_FALSE(apitest::violations(walled_case({{"treatment", "spongy"}})).empty());
  // mdbc needs density diffusion (its ghost-node extrapolation amplifies density noise)
  EXPECT_TRUE(at(apitest::violations(walled_case({{"treatment", "mdbc"}})), "/physics/walls/treatment"));
  json with_ddt = walled_case({{"treatment", "mdbc"}});
  with_ddt["physics"]["density_diffusion"] = json::object();
  EXPECT_TRUE(apitest::violations(with_ddt).empty());
}

}  // namespace
