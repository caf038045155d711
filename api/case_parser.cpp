#include "api/case_parser.hpp"

#include "api/case_mapping.hpp"
#include "api/json_parse.hpp"
#include "api/registry_schema.hpp"
#include "api/schema_validator.hpp"
#include "api/advisories.hpp"
#include "api/semantic_checks.hpp"

#ifndef LIQSPH_SCHEMA_DIR
#define LIQSPH_SCHEMA_DIR "schemas"
#endif

namespace liqsph::api {

using nlohmann::json;

namespace {

// Material names in the order of the file (nlohmann::json sorts object members).
std::vector<std::string> material_order(const std::string& text) {
  std::vector<std::string> names;
  try {
    const auto ordered = nlohmann::ordered_json::parse(text);
    auto it = ordered.find("materials");
    if (it != ordered.end() && it->is_object())
      for (const auto& [name, unused] : it->items()) {
        (void)unused;
        names.push_back(name);
      }
  } catch (const nlohmann::ordered_json::exception&) {
    names.clear();
  }
  return names;
}

CaseSpec parse_document(const json& doc, std::string source, const std::vector<std::string>& order) {
  if (auto violations = detail::validate_case_schema(doc); !violations.empty())
    throw ValidationError(std::move(violations));
  CaseSpec spec = detail::map_case(doc, order);
  if (auto violations = detail::semantic_checks(doc, spec); !violations.empty())
    throw ValidationError(std::move(violations));
  spec.source_json = std::move(source);
  spec.advisories = detail::advisories(spec);
  for (auto& note : detail::document_advisories(doc)) spec.advisories.push_back(std::move(note));
  return spec;
}

}  // namespace

CaseSpec parse_case(const std::string& json_text) {
  const json doc = parse_json_text(json_text, kMaxDocumentDepth, "a case nests about 8");
  return parse_document(doc, json_text, material_order(json_text));
}

CaseSpec parse_case(const json& doc) { return parse_document(doc, doc.dump(), {}); }

std::vector<Violation> schema_violations(const json& doc) {
  return detail::validate_case_schema(doc);
}

const std::string& case_schema_text() {
  // the file as written, completed with what core/rheology's models declare
  static const std::string text = [] {
    auto schema = nlohmann::ordered_json::parse(detail::embedded_case_schema());
    detail::complete_schema_from_registries(schema);
    return schema.dump(2);
  }();
  return text;
}

const char* case_schema_source_dir() { return LIQSPH_SCHEMA_DIR; }

}  // namespace liqsph::api
