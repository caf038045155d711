// Issue 8: lists whose items must be unique are checked by the parser with a set (valijson's
// uniqueItems compares every pair, about cubic in time: 1200 field names held an HTTP thread
// for a minute), field lists are capped by the schema, and probe names HDF5 cannot store
// (they become the groups /probes/<name>) are refused at validation, not at run time.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "api/case_parser.hpp"
#include "case_fixtures.hpp"

namespace {

using liqsph::api::ValidationError;
using liqsph::api::Violation;
using nlohmann::json;

json base() { return apitest::minimal_case(); }
using apitest::show;
using apitest::violations;

const Violation* find(const std::vector<Violation>& vs, const std::string& pointer, const std::string& rule) {
  for (const auto& v : vs)
    if (v.pointer == pointer && v.rule == rule) return &v;
  return nullptr;
}

TEST(UniqueItems, DuplicateSnapshotFieldReportedAtTheRepeat) {
  auto doc = base();
  doc["output"]["snapshot_fields"] = {"velocity", "density", "velocity", "velocity"};
  const auto vs = violations(doc);
  ASSERT_EQ(vs.size(), 2u) << show(vs);
  const Violation* v = find(vs, "/output/snapshot_fields/2", "uniqueItems");
  ASSERT_NE(v, nullptr) << show(vs);
  EXPECT_NE(v->message.find("/output/snapshot_fields/0"), std::string::npos) << v->message;
  EXPECT_NE(find(vs, "/output/snapshot_fields/3", "uniqueItems"), nullptr) << show(vs);
}

TEST(UniqueItems, DuplicateProbeFieldAndPeriodicAxis) {
  auto doc = base();
  doc["probes"][0]["fields"] = {"pressure", "pressure"};
  doc["domain"]["periodic"] = {"x", "x"};
  const auto vs = violations(doc);
  EXPECT_NE(find(vs, "/probes/0/fields/1", "uniqueItems"), nullptr) << show(vs);
  EXPECT_NE(find(vs, "/domain/periodic/1", "uniqueItems"), nullptr) << show(vs);
}

TEST(UniqueItems, DistinctItemsPass) {
  auto doc = base();
  doc["output"]["snapshot_fields"] = {"velocity", "density", "pressure"};
  doc["probes"][0]["fields"] = {"velocity", "pressure"};
  EXPECT_TRUE(violations(doc).empty()) << show(violations(doc));
}

// The 15 KB body of the report: refused by the list's size, before any pairwise work.
TEST(UniqueItems, LongFieldListsAreRefusedByTheirLength) {
  auto doc = base();
  doc["output"]["snapshot_fields"] = std::vector<std::string>(1200, "velocity");
  doc["probes"][0]["fields"] = std::vector<std::string>(1200, "velocity");
  const auto vs = violations(doc);
  EXPECT_NE(find(vs, "/output/snapshot_fields", "maxItems"), nullptr) << show(vs);
  EXPECT_NE(find(vs, "/probes/0/fields", "maxItems"), nullptr) << show(vs);
}

// The schema must not say uniqueItems anywhere: valijson's check is the super-linear one.
TEST(UniqueItems, SchemaLeavesItToTheParser) {
  EXPECT_EQ(liqsph::api::case_schema_text().find("uniqueItems"), std::string::npos);
}

TEST(ProbeNames, NamesHdf5CannotStoreAreRefusedAtTheName) {
  for (const std::string& name : std::vector<std::string>{"a/b", "/", ".", "..", std::string("x\0a", 3)}) {
    auto doc = base();
    doc["probes"][0]["name"] = name;
    const auto vs = violations(doc);
    ASSERT_EQ(vs.size(), 1u) << json(name).dump() << show(vs);
    EXPECT_EQ(vs[0].pointer, "/probes/0/name") << json(name).dump();
    EXPECT_EQ(vs[0].rule, "hdf5_name") << json(name).dump();
    EXPECT_NE(vs[0].message.find("HDF5"), std::string::npos) << vs[0].message;
  }
}

// Distinct as strings, one name ("x") to HDF5: both are refused, each at its own pointer.
TEST(ProbeNames, NulNamesThatWouldCollideAreBothRefused) {
  auto doc = base();
  doc["probes"] = json::array({{{"name", std::string("x\0a", 3)}, {"type", "surge_front"}},
                               {{"name", std::string("x\0b", 3)}, {"type", "surge_front"}}});
  const auto vs = violations(doc);
  const Violation* first = find(vs, "/probes/0/name", "hdf5_name");
  ASSERT_NE(first, nullptr) << show(vs);
  EXPECT_NE(first->message.find("NUL"), std::string::npos) << first->message;
  EXPECT_NE(find(vs, "/probes/1/name", "hdf5_name"), nullptr) << show(vs);
}

TEST(ProbeNames, OrdinaryNamesWithDotsAndSpacesPass) {
  auto doc = base();
  doc["probes"][0]["name"] = "gauge 1.5 m ...";
  EXPECT_TRUE(violations(doc).empty()) << show(violations(doc));
}

}  // namespace
