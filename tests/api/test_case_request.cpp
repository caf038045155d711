// A shipped case by name with a JSON Merge Patch (api/case_request.hpp, RFC 7396), --set
// settings, and output.snapshot_times as {"every": T} or a list cut at end_time.
#include <gtest/gtest.h>

#include "tests/api/shipped_case.hpp"

#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "api/case_parser.hpp"
#include "api/case_request.hpp"
#include "api/validation_error.hpp"

namespace liqsph::api {
namespace {

using nlohmann::json;

using testing::shipped;

std::vector<Violation> violations(const json& doc) {
  try {
    (void)resolve_case_request(doc, shipped);
  } catch (const ValidationError& e) {
    return e.violations();
  }
  return {};
}

TEST(CaseRequest, AShippedCaseByNameTakesAMergePatch) {
  const json doc = json::parse(R"({"case": "dam-break", "patch": {"numerics": {"end_time": 0.3}, "probes": null}})");
  EXPECT_TRUE(is_case_by_name(doc));
  const json c = resolve_case_request(doc, shipped);
  EXPECT_DOUBLE_EQ(c["numerics"]["end_time"].get<double>(), 0.3);
  EXPECT_EQ(c["numerics"]["kernel"], shipped("dam-break")->at("numerics").at("kernel"));  // the rest kept
  EXPECT_FALSE(c.contains("probes"));                                                    // null deletes
  // the patched case is a case, and its snapshot times beyond 0.3 s are set aside with a note
  json kept = resolve_case_request(json::parse(R"({"case": "dam-break", "patch": {"numerics": {"end_time": 0.3}}})"), shipped);
  const CaseSpec spec = parse_case(kept);
  for (double t : spec.output.snapshot_times) EXPECT_LE(t, 0.3);
  ASSERT_FALSE(spec.output.dropped_snapshot_times.empty());
  bool noted = false;
  for (const auto& a : spec.advisories) noted |= a.find("beyond end_time = 0.3 s") != std::string::npos;
  EXPECT_TRUE(noted);
  // any other document is the case itself
  const json inline_case = *shipped("poiseuille");
  EXPECT_FALSE(is_case_by_name(inline_case));
  EXPECT_EQ(resolve_case_request(inline_case, shipped), inline_case);
}

TEST(CaseRequest, ABadRequestSaysWhatIsWrongAndWhere) {
  auto v = violations(json::parse(R"({"case": "no-such-case"})"));
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].pointer, "/case");
  EXPECT_NE(v[0].message.find("no-such-case"), std::string::npos);
  v = violations(json::parse(R"({"case": 5})"));  // not an inline case with 'case' among 7 problems
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].pointer, "/case");
  EXPECT_EQ(v[0].rule, "type");
  EXPECT_NE(v[0].message.find("named by a string"), std::string::npos);
  v = violations(json::parse(R"({"case": "dam-break", "patch": [1]})"));
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].pointer, "/patch");
  v = violations(json::parse(R"({"case": "dam-break", "end_time": 1})"));
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].pointer, "/end_time");
}

TEST(CaseRequest, SettingsBuildANestedPatchWithJsonValues) {
  json patch = json::object();
  add_setting(patch, "numerics.end_time=0.3");
  add_setting(patch, "numerics.kernel=wendland_c2");  // not JSON: the text
  add_setting(patch, "output.snapshot_times={\"every\": 0.1}");
  add_setting(patch, "physics.xsph=null");
  EXPECT_EQ(patch, json::parse(R"({"numerics": {"end_time": 0.3, "kernel": "wendland_c2"},
                                   "output": {"snapshot_times": {"every": 0.1}}, "physics": {"xsph": null}})"));
  EXPECT_THROW(add_setting(patch, "numerics.end_time"), ValidationError);
  EXPECT_THROW(add_setting(patch, "=1"), ValidationError);
  EXPECT_THROW(add_setting(patch, "numerics..end_time=1"), ValidationError);
  // a number past a double's range, and a JSON pointer for a name: each said as such
  auto message = [&](const std::string& setting) {
    try {
      add_setting(patch, setting);
    } catch (const ValidationError& e) {
      return e.violations().front().message;
    }
    return std::string();
  };
  EXPECT_EQ(message("spacing=1e400"), "'spacing=1e400': 1e400 is beyond the range of a double");
  EXPECT_EQ(message("bodies/0/box/min=[0,0]"),
            "'bodies/0/box/min': members are named with '.' (numerics.end_time), not '/'");
  EXPECT_EQ(message("numerics.kernel=inf_kernel"), "");  // text that is not a number stays text
}

TEST(SnapshotTimes, EveryMakesAGridThatEndsAtTheEndTime) {
  json c = *shipped("poiseuille");
  c["numerics"]["end_time"] = 0.35;
  c["output"]["snapshot_times"] = {{"every", 0.1}};
  CaseSpec s = parse_case(c);
  ASSERT_EQ(s.output.snapshot_times.size(), 5u);  // 0, 0.1, 0.2, 0.3 and the end, 0.35
  EXPECT_DOUBLE_EQ(s.output.snapshot_times[0], 0.0);
  EXPECT_NEAR(s.output.snapshot_times[3], 0.3, 1e-12);
  EXPECT_DOUBLE_EQ(s.output.snapshot_times[4], 0.35);
  c["numerics"]["end_time"] = 0.3;
  c["output"]["snapshot_times"] = {{"every", 0.1}, {"from", 0.1}};
  s = parse_case(c);
  ASSERT_EQ(s.output.snapshot_times.size(), 3u);  // 0.1, 0.2, 0.3: the end is on the grid
  EXPECT_DOUBLE_EQ(s.output.snapshot_times[0], 0.1);
  c["output"]["snapshot_times"] = {{"every", 0}};
  EXPECT_THROW(parse_case(c), ValidationError);  // the schema: every > 0
}

}  // namespace
}  // namespace liqsph::api
