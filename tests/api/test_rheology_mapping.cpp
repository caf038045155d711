// Rheology blocks of the case format: eqs. 4.1-4.2 evaluated from the slope reproduce
// Table 4.2's tau_min = 54 Pa and R = 0.02, and bad parameters name their JSON pointer.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "api/case_parser.hpp"
#include "api/validation_error.hpp"
#include "core/rheology/rheology.hpp"

namespace liqsph::api {
namespace {

std::string shipped(const std::string& name) {
  std::ifstream in(std::string(LIQSPH_SOURCE_DIR) + "/cases/" + name);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(RheologyMapping, YieldStressFromTheSlopeMatchesTable42) {
  const CaseSpec c1 = parse_case(shipped("lateral-spreading-case1.json"));
  const auto& r1 = *c1.materials[0].rheology;
  EXPECT_EQ(r1.model, "bingham");
  EXPECT_NEAR(r1.yield_stress.constant, 54.0, 0.05);  // 18e3 x 0.15 x cos sin(atan 0.02) = 53.98
  EXPECT_DOUBLE_EQ(r1.yield_stress.ratio, 0.0);
  EXPECT_DOUBLE_EQ(r1.parameters["plastic_viscosity"], 0.1);
  EXPECT_DOUBLE_EQ(c1.materials[0].dynamic_viscosity, 0.1);  // particles start at mu_B
  const CaseSpec c3 = parse_case(shipped("lateral-spreading-case3.json"));
  EXPECT_NEAR(c3.materials[0].rheology->yield_stress.ratio, 0.02, 1e-5);  // eq. 4.2
  EXPECT_DOUBLE_EQ(c3.materials[0].rheology->yield_stress.constant, 0.0);
  const CaseSpec m1 = parse_case(shipped("lateral-spreading-case3-model1.json"));
  const auto& rec = *m1.materials[0].rheology->recovery;
  EXPECT_DOUBLE_EQ(rec.critical_strain, 0.1);
  EXPECT_DOUBLE_EQ(rec.B, 1.1e4);
  EXPECT_DOUBLE_EQ(rec.C, -1.1e3);
  EXPECT_FALSE(rec.continuous);
}

std::vector<Violation> violations_of(const std::string& text) {
  try {
    parse_case(text);
  } catch (const ValidationError& e) {
    return e.violations();
  }
  return {};
}

std::string with_rheology(const std::string& rheology) {
  auto doc = nlohmann::json::parse(shipped("gravity-flow-bingham.json"));
  doc["materials"]["mud"]["rheology"] = nlohmann::json::parse(rheology);
  return doc.dump();
}

TEST(RheologyMapping, BadRheologyNamesItsPointer) {
  auto v = violations_of(with_rheology(R"({"model": "bingham", "plastic_viscosity": 0.07})"));
  ASSERT_FALSE(v.empty());
  EXPECT_EQ(v[0].pointer, "/materials/mud/rheology");  // yield_stress is required
  v = violations_of(with_rheology(R"({"model": "herschel", "plastic_viscosity": 0.07, "yield_stress": 1})"));
  ASSERT_FALSE(v.empty());
  EXPECT_EQ(v[0].pointer, "/materials/mud/rheology/model");
  v = violations_of(with_rheology(
      R"({"model": "bingham", "plastic_viscosity": 0.07, "yield_stress": 1, "regularisation": {"kind": "papanastasiou"}})"));
  ASSERT_FALSE(v.empty());
  EXPECT_EQ(v[0].pointer, "/materials/mud/rheology/regularisation");
  v = violations_of(with_rheology(
      R"({"model": "bingham", "plastic_viscosity": 2, "yield_stress": 1, "regularisation": {"max_viscosity": 1}})"));
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].pointer, "/materials/mud/rheology/regularisation/max_viscosity");
  EXPECT_EQ(v[0].rule, "rheology");
  EXPECT_TRUE(violations_of(with_rheology(
                  R"({"model": "pseudo_plastic", "initial_viscosity": 3, "reference_shear_rate": 0.3})"))
                  .empty());
}

// Each model admits its own members only (the schema's per-model clauses come from the
// registry's entries, api/registry_schema.cpp): a pseudo-plastic law with a Bingham member
// is refused at that member, not silently run without it.
TEST(RheologyMapping, AModelRefusesAnotherModelsMembers) {
  auto v = violations_of(with_rheology(
      R"({"model": "pseudo_plastic", "initial_viscosity": 3, "reference_shear_rate": 0.3, "plastic_viscosity": 1})"));
  ASSERT_FALSE(v.empty());
  EXPECT_EQ(v[0].pointer, "/materials/mud/rheology/plastic_viscosity");
  v = violations_of(with_rheology(
      R"({"model": "pseudo_plastic", "initial_viscosity": 3, "reference_shear_rate": 0.3, "yield_stress": 1})"));
  ASSERT_FALSE(v.empty());
  EXPECT_EQ(v[0].pointer, "/materials/mud/rheology/yield_stress");
  v = violations_of(with_rheology(R"({"model": "pseudo_plastic", "initial_viscosity": 3})"));
  ASSERT_FALSE(v.empty());
  EXPECT_NE(v[0].message.find("reference_shear_rate"), std::string::npos) << v[0].message;
  v = violations_of(with_rheology(R"({"model": "pseudo_plastic", "initial_viscosity": 0, "reference_shear_rate": 1})"));
  ASSERT_FALSE(v.empty());
  EXPECT_EQ(v[0].pointer, "/materials/mud/rheology/initial_viscosity");
}

// The parameters a model declares reach it: the mapping is generic, so the values a case
// gives are the ones the law evaluates (Hamada & Wakamatsu's eq. 2.4 at gd = gd_r halves eta0).
TEST(RheologyMapping, DeclaredParametersReachTheModel) {
  const CaseSpec c = parse_case(with_rheology(R"({"model": "pseudo_plastic", "initial_viscosity": 3, "reference_shear_rate": 0.3})"));
  const MaterialSpec& m = c.materials[0];
  EXPECT_DOUBLE_EQ(m.rheology->parameters["initial_viscosity"], 3.0);
  EXPECT_DOUBLE_EQ(m.rheology->parameters["reference_shear_rate"], 0.3);
  EXPECT_DOUBLE_EQ(m.dynamic_viscosity, 3.0);  // particles start at eta0
  const auto model = rheology::make_model(m);
  EXPECT_DOUBLE_EQ(model->viscosity({0.3, 0.0, 0.0}), 1.5);
  EXPECT_DOUBLE_EQ(rheology::viscosity_at_rest(m), 3.0);
}

// The schema a client reads (GET /schemas/case) carries every registered model's block: its
// bounds, its default and which members the model requires.
TEST(RheologyMapping, TheSchemaCarriesEachModelsBlock) {
  const auto schema = nlohmann::json::parse(case_schema_text());
  const auto& r = schema["definitions"]["rheology"];
  ASSERT_EQ(r["properties"]["model"]["enum"].size(), rheology::models().size());
  for (std::size_t i = 0; i < rheology::models().size(); ++i) {
    const rheology::ModelEntry& m = rheology::models()[i];
    const auto& then = r["allOf"][i]["then"];
    EXPECT_EQ(r["allOf"][i]["if"]["properties"]["model"]["const"], m.name);
    for (const params::Parameter& p : m.parameters) {
      const std::string name(p.name);
      const auto& s = r["properties"][name];
      EXPECT_EQ(s.value(p.exclusive_minimum ? "exclusiveMinimum" : "minimum", -1.0), p.minimum) << name;
      EXPECT_EQ(s.value("maximum", -1.0), p.maximum) << name;
      EXPECT_EQ(s.contains("default"), !p.required()) << name;
      const auto& req = then["required"];
      EXPECT_EQ(std::find(req.begin(), req.end(), name) != req.end(), p.required()) << name;
      EXPECT_TRUE(then["properties"].contains(name)) << name;
    }
  }
}

}  // namespace
}  // namespace liqsph::api
