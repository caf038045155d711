#pragma once
// Loads a shipped case from cases/ through the same parser the CLI uses.
#include <fstream>
#include <sstream>
#include <string>

#include "api/case_parser.hpp"

namespace liqsph::testing {

inline CaseSpec load_case(const std::string& name) {
  std::ifstream in(std::string(LIQSPH_SOURCE_DIR) + "/cases/" + name);
  std::stringstream ss;
  ss << in.rdbuf();
  return api::parse_case(ss.str());
}

}  // namespace liqsph::testing
