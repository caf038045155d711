#include "api/schema_validator.hpp"

#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <tuple>
#include <utility>

// GCC 12 reports a false -Wrestrict (GCC bug 105329) inside valijson's JSON pointer code.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wrestrict"
#endif
#include <valijson/adapters/nlohmann_json_adapter.hpp>
#include <valijson/schema.hpp>
#include <valijson/schema_parser.hpp>
#include <valijson/validation_results.hpp>
#include <valijson/validator.hpp>
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

#include "api/json_pointer.hpp"
#include "api/case_parser.hpp"
#include "api/schema_walk.hpp"

namespace liqsph::api::detail {

using nlohmann::json;

namespace {

// valijson context {"<root>", "[bodies]", "[0]"} -> reference tokens {"bodies", "0"}.
std::vector<std::string> context_tokens(const std::vector<std::string>& context) {
  std::vector<std::string> tokens;
  for (const auto& c : context) {
    if (c == "<root>") continue;
    if (c.size() >= 2 && c.front() == '[' && c.back() == ']')
      tokens.push_back(c.substr(1, c.size() - 2));
    else
      tokens.push_back(c);
  }
  return tokens;
}

bool starts_with(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }

// Errors that only report that something below failed; the failure itself is reported too.
bool is_wrapper(const std::string& d) {
  return starts_with(d, "Failed to validate item #") ||
         starts_with(d, "Failed to validate against schema associated with property name") ||
         starts_with(d, "Failed to validate against schema associated with pattern") ||
         starts_with(d, "Failed to validate against additional properties schema") ||
         starts_with(d, "Failed to validate against a conditional schema") ||
         starts_with(d, "Failed to validate against dependent schema") ||
         starts_with(d, "Failed to validate against child schema #") ||
         starts_with(d, "Cannot validate item #");
}

// The keyword behind a valijson description (ordered: longer prefixes first).
std::string rule_of(const std::string& d) {
  static const std::vector<std::pair<const char*, const char*>> table = {
      {"Value type not permitted", "type"},
      {"Missing required property", "required"},
      {"Object contains a property that could not be validated", "additionalProperties"},
      {"Expected number greater than or equal to", "minimum"},
      {"Expected number greater than", "exclusiveMinimum"},
      {"Expected number less than or equal to", "maximum"},
      {"Expected number less than", "exclusiveMaximum"},
      {"Array should contain no fewer than", "minItems"},
      {"Array should contain no more than", "maxItems"},
      {"Array contains more items than allowed", "additionalItems"},
      {"String should be no fewer than", "minLength"},
      {"String should be no more than", "maxLength"},
      {"Object should have no fewer than", "minProperties"},
      {"Object should have no more than", "maxProperties"},
      {"Failed to match against any enum values", "enum"},
      {"Failed to match expected value set by 'const'", "const"},
      {"Failed to validate against any child schemas allowed by oneOf", "oneOf"},
      {"Failed to validate against exactly one child schema", "oneOf"},
      {"Failed to validate against any schemas allowed by anyOf", "anyOf"},
      {"Target should not validate against schema specified in 'not'", "not"},
      {"Failed to match regex", "pattern"},
      {"Elements at indexes", "uniqueItems"},
      {"Value should be a multiple of", "multipleOf"},
      {"Failed to any values against subschema in 'contains'", "contains"},
      {"Missing dependency", "dependencies"},
  };
  for (const auto& [prefix, rule] : table)
    if (starts_with(d, prefix)) return rule;
  return "schema";
}

// Text between the first pair of single quotes, e.g. the property of "Missing required
// property 'name'."
std::string quoted(const std::string& d) {
  auto a = d.find('\'');
  if (a == std::string::npos) return {};
  auto b = d.rfind('\'');
  return b > a ? d.substr(a + 1, b - a - 1) : std::string();
}

std::string member_named_last(const std::string& d) {
  static const std::string kMarker = "constraints: '";
  const auto a = d.find(kMarker);
  if (a == std::string::npos) return quoted(d);
  auto name = d.substr(a + kMarker.size());
  if (name.ends_with("'.")) name.resize(name.size() - 2);
  else if (name.ends_with("'")) name.pop_back();
  return name;
}

std::string show(const json& v) {
  std::string s = v.dump();
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}

std::string join_quoted(const std::vector<std::string>& names, const char* sep) {
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) out += (i ? sep : "") + ("'" + names[i] + "'");
  return out;
}

// Members named by the "required" lists of the branches of a oneOf/anyOf.
std::vector<std::string> branch_members(const json* branches) {
  std::vector<std::string> names;
  if (!branches || !branches->is_array()) return names;
  for (const auto& b : *branches)
    if (b.is_object() && b.contains("required"))
      for (const auto& n : b["required"])
        if (n.is_string()) names.push_back(n.get<std::string>());
  return names;
}

std::string type_name(const json& v) {
  if (v.is_number_integer()) return "integer";
  return v.type_name();
}

class Translator {
 public:
  Translator(const json& schema, const json& doc) : walker_(schema), doc_(doc) {}

