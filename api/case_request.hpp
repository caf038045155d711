#pragma once
// A case asked for by name (issue 11 §2): {"case": "lateral-spreading-case1", "patch": {...}}
// names a shipped case and changes it with a JSON Merge Patch (RFC 7396: an object merges
// member by member, null deletes, anything else replaces), e.g.
//   {"case": "dam-break", "patch": {"numerics": {"end_time": 0.3}}}
// Any other document is the case itself. The same for POST /jobs, POST /estimate, the OGC
// execute request and `liqsph run NAME --set numerics.end_time=0.3`.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace liqsph::api {

// A shipped case by name -> its JSON; nullopt for an unknown name.
using ShippedCases = std::function<std::optional<nlohmann::json>(const std::string& name)>;

// True for {"case": "<name>"} with at most a "patch" beside it.
bool is_case_by_name(const nlohmann::json& doc);

// The case a request names: the shipped case with its patch applied, or `doc` itself.
// Throws ValidationError: an unknown name (/case), a patch that is not an object (/patch), a
// member other than case and patch.
nlohmann::json resolve_case_request(const nlohmann::json& doc, const ShippedCases& shipped);

// `--set numerics.end_time=0.3` -> {"numerics": {"end_time": 0.3}}, merged into `patch`. The
// value is JSON when it parses as JSON (0.3, true, [1, 2], {"a": 1}, "text"), else the text
// itself. Throws ValidationError for a setting without '=' or with an empty name.
void add_setting(nlohmann::json& patch, const std::string& setting);

}  // namespace liqsph::api
