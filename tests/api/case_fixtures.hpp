#pragma once
// What the parser tests share: a minimal valid 2D case (a 40 x 40 water column on a floor,
// one line probe, 10^4 fixed steps) to break one member of, and the violations a document
// gets, printable for a failure message.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "api/case_parser.hpp"
#include "api/validation_error.hpp"

namespace apitest {

inline nlohmann::json minimal_case() {
  return nlohmann::json::parse(R"({
    "name": "base", "spacing": 0.01,
    "domain": {"min": [0, 0], "max": [1, 1]},
    "materials": {"water": {"density": 1000, "sound_speed": 20}},
    "bodies": [
      {"name": "column", "kind": "fluid", "material": "water", "box": {"min": [0, 0], "max": [0.4, 0.4]}},
      {"name": "floor", "kind": "wall", "polyline": {"points": [[0, 0], [1, 0]]}}
    ],
    "physics": {"gravity": [0, -9.81]},
    "numerics": {"end_time": 1.0, "time_step": {"mode": "fixed", "dt": 1e-4}},
    "probes": [{"name": "line", "type": "line", "from": [0.1, 0.1], "to": [0.3, 0.1]}],
    "output": {"snapshot_times": [0.5]}
  })");
}

// Every violation parse_case reports for the document (none when it parses).
inline std::vector<liqsph::api::Violation> violations(const nlohmann::json& doc) {
  try {
    liqsph::api::parse_case(doc);
  } catch (const liqsph::api::ValidationError& e) {
    return e.violations();
  }
  return {};
}

inline std::string show(const std::vector<liqsph::api::Violation>& vs) {
  std::string out;
  for (const auto& v : vs) out += "\n  '" + v.pointer + "' [" + v.rule + "] " + v.message;
  return out;
}

}  // namespace apitest
