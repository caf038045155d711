#include "clients/cli/study_command.hpp"

#include <sys/resource.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "api/study_spec.hpp"
#include "api/study_plots.hpp"
#include "api/study_table.hpp"
#include "api/validation_error.hpp"
#include "clients/cli/exit_codes.hpp"
#include "clients/cli/http_client.hpp"
#include "clients/cli/thread_option.hpp"
#include "clients/cli/url.hpp"
#include "core/error.hpp"
#include "core/io/hdf5_writer.hpp"
#include "core/sim/openmp_runtime.hpp"
#include "core/studies/scene_estimate.hpp"
#include "core/sim/run.hpp"
#include "core/studies/quantity.hpp"

#ifndef LIQSPH_SOURCE_CASES_DIR
#define LIQSPH_SOURCE_CASES_DIR "cases"
#endif

namespace liqsph::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

int study_usage(bool asked) {
  std::fprintf(asked ? stdout : stderr,
               "usage: liqsph study STUDY.json [--out DIR] [--threads N] [--dry-run] [--cases-dir DIR]\n"
               "       liqsph study STUDY.json --server URL [--token T] [--out DIR]\n"
               "  runs every member of a study here, cheapest first, into DIR/member-NNN (default\n"
               "  out/<study name>); DIR/study.json and DIR/table.csv hold the table so far, and\n"
               "  DIR/plots/*.svg its plots (error against wall time, cost against particles, each\n"
               "  quantity against the spacing).\n"
               "  --dry-run: validate and list the members with their estimated cost, run nothing.\n"
               "  --server: submit it to a liqsphd daemon (POST /studies), wait, print the table and\n"
               "  write it to DIR/study.json (--token, else $LIQSPH_TOKEN).\n"
               "exit codes: 0 every member completed, 1 usage/io error, 2 invalid study,\n"
               "            3 a member stopped unstable, 4 the study was dismissed (--server)\n");
  return asked ? kExitOk : kExitUsage;
}

std::optional<std::string> slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void write_atomically(const fs::path& p, const std::string& text) {
  const fs::path tmp = p.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
  }
  fs::rename(tmp, p);
}

// The process's peak resident set so far, MB (Linux: ru_maxrss in KiB). Members run one
// after another, so it bounds each member's.
double peak_memory_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;
}

}  // namespace

std::vector<fs::path> shipped_case_dirs(const std::string& dir) {
  std::vector<fs::path> dirs;
  if (!dir.empty()) dirs.push_back(dir);
  else {
    if (const char* env = std::getenv("LIQSPH_CASES_DIR")) dirs.push_back(env);
    dirs.push_back("cases");
    dirs.push_back(LIQSPH_SOURCE_CASES_DIR);
  }
  return dirs;
}

std::optional<std::string> find_shipped_case_text(const std::string& name, const std::string& dir) {
  if (name.empty() || name.find('/') != std::string::npos) return std::nullopt;
  for (const fs::path& d : shipped_case_dirs(dir))
    if (auto text = slurp(d / (name + ".json"))) return text;
  return std::nullopt;
}

std::optional<json> find_shipped_case(const std::string& name, const std::string& dir) {
  const auto text = find_shipped_case_text(name, dir);
  if (!text) return std::nullopt;
  auto j = json::parse(*text, nullptr, false);
  if (j.is_discarded()) return std::nullopt;
  return j;
}

// DIR/plots/<name>.svg for every plot the table can draw (api/study_plots.hpp)
void write_plots(const fs::path& out_dir, const json& table) {
  fs::create_directories(out_dir / "plots");
  for (const std::string& name : api::study_plot_names(table))
    if (const auto svg = api::study_plot_svg(table, name)) write_atomically(out_dir / "plots" / (name + ".svg"), *svg);
}

