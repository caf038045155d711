#include "clients/cli/case_input.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "api/case_request.hpp"
#include "api/json_parse.hpp"
#include "api/validation_error.hpp"
#include "clients/cli/study_command.hpp"

namespace liqsph::cli {

namespace fs = std::filesystem;

namespace {

// physics.base_shaking.record.file -> the file's text as `csv` (the service reads no files;
// api/base_shaking_mapping.hpp). The path is relative to the folder of the case file.
// False with `error` set when the file cannot be read.
bool inline_record_file(nlohmann::ordered_json& doc, const fs::path& base, const std::string& source,
                        std::string& error, std::string& record_file) {
  if (!doc.is_object() || !doc.contains("physics") || !doc["physics"].is_object()) return true;
  auto& physics = doc["physics"];
  if (!physics.contains("base_shaking") || !physics["base_shaking"].is_object()) return true;
  auto& shaking = physics["base_shaking"];
  if (!shaking.contains("record") || !shaking["record"].is_object()) return true;
  auto& record = shaking["record"];
  if (!record.contains("file") || !record["file"].is_string()) return true;
  const fs::path file = base / record["file"].get<std::string>();
  std::error_code ec;
  std::ifstream f;
  if (fs::is_regular_file(file, ec)) f.open(file, std::ios::binary);
  if (!f.is_open() || !f) {
    error = source + ": /physics/base_shaking/record/file: cannot read '" + record["file"].get<std::string>() +
            "' (looked for " + file.string() + (fs::is_directory(file, ec) ? ", a folder" : "") + ")";
    return false;
  }
  std::ostringstream ss;
  ss << f.rdbuf();
  record_file = record["file"].get<std::string>();
  record.erase("file");
  record["csv"] = ss.str();
  return true;
}

bool names_record_file(const std::string& text) {
  return text.find("\"file\"") != std::string::npos;  // cheap test before a parse
}

// The JSON pointer of an array that setting NAME=VALUE would reach into (bodies.0.box.min:
// "/bodies"), "" where it reaches none: a merge patch would turn that array into an object.
std::string array_on_the_way(const nlohmann::ordered_json& doc, const std::string& setting) {
  const std::string path = setting.substr(0, setting.find('='));
  const nlohmann::ordered_json* at = &doc;
  std::string pointer;
  for (std::size_t start = 0;;) {
    const auto dot = path.find('.', start);
    const std::string key = path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (at->is_array()) return pointer;
    if (dot == std::string::npos || !at->is_object() || !at->contains(key)) return "";
    at = &(*at)[key];
    pointer += "/" + key;
    start = dot + 1;
  }
}

}  // namespace

std::optional<CaseInput> load_case_input(const std::string& path_or_name, const std::vector<std::string>& settings,
                                         const std::string& cases_dir, std::string& error) {
  CaseInput in;
  std::error_code ec;
  if (fs::is_regular_file(path_or_name, ec)) {
    std::ifstream f(path_or_name, std::ios::binary);
    std::ostringstream ss;
    ss << f.rdbuf();
    in.text = ss.str();
    in.source = path_or_name;
    in.folder = fs::path(path_or_name).parent_path();
  } else {
    const bool a_name = path_or_name.find('/') == std::string::npos && !path_or_name.ends_with(".json");
    const auto shipped = a_name ? find_shipped_case_text(path_or_name, cases_dir) : std::nullopt;
    if (!shipped) {
      error = path_or_name + ": no such case file" + (a_name ? " and no shipped case of that name (liqsph cases lists them)" : "");
      return std::nullopt;
    }
    in.text = *shipped;
    in.source = path_or_name + " (shipped)";
    for (const fs::path& d : shipped_case_dirs(cases_dir))
      if (fs::is_regular_file(d / (path_or_name + ".json"), ec)) {
        in.folder = d;
        break;
      }
  }
  // A member given twice: the text goes to parse_case as it is, which names each repeat
  // (api/json_parse.hpp); parsed and written out again below, only the last would be kept.
  if (api::json_nesting_within(in.text, api::kMaxDocumentDepth) && !api::duplicate_keys(in.text).empty()) return in;
  if (names_record_file(in.text)) {
    auto doc = nlohmann::ordered_json::parse(in.text, nullptr, false);
    if (!doc.is_discarded() && doc.is_object()) {
      if (!inline_record_file(doc, in.folder, in.source, error, in.record_file)) return std::nullopt;
      in.text = doc.dump(2);
    }
  }
  if (settings.empty()) return in;
  // ordered: the patched case keeps the file's member order (and so its materials' order)
  auto doc = nlohmann::ordered_json::parse(in.text, nullptr, false);
  if (doc.is_discarded()) return in;  // parse_case reports the syntax error
  nlohmann::json patch = nlohmann::json::object();
  for (const std::string& s : settings) {
    try {
      api::add_setting(patch, s);
    } catch (const api::ValidationError& e) {
      error = "--set " + s + ": " + e.violations().front().message;
      return std::nullopt;
    }
    if (const std::string array = array_on_the_way(doc, s); !array.empty()) {
      std::string name = array.substr(1);
      std::replace(name.begin(), name.end(), '/', '.');
      error = "--set " + s + ": " + array +
              " is an array, and a setting replaces an array whole (JSON Merge Patch, RFC 7396): give all of it "
              "(--set '" + name + "=[...]') or edit a copy of the case file";
      return std::nullopt;
    }
  }
  doc.merge_patch(nlohmann::ordered_json::parse(patch.dump()));
  in.text = doc.dump(2);
  return in;
}

std::string violation_pointer(const CaseInput& in, const std::string& pointer) {
  const std::string csv = "/physics/base_shaking/record/csv";
  if (in.record_file.empty() || pointer != csv) return pointer;
  return "/physics/base_shaking/record/file (" + in.record_file + ")";
}

int run_cases_command(int argc, char** argv) {
  std::string dir;
  for (int i = 2; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--cases-dir") && i + 1 < argc) dir = argv[++i];
    else {
      std::fprintf(!std::strcmp(argv[i], "-h") || !std::strcmp(argv[i], "--help") ? stdout : stderr,
                   "usage: liqsph cases [--cases-dir DIR]\n  the shipped cases, by name, with the first sentence of "
                   "each description; run one with\n  liqsph run NAME [--set numerics.end_time=0.3 ...]\n");
      return !std::strcmp(argv[i], "-h") || !std::strcmp(argv[i], "--help") ? 0 : 1;
    }
  }
  for (const fs::path& d : shipped_case_dirs(dir)) {
    std::error_code ec;
    if (!fs::is_directory(d, ec)) continue;
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(d, ec))
      if (e.path().extension() == ".json") files.push_back(e.path());
    // by name, as the daemon's GET /cases: by path, '-' sorted before ".json"
    std::sort(files.begin(), files.end(), [](const fs::path& a, const fs::path& b) { return a.stem() < b.stem(); });
    std::printf("shipped cases in %s:\n", d.string().c_str());
    for (const fs::path& f : files) {
      std::ifstream in(f, std::ios::binary);
      std::ostringstream ss;
      ss << in.rdbuf();
      const auto j = nlohmann::json::parse(ss.str(), nullptr, false);
      std::string what = j.is_object() ? j.value("description", std::string()) : std::string("(not JSON)");
      if (const auto stop = what.find(": "); stop != std::string::npos && stop < 160) what = what.substr(0, stop);
      else if (what.size() > 160) what = what.substr(0, 157) + "...";
      std::printf("  %-36s %s\n", f.stem().string().c_str(), what.c_str());
    }
    return 0;  // the first folder that exists is the one run and study read
  }
  std::fprintf(stderr, "no cases folder found (--cases-dir, $LIQSPH_CASES_DIR, ./cases)\n");
  return 1;
}

}  // namespace liqsph::cli
