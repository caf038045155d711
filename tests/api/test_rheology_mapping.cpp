// Rheology blocks of the case format: eqs. 4.1-4.2 evaluated from the slope reproduce
// Table 4.2's tau_min = 54 Pa and R = 0.02, and bad parameters name their JSON pointer.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "api/case_parser.hpp"
#include "api/validation_error.hpp"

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
  EXPECT_DOUBLE_EQ(r1.plastic_viscosity, 0.1);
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

}  // namespace
}  // namespace liqsph::api