  void add(const valijson::ValidationResults::Error& e) {
    const std::string& d = e.description;
    if (is_wrapper(d)) return;
    auto tokens = context_tokens(e.context);
    std::string pointer = make_pointer(tokens);
    std::string rule = rule_of(d);
    const json* value = locate(tokens);
    SchemaNodes nodes = walker_.nodes_at(doc_, tokens);

    // A oneOf of typed branches ("off" or an object): the walker took the branch of the
    // value's type, so a violation of another branch is not this value's. With no branch
    // of its type, one message lists what the member may be.
    if (const json* any = typed_branches(nodes); any && value) {
      if (const json* t = SchemaWalker::find_keyword(nodes, "type"); t && SchemaWalker::value_has_type(*value, *t)) {
        if (rule == "type" || rule == "oneOf" || rule == "anyOf") return;
        if ((rule == "enum" || rule == "const") && !SchemaWalker::find_keyword(nodes, rule.c_str())) return;
      } else {
        if (rule == "enum" || rule == "const" || rule == "oneOf" || rule == "anyOf") return;
        if (rule == "type") return push(pointer, "type", "must be " + alternatives(*any) + " (got " + show(*value) + ")");
      }
    }
    // oneOf/anyOf/not here only combine "required" lists, which say nothing about a value
    // that is not an object; its "type" violation is reported instead.
    if ((rule == "oneOf" || rule == "anyOf" || rule == "not") && !(value && value->is_object()))
      return;
    if (rule == "additionalProperties") return unknown_members(pointer, d, value, nodes);
    if (rule == "oneOf" || rule == "anyOf") fold_branches(pointer, rule, nodes);
    push(pointer, rule, explain(rule, d, value, nodes));
  }

  std::vector<Violation> take() { return std::move(out_); }

 private:
  const json* locate(const std::vector<std::string>& tokens) const {
    try {
      return &doc_.at(json::json_pointer(make_pointer(tokens)));
    } catch (const json::exception&) {
      return nullptr;
    }
  }

  void push(const std::string& pointer, const std::string& rule, const std::string& message) {
    if (!seen_.insert({pointer, rule, message}).second) return;
    out_.push_back({pointer, rule, message});
    raw_required_.push_back(rule == "required");
  }

  // One violation per unknown member, at the member itself.
  void unknown_members(const std::string& pointer, const std::string& d, const json* value,
                       const SchemaNodes& nodes) {
    auto allowed = SchemaWalker::allowed_members(nodes);
    std::vector<std::string> unknown;
    if (allowed && value && value->is_object()) {
      for (const auto& [name, unused] : value->items()) {
        (void)unused;
        if (!allowed->count(name)) unknown.push_back(name);
      }
    }
    // valijson names the member last: "... 'properties' or 'additionalProperties'
    // constraints: 'name'." (a name may hold quotes itself, so from the known prefix on).
    if (unknown.empty()) unknown.push_back(member_named_last(d));
    std::string hint;
    if (allowed) hint = allowed->empty() ? " (no members allowed here)"
                                         : " (allowed here: " +
                                               join_quoted({allowed->begin(), allowed->end()}, ", ") +
                                               ")";
    for (const auto& name : unknown)
      push(child_pointer(pointer, name), "additionalProperties",
           "unknown member '" + name + "'" + hint);
  }

