#pragma once
// liqsph study STUDY.json [--out DIR] [--threads N] [--dry-run] [--cases-dir DIR]
// Runs a study (schemas/study.schema.json, issue 10) on this machine: every member is
// validated first, then run cheapest first, each into DIR/member-NNN (results.h5 as
// `liqsph run` writes it). After each member DIR/study.json (the table and its analysis)
// and DIR/table.csv are rewritten, so a study cut short keeps every finished row. At the end
// the table, the observed orders, the GCI and the predicted next level are printed.
// --dry-run lists the members and their estimated cost (particle-steps) and runs nothing.
// A base given by name is read from --cases-dir, else $LIQSPH_CASES_DIR, else ./cases, else
// the source tree's cases/.
#include <filesystem>
#include <optional>
#include <vector>
#include <string>

#include <nlohmann/json.hpp>

namespace liqsph::cli {

int run_study_command(int argc, char** argv);

// A shipped case by name from `dir` (or the default folders above when empty).
std::optional<nlohmann::json> find_shipped_case(const std::string& name, const std::string& dir);
// The same case's file text, as written (member order kept).
std::optional<std::string> find_shipped_case_text(const std::string& name, const std::string& dir);
// Where shipped cases are looked for, in order.
std::vector<std::filesystem::path> shipped_case_dirs(const std::string& dir);

}  // namespace liqsph::cli