// POST /studies, then GET /studies/{id} each second until no member waits or runs.
int run_on_server(const std::string& text, const std::string& server, const std::string& token,
                  const std::string& out_dir, const api::Study* local) {
  std::string error;
  const auto url = parse_url(server, error);
  if (!url) {
    std::fprintf(stderr, "error: %s: %s\n", server.c_str(), error.c_str());
    return kExitUsage;
  }
  const HttpClient client(*url, token);
  const HttpResponse r = client.request("POST", "/studies", text, {{"Content-Type", "application/json"}});
  json j = json::parse(r.body, nullptr, false);
  if (r.status != 201) {
    std::fprintf(stderr, "error: the server answered %d\n", r.status);
    if (j.is_object() && j.contains("violations"))
      for (const auto& v : j["violations"])
        std::fprintf(stderr, "  %s: [%s] %s\n", v.value("pointer", "").c_str(), v.value("rule", "").c_str(),
                     v.value("message", "").c_str());
    else if (j.is_object())
      std::fprintf(stderr, "  %s\n", j.value("detail", r.body).c_str());
    return r.status == 400 || r.status == 422 ? kExitBadCase : kExitUsage;
  }
  const std::string id = j.value("studyID", "");
  std::printf("study %s: %zu members queued on %s\n", id.c_str(), j["members"].size(), server.c_str());
  std::string last;
  for (;;) {
    const std::string status = j.value("status", "");
    const std::string line = status + " " + j["counts"].dump();
    if (line != last) std::printf("  %s\n", line.c_str()), std::fflush(stdout), last = line;
    if (status != "accepted" && status != "running") break;
    std::this_thread::sleep_for(std::chrono::seconds(1));
    const HttpResponse g = client.request("GET", "/studies/" + id);
    if (g.status == 410) {  // dismissed meanwhile (DELETE /studies/{id}): its results are gone
      std::printf("  dismissed\n");
      std::fprintf(stderr, "study %s was dismissed while it ran; nothing was written\n", id.c_str());
      return kExitCancelled;
    }
    if (g.status != 200) {
      std::fprintf(stderr, "error: GET /studies/%s answered %d\n", id.c_str(), g.status);
      return kExitUsage;
    }
    j = json::parse(g.body, nullptr, false);
  }
  fs::create_directories(out_dir);
  write_atomically(fs::path(out_dir) / "study.json", j["table"].dump(2) + "\n");
  write_plots(out_dir, j["table"]);
  if (local) std::printf("\n%s", api::study_table_text(*local, j["table"]).c_str());
  std::printf("table: %s\n", (fs::path(out_dir) / "study.json").string().c_str());
  return j.value("status", "") == "successful" ? kExitOk : kExitUnstable;
}