  // The oneOf/anyOf at these nodes whose branches all name a "type", or nullptr.
  static const json* typed_branches(const SchemaNodes& nodes) {
    for (const json* n : nodes)
      for (const char* combiner : {"oneOf", "anyOf"}) {
        auto it = n->find(combiner);
        if (it == n->end() || !it->is_array() || it->empty()) continue;
        if (std::all_of(it->begin(), it->end(), [](const json& b) { return b.is_object() && b.contains("type"); }))
          return &*it;
      }
    return nullptr;
  }

  // "'auto', 'off' or an object": what the branches allow, in their order.
  static std::string alternatives(const json& branches) {
    std::vector<std::string> alts;
    for (const auto& b : branches) {
      if (b.contains("enum"))
        for (const auto& e : b["enum"]) alts.push_back(show(e));
      else if (b.contains("const"))
        alts.push_back(show(b["const"]));
      else
        alts.push_back(std::string(b["type"] == "object" || b["type"] == "array" || b["type"] == "integer" ? "an " : "a ") +
                       b["type"].get<std::string>());
    }
    std::string out;
    for (std::size_t i = 0; i < alts.size(); ++i) out += (i == 0 ? "" : i + 1 == alts.size() ? " or " : ", ") + alts[i];
    return out;
  }

  // valijson reports "Missing required property 'box'" for every failed branch of a oneOf
  // just before the oneOf error itself; those belong to the oneOf violation.
  void fold_branches(const std::string& pointer, const std::string& rule,
                     const SchemaNodes& nodes) {
    auto members = branch_members(SchemaWalker::find_keyword(nodes, rule.c_str()));
    std::set<std::string> names(members.begin(), members.end());
    while (!out_.empty() && raw_required_.back() && out_.back().pointer == pointer) {
      const std::string& m = out_.back().message;
      auto q = quoted(m);
      if (!names.count(q)) break;
      seen_.erase({out_.back().pointer, out_.back().rule, m});
      out_.pop_back();
      raw_required_.pop_back();
    }
  }

  // A keyword inside a oneOf/anyOf branch (yield_stress: a number with a maximum, or an
  // object): the branch whose "type" the value has.
  static const json* branch_keyword(const SchemaNodes& nodes, const std::string& rule, const json* value) {
    if (!value) return nullptr;
    for (const json* n : nodes)
      for (const char* combiner : {"oneOf", "anyOf"}) {
        if (!n->is_object() || !n->contains(combiner) || !(*n)[combiner].is_array()) continue;
        for (const auto& b : (*n)[combiner]) {
          if (!b.is_object() || !b.contains(rule) || !b.contains("type")) continue;
          const std::string t = b["type"].is_string() ? b["type"].get<std::string>() : "";
          if ((t == "number" && value->is_number()) || (t == "integer" && value->is_number_integer()) ||
              (t == "array" && value->is_array()) || (t == "string" && value->is_string()))
            return &b[rule];
        }
      }
    return nullptr;
  }

