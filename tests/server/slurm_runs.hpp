#pragma once
// What the Slurm executor's tests count in a job's folder: runs that ended successful, by
// the final "end" line of each attempt's event log (events-<attempt>.ndjson). One means no
// run of the job went to completion twice.
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

namespace svctest {

inline int completed_runs(const std::filesystem::path& job_dir) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(job_dir)) {
    if (e.path().filename().string().rfind("events-", 0) != 0) continue;
    std::ifstream in(e.path());
    for (std::string line; std::getline(in, line);) {
      const auto j = nlohmann::json::parse(line, nullptr, false);
      if (j.is_object() && j.value("type", "") == "end" && j["data"].value("status", "") == "successful") ++n;
    }
  }
  return n;
}

}  // namespace svctest
