// Advisories (api/advisories.cpp): a valid case whose choices are known to cost rest or
// accuracy is told so, naming the member; the defaults get none.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "api/case_parser.hpp"

namespace liqsph::api {
namespace {

nlohmann::json shipped(const std::string& name) {
  std::ifstream in(std::string(LIQSPH_SOURCE_DIR) + "/cases/" + name + ".json");
  std::stringstream ss;
  ss << in.rdbuf();
  return nlohmann::json::parse(ss.str());
}

bool says(const CaseSpec& s, const std::string& pointer) {
  for (const auto& a : s.advisories)
    if (a.rfind(pointer, 0) == 0) return true;
  return false;
}

TEST(Advisories, TheDefaultsGetNone) {
  EXPECT_TRUE(parse_case(shipped("still-water-tank")).advisories.empty());
}

TEST(Advisories, TheThesisWallsAndSmoothingRatioAreNamed) {
  const CaseSpec s = parse_case(shipped("dam-break"));  // zero-pressure walls, h = 1.1 dx
  EXPECT_TRUE(says(s, "/physics/walls: zero-pressure walls"));
  EXPECT_TRUE(says(s, "/numerics/smoothing_ratio 1.1 "));
  auto doc = shipped("still-water-tank");
  doc["physics"]["walls"] = {{"sph_interaction", false}, {"lennard_jones", {{"strength", 24.5}}}};
  EXPECT_TRUE(says(parse_case(doc), "/physics/walls/sph_interaction"));
}

// A viscosity beside a rheology that sets its own is named as unused; the Newtonian model
// reads it, and is not named.
TEST(Advisories, AViscosityARheologyDoesNotReadIsNamed) {
  auto doc = shipped("gravity-flow-bingham");
  EXPECT_FALSE(says(parse_case(doc), "/materials/mud/kinematic_viscosity"));
  doc["materials"]["mud"]["kinematic_viscosity"] = 1e-3;
  EXPECT_TRUE(says(parse_case(doc), "/materials/mud/kinematic_viscosity: not used: the rheology 'bingham'"));
  doc["materials"]["mud"]["rheology"] = {{"model", "newtonian"}};
  EXPECT_FALSE(says(parse_case(doc), "/materials/mud/kinematic_viscosity"));
}

// Base shaking that cannot act (issue 13 §2): it starts after the run, or it is zero.
TEST(Advisories, ShakingThatNeverActsIsNamed) {
  auto doc = shipped("sloshing-tank");
  EXPECT_TRUE(parse_case(doc).advisories.empty());
  doc["physics"]["base_shaking"]["start"] = 100;
  EXPECT_TRUE(says(parse_case(doc), "/physics/base_shaking/start 100 s"));
  doc["physics"]["base_shaking"]["start"] = 0;
  doc["physics"]["base_shaking"]["sinusoid"]["amplitude"] = {0, 0};
  EXPECT_TRUE(says(parse_case(doc), "/physics/base_shaking: the acceleration is zero"));
}

// A fixed dt past 1.5 times the first step's acoustic or force bound: dam-break.json's
// h = 1.1 x 0.005 m and c0 = 20 m/s give 0.25 h / c0 = 6.875e-5 s; its own 1e-4 s (1.45
// times) is not named, 1.2e-4 s (1.75 times, which stops unstable) is, and no shipped case is.
TEST(Advisories, AFixedStepPastItsBoundsIsNamed) {
  auto doc = shipped("dam-break");
  EXPECT_FALSE(says(parse_case(doc), "/numerics/time_step/dt"));
  doc["numerics"]["time_step"]["dt"] = 1.2e-4;
  const CaseSpec s = parse_case(doc);
  EXPECT_TRUE(says(s, "/numerics/time_step/dt 0.00012 s is 1.75 times the first step's bound 6.88e-05 s (acoustic"));
  doc["numerics"]["time_step"] = {{"mode", "adaptive"}};
  EXPECT_FALSE(says(parse_case(doc), "/numerics/time_step/dt"));
  int cases = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(std::string(LIQSPH_SOURCE_DIR) + "/cases")) {
    if (e.path().extension() != ".json") continue;
    std::ifstream in(e.path());
    std::stringstream ss;
    ss << in.rdbuf();
    EXPECT_FALSE(says(parse_case(ss.str()), "/numerics/time_step/dt")) << e.path().filename();
    ++cases;
  }
  EXPECT_GT(cases, 20);
}

TEST(Advisories, TheQuinticIn3DIsNamed) {
  auto doc = nlohmann::json::parse(R"({
    "name": "cube", "dimension": 3, "spacing": 0.1,
    "domain": {"min": [0, 0, 0], "max": [1, 1, 1]},
    "materials": {"water": {"density": 1000, "sound_speed": 20}},
    "bodies": [{"kind": "fluid", "material": "water", "box": {"min": [0.2, 0.2, 0.2], "max": [0.8, 0.5, 0.8]}}],
    "physics": {"gravity": [0, -9.81, 0]},
    "numerics": {"end_time": 0.1}
  })");
  EXPECT_TRUE(parse_case(doc).advisories.empty());  // the 3D default, Wendland C2 at 1.05
  doc["numerics"]["kernel"] = "quintic";
  EXPECT_TRUE(says(parse_case(doc), "/numerics/kernel 'quintic' in 3D"));
}

}  // namespace
}  // namespace liqsph::api
