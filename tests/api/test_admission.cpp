// The service's own caps on a valid case (server/admission.cpp), each answered by the
// daemon as 422 limit-exceeded with the pointer of the field to change: line-probe samples,
// the number of probes, snapshot values, the estimated result size and the neighbour grid.
// The daemon's answers are covered by tests/server/bad_input_test.cpp.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "api/case_parser.hpp"
#include "server/admission.hpp"
#include "case_fixtures.hpp"

namespace {

using liqsph::api::Violation;
using nlohmann::json;

// The shared minimal case (40 x 40 fluid + a 100-particle floor, 10^4 fixed steps) with a
// probe record every 0.01 s.
nlohmann::json base() {
  auto doc = apitest::minimal_case();
  doc["output"]["probe_interval"] = 0.01;
  return doc;
}
using apitest::show;

std::vector<Violation> limits_of(const json& doc, const liqsphd::Limits& limits = {}) {
  return liqsphd::admission_violations(liqsph::api::parse_case(doc), limits);
}

TEST(Admission, TheBaseCaseIsWithinEveryDefault) {
  const auto vs = limits_of(base());
  EXPECT_TRUE(vs.empty()) << show(vs);
}

TEST(Admission, LineProbeSamplesAreCappedAtTheBiggestProbe) {
  auto doc = base();
  doc["probes"][0]["samples"] = 1000000;  // within the schema's sanity bound, not this server's
  auto vs = limits_of(doc);
  ASSERT_EQ(vs.size(), 1u) << show(vs);
  EXPECT_EQ(vs[0].pointer, "/probes/0/samples");
  EXPECT_EQ(vs[0].rule, "server_sample_limit");
  EXPECT_NE(vs[0].message.find("20000"), std::string::npos) << vs[0].message;
  // The cap is for all line probes together: two of 15000 exceed it, the bigger is named.
  doc["probes"][0]["samples"] = 15000;
  doc["probes"].push_back({{"name", "l2"}, {"type", "line"}, {"from", {0.1, 0.2}}, {"to", {0.3, 0.2}}, {"samples", 15001}});
  vs = limits_of(doc);
  ASSERT_EQ(vs.size(), 1u) << show(vs);
  EXPECT_EQ(vs[0].pointer, "/probes/1/samples");
}

TEST(Admission, NumberOfProbesIsCapped) {
  auto doc = base();
  for (int i = 0; i < 1001; ++i) doc["probes"].push_back({{"name", "f" + std::to_string(i)}, {"type", "surge_front"}});
  const auto vs = limits_of(doc);
  ASSERT_EQ(vs.size(), 1u) << show(vs);
  EXPECT_EQ(vs[0].pointer, "/probes");
  EXPECT_EQ(vs[0].rule, "server_probe_limit");
  liqsphd::Limits more;
  more.max_probes = 2000;
  EXPECT_TRUE(limits_of(doc, more).empty());
}

TEST(Admission, SnapshotValuesAreCapped) {
  auto doc = base();
  // 1700 particles x (3 + 3 velocity) values x (N + 1) snapshots
  doc["output"]["snapshot_fields"] = {"velocity"};
  doc["output"]["snapshot_times"] = json::array();
  for (int i = 0; i < 99; ++i) doc["output"]["snapshot_times"].push_back(i * 0.01);
  liqsphd::Limits limits;
  limits.max_snapshot_values = 1700.0 * 6 * 100;  // exactly fits
  EXPECT_TRUE(limits_of(doc, limits).empty()) << show(limits_of(doc, limits));
  limits.max_snapshot_values -= 1;
  const auto vs = limits_of(doc, limits);
  ASSERT_EQ(vs.size(), 1u) << show(vs);
  EXPECT_EQ(vs[0].pointer, "/output/snapshot_times");
  EXPECT_EQ(vs[0].rule, "server_snapshot_limit");
}

TEST(Admission, ResultSizeNamesTheBiggerPart) {
  auto doc = base();
  liqsphd::Limits limits;
  limits.max_result_bytes = 1 << 20;
  // Probes every step: 10^4 records of a 50-sample line probe (velocity x, y + support).
  doc["output"]["probe_interval"] = 0;
  auto vs = limits_of(doc, limits);
  ASSERT_EQ(vs.size(), 1u) << show(vs);
  EXPECT_EQ(vs[0].pointer, "/output/probe_interval");
  EXPECT_EQ(vs[0].rule, "server_result_size_limit");
  const auto est = liqsphd::estimate_results(liqsph::api::parse_case(doc), limits.max_steps);
  EXPECT_NEAR(est.probe_records, 10001, 1);
  EXPECT_DOUBLE_EQ(est.probe_values, est.probe_records * (1 + 3 * 50));
  // Snapshots dominate instead.
  doc["output"]["probe_interval"] = 0.5;
  doc["output"]["snapshot_times"] = json::array();
  for (int i = 0; i < 100; ++i) doc["output"]["snapshot_times"].push_back(i * 0.01);
  vs = limits_of(doc, limits);
  ASSERT_EQ(vs.size(), 1u) << show(vs);
  EXPECT_EQ(vs[0].pointer, "/output/snapshot_times");
}

TEST(Admission, AdaptiveRunsEstimateTheirStepsFromTheCfl) {
  auto doc = base();
  doc["numerics"]["time_step"] = {{"mode", "adaptive"}};
  doc["output"]["probe_interval"] = 0;
  // dt <= 0.25 h / c0 = 0.25 x 0.0121 / 20 (h = 1.21 dx, the default): at least 6612 steps
  // over 1 s (the settling before t = 0 records no probes)
  const auto est = liqsphd::estimate_results(liqsph::api::parse_case(doc), 10000000);
  EXPECT_NEAR(est.probe_records, 6612 + 1, 1);
}

TEST(Admission, ALimitHitThroughADefaultNamesAMemberTheCaseHas) {
  // No time_step: the default fixed dt = 1e-4 s over 2000 s is 2e7 steps, past the 1e7
  // cap. The pointer /numerics/time_step/dt would name nothing, so it names /numerics.
  auto doc = base();
  doc["numerics"].erase("time_step");
  doc["numerics"]["end_time"] = 2000.0;
  doc["output"]["probe_interval"] = 1.0;
  auto vs = limits_of(doc);
  ASSERT_EQ(vs.size(), 1u) << show(vs);
  EXPECT_EQ(vs[0].rule, "server_step_limit");
  EXPECT_EQ(vs[0].pointer, "/numerics");
  // With the member given, the pointer names it.
  doc["numerics"]["time_step"] = {{"mode", "fixed"}, {"dt", 1e-4}};
  vs = limits_of(doc);
  ASSERT_EQ(vs.size(), 1u) << show(vs);
  EXPECT_EQ(vs[0].pointer, "/numerics/time_step/dt");
}

TEST(Admission, TheSettlingCountsAsSimulatedTimeAndSteps) {
  // 1 s at dt = 1e-4 s is 1e4 steps; a 999.5 s settling adds 9.995e6: past the 1e7 cap.
  auto doc = base();
  doc["numerics"]["initial_settling"] = {{"duration", 999.5}};
  auto vs = limits_of(doc);
  ASSERT_EQ(vs.size(), 1u) << show(vs);
  EXPECT_EQ(vs[0].rule, "server_step_limit");
  EXPECT_NE(vs[0].message.find("settling included"), std::string::npos) << vs[0].message;
  // 3000 s of settling with a coarse dt: within the step cap, past the 3600 s of simulated time.
  doc["numerics"]["time_step"] = {{"mode", "fixed"}, {"dt", 1.0}};
  doc["numerics"]["initial_settling"] = {{"duration", 3000.0}};
  doc["numerics"]["end_time"] = 700.0;
  doc["output"]["probe_interval"] = 10.0;
  vs = limits_of(doc);
  ASSERT_EQ(vs.size(), 1u) << show(vs);
  EXPECT_EQ(vs[0].rule, "server_time_limit");
  EXPECT_EQ(vs[0].pointer, "/numerics/initial_settling/duration");
}

TEST(Admission, NeighbourGridOverAVastDomainIsCapped) {
  auto doc = base();
  // 1700 particles in a 10 km tank: 634920 x 63 fluid-grid cells, 1.3e6 x 133 wall-grid cells
  doc["domain"]["max"] = {10000, 1};
  const auto vs = limits_of(doc);
  ASSERT_EQ(vs.size(), 1u) << show(vs);
  EXPECT_EQ(vs[0].pointer, "/domain");
  EXPECT_EQ(vs[0].rule, "server_grid_limit");
}

TEST(Admission, ParticleCountIsReportedAsAnEstimate) {
  auto doc = base();
  doc["spacing"] = 0.0005;  // 800 x 800 fluid + 2000 floor
  const auto vs = limits_of(doc);
  ASSERT_EQ(vs.size(), 1u) << show(vs);
  EXPECT_EQ(vs[0].pointer, "/bodies");
  EXPECT_NE(vs[0].message.find("about 642000 particles"), std::string::npos) << vs[0].message;
}

}  // namespace
