#pragma once
// Finds the schema nodes that apply to one location of a document, so that schema errors
// can be explained with the schema's own numbers and member lists (internal to liqsph_api).
//
// Understood: $ref to "#/...", properties, additionalProperties (schema), items, allOf, and
// if/then/else whose "if" tests members with const/enum or lists required members. That
// covers schemas/case.schema.json; anything else is simply not followed.
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace liqsph::api::detail {

using SchemaNodes = std::vector<const nlohmann::json*>;

class SchemaWalker {
 public:
  explicit SchemaWalker(const nlohmann::json& schema) : root_(schema) {}

  // Nodes for the value at `tokens` (reference tokens, unescaped) in `doc`. Empty when the
  // location does not exist or the schema does not describe it.
  SchemaNodes nodes_at(const nlohmann::json& doc, const std::vector<std::string>& tokens) const;

  // Whether `value` is of the JSON Schema type named by `type` (a string).
  static bool value_has_type(const nlohmann::json& value, const nlohmann::json& type);

  // First node that has `keyword`, or nullptr.
  static const nlohmann::json* find_keyword(const SchemaNodes& nodes, const char* keyword);

  // Members an object may have: the intersection of the "properties" of every node that
  // sets additionalProperties to false; nullopt when no node restricts the members.
  static std::optional<std::set<std::string>> allowed_members(const SchemaNodes& nodes);
  // Only the nodes' own closed member lists (no oneOf/anyOf branches).
  static std::optional<std::set<std::string>> direct_members(const SchemaNodes& nodes);

 private:
  const nlohmann::json* resolve(const nlohmann::json* node) const;
  void expand(const nlohmann::json* node, const nlohmann::json& value, SchemaNodes& out,
              int depth) const;
  static bool if_matches(const nlohmann::json& condition, const nlohmann::json& value);

  const nlohmann::json& root_;
};

}  // namespace liqsph::api::detail
