#include "clients/cli/study_command.hpp"

#include <sys/resource.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "api/study_spec.hpp"
#include "api/study_table.hpp"
#include "api/validation_error.hpp"
#include "clients/cli/exit_codes.hpp"
#include "core/error.hpp"
#include "core/io/hdf5_writer.hpp"
#include "core/sim/openmp_runtime.hpp"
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
               "  runs every member of a study here, cheapest first, into DIR/member-NNN (default\n"
               "  out/<study name>); DIR/study.json and DIR/table.csv hold the table so far.\n"
               "  --dry-run: validate and list the members with their estimated cost, run nothing.\n"
               "exit codes: 0 every member completed, 1 usage/io error, 2 invalid study,\n"
               "            3 a member stopped unstable\n");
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

struct Usage {
  double cpu_seconds, peak_mb;
};
Usage process_usage() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  const double cpu = u.ru_utime.tv_sec + 1e-6 * u.ru_utime.tv_usec + u.ru_stime.tv_sec + 1e-6 * u.ru_stime.tv_usec;
  return {cpu, u.ru_maxrss / 1024.0};  // Linux: ru_maxrss in KiB
}

}  // namespace

std::optional<json> find_shipped_case(const std::string& name, const std::string& dir) {
  std::vector<fs::path> dirs;
  if (!dir.empty()) dirs.push_back(dir);
  else {
    if (const char* env = std::getenv("LIQSPH_CASES_DIR")) dirs.push_back(env);
    dirs.push_back("cases");
    dirs.push_back(LIQSPH_SOURCE_CASES_DIR);
  }
  for (const fs::path& d : dirs)
    if (auto text = slurp(d / (name + ".json"))) {
      try {
        return json::parse(*text);
      } catch (const json::parse_error&) {
        return std::nullopt;
      }
    }
  return std::nullopt;
}

int run_study_command(int argc, char** argv) {
  for (int i = 2; i < argc; ++i)
    if (!std::strcmp(argv[i], "--help") || !std::strcmp(argv[i], "-h")) return study_usage(true);
  if (argc < 3) return study_usage(false);
  const std::string path = argv[2];
  std::string out_dir, cases_dir;
  int threads = -1;
  bool dry_run = false;
  for (int i = 3; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--out") && i + 1 < argc) out_dir = argv[++i];
    else if (!std::strcmp(argv[i], "--threads") && i + 1 < argc) threads = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--cases-dir") && i + 1 < argc) cases_dir = argv[++i];
    else if (!std::strcmp(argv[i], "--dry-run")) dry_run = true;
    else if (!std::strcmp(argv[i], "--local")) continue;  // the default (and, for now, the only) place
    else return study_usage(false);
  }
  const auto text = slurp(path);
  if (!text) {
    std::fprintf(stderr, "%s: cannot read the study file\n", path.c_str());
    return kExitUsage;
  }
  api::Study study;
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
      const Usage before = process_usage();
      const RunSummary summary = run_case(spec, recorder);
      const Usage after = process_usage();
      rows.push_back(api::member_result(member, summary, recorder.fluid_particles(), after.cpu_seconds - before.cpu_seconds,
                                        after.peak_mb, recorder.values(), spec.time_step.adaptive));
      for (const auto& p : recorder.problems()) std::printf("    member %zu: %s\n", member.index, p.c_str());
      std::printf("  member %zu %s: %zu particles, %ld steps, %.3g s wall\n", member.index, outcome_name(summary.outcome),
                  recorder.fluid_particles(), summary.steps, summary.wall_seconds);
      std::fflush(stdout);
      if (summary.outcome == RunOutcome::Unstable) exit_code = kExitUnstable;
      const json table = api::study_table_json(study, rows);
      write_atomically(fs::path(out_dir) / "study.json", table.dump(2) + "\n");
      write_atomically(fs::path(out_dir) / "table.csv", api::study_table_csv(study, rows));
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