  std::string explain(const std::string& rule, const std::string& d, const json* value,
                      const SchemaNodes& nodes) const {
    const json* arg = SchemaWalker::find_keyword(nodes, rule.c_str());
    if (!arg) arg = branch_keyword(nodes, rule, value);
    const std::string got = value ? " (got " + show(*value) + ")" : std::string();
    if (rule == "required") return "missing required member '" + quoted(d) + "'";
    if (rule == "type" && arg && value)
      return "must be of type " + show(*arg) + ", not " + type_name(*value) + " " + show(*value);
    if (arg && arg->is_number()) {
      if (rule == "minimum") return "must be >= " + show(*arg) + got;
      if (rule == "exclusiveMinimum") return "must be > " + show(*arg) + got;
      if (rule == "maximum") return "must be <= " + show(*arg) + got;
      if (rule == "exclusiveMaximum") return "must be < " + show(*arg) + got;
      const std::string count = value && (value->is_array() || value->is_object())
                                    ? " (got " + std::to_string(value->size()) + ")"
                                    : got;
      if (rule == "minItems") return "needs at least " + show(*arg) + " items" + count;
      if (rule == "maxItems") return "allows at most " + show(*arg) + " items" + count;
      if (rule == "minProperties") return "needs at least " + show(*arg) + (*arg == 1 ? " member" : " members") + count;
      if (rule == "minLength")
        return *arg == 1 ? "must not be empty" : "needs at least " + show(*arg) + " characters" + got;
    }
    if (rule == "enum" && arg) return "must be one of " + show_list(*arg) + got;
    if (rule == "const" && arg) return "must be " + show(*arg) + got;
    if (rule == "uniqueItems") return "items must be unique" + got;
    if (rule == "oneOf" || rule == "anyOf") {
      auto members = branch_members(arg);
      if (!members.empty() && value && value->is_object()) {
        std::vector<std::string> present;
        for (const auto& m : members)
          if (value->contains(m)) present.push_back(m);
        const std::string options = join_quoted(members, ", ");
        if (present.empty()) return "needs exactly one of " + options + " (none given)";
        return "needs exactly one of " + options + " (given: " + join_quoted(present, ", ") + ")";
      }
    }
    if (rule == "not" && arg && arg->is_object() && arg->contains("required"))
      return "members " + join_quoted((*arg)["required"].get<std::vector<std::string>>(), " and ") +
             " are mutually exclusive";
    return d;
  }

  static std::string show_list(const json& options) {
    std::string out;
    for (std::size_t i = 0; i < options.size(); ++i) out += (i ? ", " : "") + options[i].dump();
    return out;
  }

  SchemaWalker walker_;
  const json& doc_;
  std::vector<Violation> out_;
  std::vector<bool> raw_required_;  // out_[i] came from a "Missing required" error
  std::set<std::tuple<std::string, std::string, std::string>> seen_;
};

}  // namespace

const json& case_schema_json() {
  static const json schema = json::parse(case_schema_text());
  return schema;
}

namespace {

const valijson::Schema& compiled(const json& schema_doc) {
  // one compiled copy per schema document (they live for the program), shared read-only
  static std::mutex lock;
  static std::map<const json*, std::unique_ptr<valijson::Schema>> cache;
  std::lock_guard<std::mutex> guard(lock);
  auto& slot = cache[&schema_doc];
  if (!slot) {
    slot = std::make_unique<valijson::Schema>();
    valijson::SchemaParser parser(valijson::SchemaParser::kDraft7);
    valijson::adapters::NlohmannJsonAdapter schema_adapter(schema_doc);
    parser.populateSchema(schema_adapter, *slot);
  }
  return *slot;
}

std::vector<Violation> validate_against(const json& schema_doc, const json& doc, const char* what) {
  const valijson::Schema& schema = compiled(schema_doc);
  valijson::Validator validator(valijson::Validator::kStrongTypes);
  valijson::ValidationResults results;
  valijson::adapters::NlohmannJsonAdapter target(doc);
  if (validator.validate(schema, target, &results)) return {};

  Translator translator(schema_doc, doc);
  valijson::ValidationResults::Error error;
  while (results.popError(error)) translator.add(error);
  auto violations = translator.take();
  if (violations.empty())  // should not happen; never let an invalid document through silently
    violations.push_back({"", "schema", std::string("document does not conform to the ") + what + " schema"});
  return violations;
}

}  // namespace

std::vector<Violation> validate_case_schema(const json& doc) { return validate_against(case_schema_json(), doc, "case"); }

const json& study_schema_json() {
  static const json schema = json::parse(embedded_study_schema());
  return schema;
}

std::vector<Violation> validate_study_schema(const json& doc) {
  return validate_against(study_schema_json(), doc, "study");
}

// The case schema's definitions, entered at definitions/site: one definition of the block
// for a case and for the estimator endpoint.
const json& site_schema_json() {
  static const json schema = [] {
    json s = {{"$schema", "http://json-schema.org/draft-07/schema#"}, {"$ref", "#/definitions/site"}};
    s["definitions"] = case_schema_json().at("definitions");
    return s;
  }();
  return schema;
}

std::vector<Violation> validate_site_schema(const json& doc) { return validate_against(site_schema_json(), doc, "site"); }

}  // namespace liqsph::api::detail
