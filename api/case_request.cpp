#include "api/case_request.hpp"

#include <cmath>
#include <cstdlib>

#include "api/validation_error.hpp"

namespace liqsph::api {

using nlohmann::json;

bool is_case_by_name(const json& doc) {
  if (!doc.is_object() || !doc.contains("case") || !doc["case"].is_string()) return false;
  for (const auto& [key, value] : doc.items())
    if (key != "case" && key != "patch") return false;
  return true;
}

json resolve_case_request(const json& doc, const ShippedCases& shipped) {
  if (!doc.is_object() || !doc.contains("case")) return doc;  // an inline case has no 'case' member
  if (!doc["case"].is_string())
    throw ValidationError({{"/case", "type",
                            "a shipped case is named by a string, e.g. {\"case\": \"dam-break\"} (GET /cases lists "
                            "them); an inline case is sent as the case's own members, with no 'case'"}});
  std::vector<Violation> problems;
  for (const auto& [key, value] : doc.items())
    if (key != "case" && key != "patch")
      problems.push_back({"/" + key, "additional",
                          "a case by name takes only 'case' and 'patch' (a JSON Merge Patch, RFC 7396), not '" + key + "'"});
  if (doc.contains("patch") && !doc["patch"].is_object())
    problems.push_back({"/patch", "type", "the patch is a JSON Merge Patch object, e.g. {\"numerics\": {\"end_time\": 0.3}}"});
  const std::string name = doc["case"].get<std::string>();
  std::optional<json> base = shipped ? shipped(name) : std::nullopt;
  if (!base) problems.push_back({"/case", "reference", "no shipped case is called '" + name + "' (GET /cases lists them)"});
  if (!problems.empty()) throw ValidationError(std::move(problems));
  if (doc.contains("patch")) base->merge_patch(doc["patch"]);
  return *base;
}

void add_setting(json& patch, const std::string& setting) {
  const auto eq = setting.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ValidationError({{"", "setting", "'" + setting + "' is not NAME=VALUE (e.g. numerics.end_time=0.3)"}});
  const std::string path = setting.substr(0, eq), text = setting.substr(eq + 1);
  if (path.find('/') != std::string::npos && path.find('.') == std::string::npos)
    throw ValidationError({{"", "setting", "'" + path + "': members are named with '.' (numerics.end_time), not '/'"}});
  json value = json::parse(text, nullptr, false);
  if (value.is_discarded()) {
    // a number no double holds (1e400) would otherwise go in as text, and be refused as a string
    char* end = nullptr;
    const double number = std::strtod(text.c_str(), &end);
    if (!text.empty() && end == text.c_str() + text.size() && std::isinf(number) &&
        text.find_first_of("iInN") == std::string::npos)  // not 'inf', which is text
      throw ValidationError({{"", "setting", "'" + setting + "': " + text + " is beyond the range of a double"}});
    value = text;
  }
  json* at = &patch;
  std::size_t start = 0;
  for (;;) {
    const auto dot = path.find('.', start);
    const std::string key = path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (key.empty()) throw ValidationError({{"", "setting", "'" + path + "' has an empty member name"}});
    if (!at->is_object()) *at = json::object();
    if (dot == std::string::npos) {
      (*at)[key] = value;
      return;
    }
    at = &(*at)[key];
    start = dot + 1;
  }
}

}  // namespace liqsph::api
