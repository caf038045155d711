// The embedded schema is the one in schemas/, and it documents every member.
#include <fstream>
#include <functional>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "api/case_parser.hpp"
#include "api/json_pointer.hpp"
#include "api/registry_schema.hpp"
#include "api/validation_error.hpp"
#include "api/study_spec.hpp"
#include "core/sim/probe_types.hpp"

namespace {

using nlohmann::json;

std::string schema_file_text() {
  std::ifstream in(std::string(LIQSPH_SOURCE_DIR) + "/schemas/case.schema.json");
  EXPECT_TRUE(in.good());
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Calls f(node, path) for every object node of the schema.
void visit(const json& node, const std::string& path,
           const std::function<void(const json&, const std::string&)>& f) {
  if (node.is_object()) {
    f(node, path);
    for (const auto& [key, child] : node.items())
      visit(child, liqsph::api::detail::child_pointer(path, key), f);
  } else if (node.is_array()) {
    for (std::size_t i = 0; i < node.size(); ++i)
      visit(node[i], liqsph::api::detail::child_pointer(path, i), f);
  }
}

bool has(const std::string& text, const char* what) { return text.find(what) != std::string::npos; }

// The embedded schema is the file in schemas/ completed with the rheology models' members
// (api/registry_schema.hpp): everything the file says, the library says too.
TEST(SchemaText, EmbeddedMatchesSourceTree) {
  auto file = nlohmann::ordered_json::parse(schema_file_text());
  liqsph::api::detail::complete_schema_from_registries(file);
  EXPECT_EQ(liqsph::api::case_schema_text(), file.dump(2));
  EXPECT_FALSE(std::string(liqsph::api::case_schema_source_dir()).empty());
}

TEST(SchemaText, IsDraft07) {
  const json schema = json::parse(liqsph::api::case_schema_text());
  EXPECT_EQ(schema.at("$schema"), "http://json-schema.org/draft-07/schema#");
}

TEST(SchemaText, ObjectsRefuseUnknownMembers) {
  const json schema = json::parse(liqsph::api::case_schema_text());
  int objects = 0;
  visit(schema, "", [&](const json& node, const std::string& path) {
    const bool object_schema = node.contains("properties") ||
                               (node.contains("type") && node["type"] == "object");
    if (!object_schema || has(path, "/if")) return;
    ++objects;
    ASSERT_TRUE(node.contains("additionalProperties")) << path;
    const json& extra = node["additionalProperties"];
    EXPECT_TRUE(extra == false || extra.is_object()) << path;  // object: the materials map
  });
  EXPECT_GT(objects, 15);
}

TEST(SchemaText, EveryMemberStatesUnitAndDefault) {
  const json schema = json::parse(liqsph::api::case_schema_text());
  int members = 0;
  visit(schema, "", [&](const json& node, const std::string& path) {
    if (!node.contains("properties") || has(path, "/if")) return;
    for (const auto& [name, sub] : node["properties"].items()) {
      const std::string where = path + "/properties/" + name;
      if (sub.is_boolean()) {  // conditional branches only list which members apply
        EXPECT_TRUE(has(path, "/then")) << where;
        continue;
      }
      ++members;
      ASSERT_TRUE(sub.contains("description")) << where;
      const std::string d = sub["description"].get<std::string>();
      EXPECT_TRUE(has(d, "Default") || has(d, "Required") || has(d, "default")) << where << ": " << d;
      const bool section = sub.contains("type") && (sub["type"] == "object" ||
                                                    (sub["type"] == "array" && !sub.contains("$ref") &&
                                                     sub.contains("items") && sub["items"].contains("$ref")));
      if (!section) {
        EXPECT_TRUE(has(d, "Unit")) << where << ": " << d;
      }
    }
  });
  EXPECT_GT(members, 60);
}

TEST(SchemaText, FieldNamesAreNotAnEnum) {
  // Field names are checked against liqsph::available_fields() in C++ (the list grows).
  const json schema = json::parse(liqsph::api::case_schema_text());
  const json& list = schema.at("definitions").at("field_list");
  EXPECT_FALSE(list.at("items").contains("enum"));
}

}  // namespace

// A case's default study quantities are checked by the case schema with the study schema's
// own definition: the two copies are one definition.
TEST(SchemaText, TheCaseAndStudySchemasShareTheQuantityDefinition) {
  const json c = json::parse(liqsph::api::case_schema_text());
  const json s = json::parse(liqsph::api::study_schema_text());
  EXPECT_EQ(c.at("definitions").at("quantity"), s.at("definitions").at("quantity"));
}

// Each probe type's numeric members come from its block (core/sim/probe_types.cpp): the schema
// lists them, with the bounds, in the clause of that type only, and the mapping fills their
// defaults.
TEST(SchemaText, ProbeTypesCarryTheirParameterBlocks) {
  const json schema = json::parse(liqsph::api::case_schema_text());
  const json& probe = schema["definitions"]["probe"];
  ASSERT_EQ(probe["properties"]["type"]["enum"].size(), liqsph::probe_types().size());
  for (const auto& type : liqsph::probe_types())
    for (const auto& p : type.parameters) {
      const std::string name(p.name);
      EXPECT_EQ(probe["properties"][name]["maximum"].get<double>(), p.maximum) << name;
      EXPECT_EQ(probe["properties"][name]["type"], p.integer ? "integer" : "number") << name;
      for (const json& clause : probe["allOf"])
        EXPECT_EQ(clause["then"]["properties"].contains(name), clause["if"]["properties"]["type"]["const"] == type.name)
            << name << " in " << clause["if"].dump();
    }
}

TEST(SchemaText, AProbeTypeRefusesAnotherTypesMember) {
  std::ifstream in(std::string(LIQSPH_SOURCE_DIR) + "/cases/dam-break.json");
  std::stringstream ss;
  ss << in.rdbuf();
  json doc = json::parse(ss.str());
  doc["probes"] = json::array({{{"name", "front"}, {"type", "surge_front"}, {"samples", 10}}});
  try {
    liqsph::api::parse_case(doc.dump());
    ADD_FAILURE() << "a surge_front probe with samples was accepted";
  } catch (const liqsph::api::ValidationError& e) {
    ASSERT_FALSE(e.violations().empty());
    EXPECT_EQ(e.violations()[0].pointer, "/probes/0/samples");
  }
}
