#pragma once
// A shipped case (cases/<name>.json) as JSON, for the api tests; nullopt when there is none.
#include <fstream>
#include <optional>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

namespace liqsph::api::testing {

inline std::optional<nlohmann::json> shipped(const std::string& name) {
  std::ifstream in(std::string(LIQSPH_SOURCE_DIR) + "/cases/" + name + ".json");
  if (!in) return std::nullopt;
  std::stringstream ss;
  ss << in.rdbuf();
  return nlohmann::json::parse(ss.str());
}

}  // namespace liqsph::api::testing