int run_study_command(int argc, char** argv) {
  for (int i = 2; i < argc; ++i)
    if (!std::strcmp(argv[i], "--help") || !std::strcmp(argv[i], "-h")) return study_usage(true);
  if (argc < 3) return study_usage(false);
  const std::string path = argv[2];
  std::string out_dir, cases_dir, server, token;
  if (const char* t = std::getenv("LIQSPH_TOKEN")) token = t;
  int threads = -1;
  bool dry_run = false;
  for (int i = 3; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--out") && i + 1 < argc) out_dir = argv[++i];
    else if (!std::strcmp(argv[i], "--threads") && i + 1 < argc) {
      if (!parse_thread_count(argv[++i], threads)) return kExitUsage;
    }
    else if (!std::strcmp(argv[i], "--cases-dir") && i + 1 < argc) cases_dir = argv[++i];
    else if (!std::strcmp(argv[i], "--dry-run")) dry_run = true;
    else if (!std::strcmp(argv[i], "--local")) server.clear();
    else if (!std::strcmp(argv[i], "--server") && i + 1 < argc) server = argv[++i];
    else if (!std::strcmp(argv[i], "--token") && i + 1 < argc) token = argv[++i];
    else return study_usage(false);
  }
  const auto text = slurp(path);
  if (!text) {
    std::fprintf(stderr, "%s: cannot read the study file\n", path.c_str());
    return kExitUsage;
  }
  api::Study study;
  if (!server.empty()) {
    // the server validates; a local parse only names the table's columns when it can
    std::optional<api::Study> local;
    try {
      local = api::parse_study(*text, [&](const std::string& name) { return find_shipped_case(name, cases_dir); },
                               {std::size_t{1} << 20});
    } catch (const std::exception&) {
    }
    try {
      return run_on_server(*text, server, token, out_dir.empty() ? "out/study" : out_dir, local ? &*local : nullptr);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "error: %s\n", e.what());
      return kExitUsage;
    }
  }
  try {
    study = api::parse_study(*text, [&](const std::string& name) { return find_shipped_case(name, cases_dir); });
  } catch (const api::ValidationError& e) {
    std::fprintf(stderr, "%s: invalid study (%zu problem%s)\n", path.c_str(), e.violations().size(),
                 e.violations().size() == 1 ? "" : "s");
    for (const auto& v : e.violations())
      std::fprintf(stderr, "  %s: [%s] %s\n", v.pointer.empty() ? "(root)" : v.pointer.c_str(), v.rule.c_str(),
                   v.message.c_str());
    return kExitBadCase;
  }
  const auto order = study.run_order();
  std::printf("study %s: %zu members, cheapest first\n", study.name.c_str(), study.members.size());
  for (std::size_t i : order) {
    const auto& m = study.members[i];
    std::printf("  member %zu: %s (about %.3g particle-steps)\n", m.index, api::describe_axis_values(m.axis_values).c_str(),
                m.estimated_particle_steps);
    for (const auto& n : m.notes) std::printf("    note: %s\n", n.c_str());
  }
  if (dry_run) return kExitOk;
  // a member whose team OMP_NUM_THREADS chooses: refused before any output exists
  if (const std::string problem = omp_num_threads_problem(); !problem.empty() && threads < 0)
    for (const auto& member : study.members)
      if (member.spec.threads <= 0) {
        std::fprintf(stderr, "error: %s\n", problem.c_str());
        return kExitUsage;
      }
  if (out_dir.empty()) out_dir = "out/" + study.name;
  int exit_code = kExitOk;
  try {
    fs::create_directories(out_dir);
    std::vector<api::MemberResult> rows;
    for (std::size_t i : order) {
      const api::StudyMember& member = study.members[i];
      CaseSpec spec = member.spec;
      if (threads >= 0) spec.threads = threads;
      if (spec.threads <= 0 && !std::getenv("OMP_NUM_THREADS")) spec.threads = available_cores();
      char name[32];
      std::snprintf(name, sizeof name, "member-%03zu", member.index);
      const fs::path dir = fs::path(out_dir) / name;
      write_atomically(fs::path(out_dir) / (std::string(name) + ".case.json"), member.case_doc.dump(2) + "\n");
      io::Hdf5ResultWriter writer(dir.string());
      studies::QuantityRecorder recorder(spec, study.quantities, &writer);
      const double state_mb = static_cast<double>(studies::estimate_scene(spec).state_bytes) / 1e6;
      const RunSummary summary = run_case(spec, recorder);
      rows.push_back(api::member_result(member, summary, recorder.fluid_particles(), summary.cpu_seconds,
                                        peak_memory_mb(), recorder.values(), spec.time_step.adaptive));
      rows.back().state_memory_mb = state_mb;
      for (const auto& p : recorder.problems()) std::printf("    member %zu: %s\n", member.index, p.c_str());
      std::printf("  member %zu %s: %zu particles, %ld steps, %.3g s wall\n", member.index, outcome_name(summary.outcome),
                  recorder.fluid_particles(), summary.steps, summary.wall_seconds);
      std::fflush(stdout);
      if (summary.outcome == RunOutcome::Unstable) exit_code = kExitUnstable;
      const json table = api::study_table_json(study, rows);
      write_atomically(fs::path(out_dir) / "study.json", table.dump(2) + "\n");
      write_atomically(fs::path(out_dir) / "table.csv", api::study_table_csv(study, rows));
      write_plots(out_dir, table);
    }
    const json table = api::study_table_json(study, rows);
    std::printf("\n%s", api::study_table_text(study, table).c_str());
    std::printf("table: %s\n", (fs::path(out_dir) / "study.json").string().c_str());
  } catch (const CaseError& e) {
    std::fprintf(stderr, "%s: a member's case failed to build\n  %s: %s\n", path.c_str(),
                 e.where().empty() ? "(root)" : e.where().c_str(), e.what());
    return kExitBadCase;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitUsage;
  }
  return exit_code;
}

}  // namespace liqsph::cli
