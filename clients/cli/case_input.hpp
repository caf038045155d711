#pragma once
// What `liqsph run|validate|estimate CASE` reads: a case file, or a shipped case by name
// (cases/<name>.json, looked up as `liqsph study` looks up a base: --cases-dir, else
// $LIQSPH_CASES_DIR, else ./cases, else the source tree's), changed by --set NAME=VALUE
// settings (a JSON Merge Patch, api/case_request.hpp), e.g.
//   liqsph run lateral-spreading-case1 --set numerics.end_time=0.3
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace liqsph::cli {

struct CaseInput {
  std::string text;    // the case document
  std::string source;  // the file read, for messages
  std::filesystem::path folder;  // where files the case names (an acceleration record) are found
  std::string record_file;       // the record file read into physics.base_shaking.record.csv, if any
};

// nullopt with `error` set when neither a file nor a shipped case has that name, or a
// setting is malformed.
std::optional<CaseInput> load_case_input(const std::string& path_or_name, const std::vector<std::string>& settings,
                                         const std::string& cases_dir, std::string& error);

// A problem the parser found in the csv the CLI made of a record file, said of the file:
// "/physics/base_shaking/record/csv" becomes "/physics/base_shaking/record/file (NAME)".
std::string violation_pointer(const CaseInput& in, const std::string& pointer);

// liqsph cases [--cases-dir DIR]: the shipped cases by name, each with what it is.
int run_cases_command(int argc, char** argv);

}  // namespace liqsph::cli
