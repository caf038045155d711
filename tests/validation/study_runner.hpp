#pragma once
// Runs a shipped study the way a user does (`liqsph study studies/NAME.json`, one thread)
// into a fresh folder and reads back the table it wrote.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "clients/cli/study_command.hpp"

namespace liqsph::testing {

struct StudyRun {
  std::filesystem::path out;
  nlohmann::json table;  // study.json; null when the command failed
  // the analysis of one quantity, or null
  const nlohmann::json* analysis(const std::string& quantity) const {
    for (const nlohmann::json& a : table["analysis"])
      if (a["quantity"] == quantity) return &a;
    return nullptr;
  }
  // the value of `quantity` at the finest spacing
  double finest(const std::string& quantity) const {
    double h = 1e300, v = 0;
    for (const nlohmann::json& l : (*analysis(quantity))["levels"])
      if (l["spacing"].get<double>() < h) h = l["spacing"], v = l["value"];
    return v;
  }
};

inline StudyRun run_shipped_study(const std::string& name) {
  StudyRun r;
  r.out = std::filesystem::temp_directory_path() / ("liqsph-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(r.out);
  const std::string study = std::string(LIQSPH_SOURCE_DIR) + "/studies/" + name + ".json";
  const std::string cases = std::string(LIQSPH_SOURCE_DIR) + "/cases";
  std::vector<std::string> args{"liqsph", "study", study, "--out", r.out.string(), "--cases-dir", cases, "--threads", "1"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  if (cli::run_study_command(static_cast<int>(argv.size()), argv.data()) != 0) return r;
  std::ifstream in(r.out / "study.json");
  std::stringstream ss;
  ss << in.rdbuf();
  r.table = nlohmann::json::parse(ss.str());
  return r;
}

}  // namespace liqsph::testing
