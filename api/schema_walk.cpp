#include "api/schema_walk.hpp"

#include <algorithm>

namespace liqsph::api::detail {

using nlohmann::json;

const json* SchemaWalker::resolve(const json* node) const {
  // Follow "$ref": "#/a/b" chains (bounded, in case of a cycle).
  for (int hops = 0; node && node->is_object() && hops < 16; ++hops) {
    auto ref = node->find("$ref");
    if (ref == node->end() || !ref->is_string()) return node;
    const std::string& target = ref->get_ref<const std::string&>();
    if (target.rfind("#", 0) != 0) return nullptr;
    try {
      node = &root_.at(json::json_pointer(target.substr(1)));
    } catch (const json::exception&) {
      return nullptr;
    }
  }
  return node;
}

bool SchemaWalker::if_matches(const json& condition, const json& value) {
  if (!condition.is_object()) return condition.is_boolean() && condition.get<bool>();
  for (const auto& [keyword, arg] : condition.items()) {
    if (keyword == "properties") {
      if (!value.is_object()) continue;  // "properties" ignores non-objects
      for (const auto& [name, sub] : arg.items()) {
        auto member = value.find(name);
        if (member == value.end()) continue;
        if (!sub.is_object()) return false;
        if (sub.contains("const") && *member != sub["const"]) return false;
        if (sub.contains("enum")) {
          const auto& options = sub["enum"];
          if (std::find(options.begin(), options.end(), *member) == options.end()) return false;
        }
        for (const auto& [k, unused] : sub.items()) {
          (void)unused;
          if (k != "const" && k != "enum" && k != "description") return false;
        }
      }
    } else if (keyword == "required") {
      if (!value.is_object()) continue;
      for (const auto& name : arg)
        if (!name.is_string() || !value.contains(name.get<std::string>())) return false;
    } else if (keyword != "description") {
      return false;  // not understood: do not claim a match
    }
  }
  return true;
}

bool SchemaWalker::value_has_type(const json& value, const json& type) {
  if (!type.is_string()) return false;
  const std::string t = type.get<std::string>();
  return (t == "object" && value.is_object()) || (t == "array" && value.is_array()) ||
         (t == "string" && value.is_string()) || (t == "number" && value.is_number()) ||
         (t == "integer" && value.is_number_integer()) || (t == "boolean" && value.is_boolean());
}

void SchemaWalker::expand(const json* node, const json& value, SchemaNodes& out,
                          int depth) const {
  node = resolve(node);
  if (!node || !node->is_object() || depth > 32) return;
  out.push_back(node);
  if (auto all = node->find("allOf"); all != node->end() && all->is_array())
    for (const auto& member : *all) expand(&member, value, out, depth + 1);
  // a oneOf/anyOf of typed branches ("auto" or an object, a number or an object): the
  // branch whose "type" the value has, so its members and keywords explain the violations
  for (const char* combiner : {"oneOf", "anyOf"})
    if (auto any = node->find(combiner); any != node->end() && any->is_array())
      for (const auto& b : *any)
        if (b.is_object() && b.contains("type") && value_has_type(value, b["type"])) expand(&b, value, out, depth + 1);
  if (auto cond = node->find("if"); cond != node->end()) {
    const char* branch = if_matches(*cond, value) ? "then" : "else";
    if (auto b = node->find(branch); b != node->end()) expand(&*b, value, out, depth + 1);
  }
}

SchemaNodes SchemaWalker::nodes_at(const json& doc, const std::vector<std::string>& tokens) const {
  SchemaNodes nodes;
  expand(&root_, doc, nodes, 0);
  const json* value = &doc;
  for (const auto& token : tokens) {
    SchemaNodes next;
    if (value->is_object()) {
      auto member = value->find(token);
      if (member == value->end()) return {};
      for (const json* n : nodes) {
        auto props = n->find("properties");
        if (props != n->end() && props->is_object() && props->contains(token)) {
          expand(&(*props)[token], *member, next, 0);
        } else if (auto extra = n->find("additionalProperties");
                   extra != n->end() && extra->is_object()) {
          expand(&*extra, *member, next, 0);
        }
      }
      value = &*member;
    } else if (value->is_array()) {
      std::size_t index = 0;
      try {
        index = std::stoul(token);
      } catch (const std::exception&) {
        return {};
      }
      if (index >= value->size()) return {};
      const json& item = (*value)[index];
      for (const json* n : nodes) {
        auto items = n->find("items");
        if (items == n->end()) continue;
        if (items->is_object()) expand(&*items, item, next, 0);
        if (items->is_array() && index < items->size()) expand(&(*items)[index], item, next, 0);
      }
      value = &item;
    } else {
      return {};
    }
    nodes = std::move(next);
  }
  return nodes;
}

const json* SchemaWalker::find_keyword(const SchemaNodes& nodes, const char* keyword) {
  for (const json* n : nodes)
    if (auto it = n->find(keyword); it != n->end()) return &*it;
  return nullptr;
}

namespace {
// The members a closed object schema (additionalProperties: false) names; nullopt if open.
std::optional<std::set<std::string>> closed_members(const json& n) {
  auto extra = n.find("additionalProperties");
  if (extra == n.end() || !extra->is_boolean() || extra->get<bool>()) return std::nullopt;
  std::set<std::string> here;
  if (auto props = n.find("properties"); props != n.end() && props->is_object())
    for (const auto& [name, unused] : props->items()) {
      (void)unused;
      here.insert(name);
    }
  return here;
}
}  // namespace

std::optional<std::set<std::string>> SchemaWalker::allowed_members(const SchemaNodes& nodes) {
  std::optional<std::set<std::string>> allowed = direct_members(nodes);
  if (allowed) return allowed;
  // A value whose object form is one branch of a oneOf/anyOf (yield_stress: a number, or an
  // object with its own closed member list): the members of the closed object branches.
  for (const json* n : nodes)
    for (const char* combiner : {"oneOf", "anyOf"}) {
      auto branches = n->find(combiner);
      if (branches == n->end() || !branches->is_array()) continue;
      for (const auto& b : *branches) {
        if (!b.is_object()) continue;
        auto here = closed_members(b);
        if (!here) continue;
        if (!allowed) allowed.emplace();
        allowed->insert(here->begin(), here->end());
      }
    }
  return allowed;
}

std::optional<std::set<std::string>> SchemaWalker::direct_members(const SchemaNodes& nodes) {
  // Every closed node must allow a member (allOf-like intersection of the nodes here).
  std::optional<std::set<std::string>> allowed;
  for (const json* n : nodes) {
    auto here = closed_members(*n);
    if (!here) continue;
    if (!allowed) {
      allowed = std::move(here);
    } else {
      std::set<std::string> both;
      std::set_intersection(allowed->begin(), allowed->end(), here->begin(), here->end(),
                            std::inserter(both, both.begin()));
      allowed = std::move(both);
    }
  }
  return allowed;
}

}  // namespace liqsph::api::detail
