// liqsph: command-line front end.
//   liqsph run CASE.json [--out DIR] [--threads N] [--quiet]
//              [--checkpoint FILE [--checkpoint-every SECONDS] [--resume]] [--events FILE]
//   liqsph validate CASE.json
//   liqsph schema                                   the case schema, as GET /schemas/case serves it
//   liqsph study STUDY.json [--out DIR] [--threads N] [--dry-run]   (study_command.hpp)
//   liqsph estimate CASE.json [--threads N] [--json] [--server URL]  (estimate_command.hpp)
//   liqsph submit | status | watch | fetch ...   a liqsphd daemon (remote_commands.hpp)
//   liqsph --help | -h | help | --version          (exit 0)
// With --checkpoint, SIGINT/SIGTERM suspend the run after a checkpoint (exit 5); --resume
// goes on from that checkpoint (core/sim/CHECKPOINTS.md). Without it they cancel the run, as
// SIGUSR1 always does: it stops within a step, its results closed as a cancelled run's (exit
// 4), which is how the daemon's Slurm executor cancels a run for its client.
// Exit codes: 0 success, 1 usage or I/O error, 2 invalid case, 3 unstable run, 4 cancelled,
// 5 suspended.
#include <omp.h>

#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <optional>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "api/case_parser.hpp"
#include "api/validation_error.hpp"
#include "clients/cli/exit_codes.hpp"
#include "clients/cli/progress_printer.hpp"
#include "clients/cli/remote_commands.hpp"
#include "clients/cli/case_input.hpp"
#include "clients/cli/event_log.hpp"
#include "clients/cli/estimate_command.hpp"
#include "clients/cli/plot_command.hpp"
#include "clients/cli/study_command.hpp"
#include "clients/cli/thread_option.hpp"
#include "core/error.hpp"
#include "core/io/hdf5_handles.hpp"
#include "core/io/hdf5_writer.hpp"
#include "core/io/xdmf_writer.hpp"
#include "core/sim/checkpoint.hpp"
#include "core/sim/openmp_runtime.hpp"
#include "core/sim/run.hpp"

namespace {

using namespace liqsph::cli;  // exit codes

// Set by the signal handlers, read by the solver's threads: lock-free atomics are safe for both.
std::atomic<int> g_suspend{0};
extern "C" void request_suspend(int) { g_suspend = 1; }
std::atomic<int> g_cancel{0};
extern "C" void request_cancel(int) { g_cancel = 1; }
static_assert(std::atomic<int>::is_always_lock_free);

// A resumed run is bit for bit the uninterrupted one only on the team that wrote the
// checkpoint (core/sim/CHECKPOINTS.md): the pair loop's partial sums add in another order on
// another thread count. Says so on stderr, and goes on. A checkpoint it cannot read, one of
// another case, or one written before it held run.threads, is left for the resume itself to
// judge (it refuses the first two, saying why).
void warn_of_another_team(const std::filesystem::path& checkpoint, const liqsph::CaseSpec& spec, int threads) {
  try {
    liqsph::CheckpointReader in(checkpoint);
    in.require_case(spec);
    if (!in.has("run.threads")) return;
    const auto before = in.get_i64("run.threads");
    if (before == threads) return;
    std::fprintf(stderr,
                 "warning: the checkpoint was written by a run on %lld thread(s); this one takes %d, so it will not be "
                 "bit for bit the uninterrupted run (use --threads %lld for that)\n",
                 static_cast<long long>(before), threads, static_cast<long long>(before));
  } catch (const std::exception&) {  // unreadable: the resume itself says why
  }
}

#ifndef LIQSPH_VERSION
#define LIQSPH_VERSION "unknown"
#endif

// Asked for (--help): stdout and exit 0, as users and scripts expect; after a usage error:
// stderr and exit 1.
int usage(bool asked = false) {
  std::fprintf(asked ? stdout : stderr,
               "usage: liqsph run CASE [--out DIR] [--threads N] [--quiet] [--set NAME=VALUE ...]\n"
               "                  [--checkpoint FILE [--checkpoint-every SECONDS] [--resume]] [--events FILE]\n"
               "       liqsph validate CASE [--set NAME=VALUE ...]\n"
               "       liqsph cases                    the shipped cases by name\n"
               "       liqsph schema                   the case schema, completed with every rheology model's\n"
               "                                  parameters and every wall treatment (as GET /schemas/case)\n"
               "       liqsph study STUDY.json [--out DIR] [--threads N] [--dry-run]   a convergence or\n"
               "                                  sensitivity study, members run here (liqsph study -h)\n"
               "       liqsph estimate CASE [--set ...] [--threads N] [--json] [--server URL]   what it will\n"
               "                                  cost, without running it (liqsph estimate -h)\n"
               "       liqsph plot RESULTS.h5 [--out DIR] [--only NAME]   SVG views from the probes\n"
               "       liqsph xdmf RESULTS.xdmf   point a moved or downloaded sidecar at the results.h5\n"
               "                                  beside it (by absolute path, as ParaView needs)\n"
               "       liqsph submit|status|watch|fetch ...   (liqsph submit -h for the remote commands)\n"
               "       liqsph --help | --version\n"
               "CASE: a case file, or a shipped case by name (liqsph cases; looked up in --cases-dir,\n"
               "     else $LIQSPH_CASES_DIR, else ./cases); --set numerics.end_time=0.3 changes one member\n"
               "     (a JSON value, else text; repeatable: a JSON Merge Patch of the case)\n"
               "run: --out DIR (default out/<case name>), --threads N (default: the case's, else\n"
               "     $OMP_NUM_THREADS, else one per core this process may use); idle OpenMP threads\n"
               "     spin 1000 times, then sleep (GOMP_SPINCOUNT=1000), unless OMP_WAIT_POLICY or\n"
               "     GOMP_SPINCOUNT is set\n"
               "exit codes: 0 ok, 1 usage/io error, 2 invalid case, 3 unstable run, 4 cancelled (SIGUSR1;\n"
               "            SIGINT/SIGTERM without --checkpoint: results closed as a cancelled run's),\n"
               "            5 suspended (SIGINT/SIGTERM with --checkpoint; go on with --resume)\n");
  return asked ? kExitOk : kExitUsage;
}

bool is_help(const char* a) { return !std::strcmp(a, "--help") || !std::strcmp(a, "-h") || !std::strcmp(a, "help"); }

int report_invalid(const std::string& path, const liqsph::api::ValidationError& e,
                   const liqsph::cli::CaseInput* input = nullptr) {
  std::fprintf(stderr, "%s: invalid case (%zu problem%s)\n", path.c_str(), e.violations().size(),
               e.violations().size() == 1 ? "" : "s");
  for (const auto& v : e.violations())
    std::fprintf(stderr, "  %s: [%s] %s\n",
                 v.pointer.empty() ? "(root)" : (input ? liqsph::cli::violation_pointer(*input, v.pointer) : v.pointer).c_str(),
                 v.rule.c_str(), v.message.c_str());
  return kExitBadCase;
}

}  // namespace

int main(int argc, char** argv) {
  liqsph::adopt_bounded_openmp_wait(argv);  // first: it may restart the program
  liqsph::io::skip_hdf5_teardown_at_exit();  // a failed write must not turn into a crash at exit
  if (argc >= 2 && !std::strcmp(argv[1], "--version")) {
    std::printf("liqsph %s\n", LIQSPH_VERSION);
    return kExitOk;
  }
  if (argc >= 2 && is_help(argv[1])) return usage(true);
  if (argc >= 2 && liqsph::cli::is_remote_command(argv[1])) return liqsph::cli::run_remote_command(argc, argv);
  if (argc >= 2 && !std::strcmp(argv[1], "study")) return liqsph::cli::run_study_command(argc, argv);
  if (argc >= 2 && !std::strcmp(argv[1], "estimate")) return liqsph::cli::run_estimate_command(argc, argv);
  if (argc >= 2 && !std::strcmp(argv[1], "cases")) return liqsph::cli::run_cases_command(argc, argv);
  if (argc >= 2 && !std::strcmp(argv[1], "plot")) return liqsph::cli::run_plot_command(argc, argv);
  if (argc == 2 && !std::strcmp(argv[1], "schema")) {
    std::printf("%s\n", liqsph::api::case_schema_text().c_str());
    return kExitOk;
  }
  for (int i = 2; i < argc; ++i)
    if (!std::strcmp(argv[i], "--help") || !std::strcmp(argv[i], "-h")) return usage(true);
  if (argc < 3) return usage();
  const std::string command = argv[1], path = argv[2];
  if (command == "xdmf") {
    if (argc != 3) return usage();
    try {
      liqsph::io::repoint_xdmf_file(path);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "error: %s\n", e.what());
      return kExitUsage;
    }
    std::printf("%s: now names %s\n", path.c_str(),
                liqsph::io::xdmf_h5_reference(std::filesystem::path(path).replace_extension(".h5"),
                                              liqsph::io::XdmfReference::Absolute)
                    .c_str());
    return kExitOk;
  }
  std::string out_dir, text, cases_dir, events_path;
  std::optional<liqsph::cli::CaseInput> input;
  std::vector<std::string> settings;  // --set NAME=VALUE: a merge patch of the case
  int threads = -1;
  bool quiet = false, resume = false;
  liqsph::RunControl control;
  for (int i = 3; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--out") && i + 1 < argc) out_dir = argv[++i];
    else if (!std::strcmp(argv[i], "--threads") && i + 1 < argc) {
      if (!liqsph::cli::parse_thread_count(argv[++i], threads)) return kExitUsage;
    }
    else if (!std::strcmp(argv[i], "--quiet")) quiet = true;
    else if (!std::strcmp(argv[i], "--checkpoint") && i + 1 < argc) control.checkpoint_path = argv[++i];
    else if (!std::strcmp(argv[i], "--checkpoint-every") && i + 1 < argc) {
      // read whole: std::atof took "abc", "-1" and "nan" as 0, never, unannounced
      const char* every = argv[++i];
      char* end = nullptr;
      const double s = std::strtod(every, &end);
      if (end == every || *end != '\0' || !std::isfinite(s) || s <= 0) {
        std::fprintf(stderr,
                     "--checkpoint-every takes the wall-clock seconds between checkpoints, a number > 0, not '%s'\n",
                     every);
        return kExitUsage;
      }
      control.checkpoint_every_s = s;
    }
    else if (!std::strcmp(argv[i], "--resume")) resume = true;
    else if (!std::strcmp(argv[i], "--set") && i + 1 < argc) settings.push_back(argv[++i]);
    else if (!std::strcmp(argv[i], "--cases-dir") && i + 1 < argc) cases_dir = argv[++i];
    else if (!std::strcmp(argv[i], "--events") && i + 1 < argc) events_path = argv[++i];
    else return usage();
  }
  if ((resume || control.checkpoint_every_s > 0) && control.checkpoint_path.empty()) {
    std::fprintf(stderr, "%s needs --checkpoint FILE: the checkpoint to %s\n", resume ? "--resume" : "--checkpoint-every",
                 resume ? "resume from" : "write");
    return usage();
  }
  if (command != "run" && command != "validate") return usage();
  {
    std::string error;
    input = liqsph::cli::load_case_input(path, settings, cases_dir, error);
    if (!input) {
      std::fprintf(stderr, "%s\n", error.c_str());
      return kExitUsage;
    }
    text = input->text;
  }
  liqsph::CaseSpec spec;
  try {
    spec = liqsph::api::parse_case(text);
  } catch (const liqsph::api::ValidationError& e) {
    return report_invalid(path, e, &*input);
  }
  if (command == "validate") {
    std::printf("%s: valid case '%s'\n", path.c_str(), spec.name.c_str());
    for (const auto& a : spec.advisories) std::printf("  note: %s\n", a.c_str());
    return kExitOk;
  }
  for (const auto& a : spec.advisories) std::printf("note: %s\n", a.c_str());
  if (threads >= 0) spec.threads = threads;
  // Neither flag nor case nor OMP_NUM_THREADS chose: one thread per core this process may
  // run on (its affinity), not per core of the machine.
  if (spec.threads <= 0 && !std::getenv("OMP_NUM_THREADS")) spec.threads = liqsph::available_cores();
  if (spec.threads <= 0) {  // OMP_NUM_THREADS chooses: refused before any output exists
    if (std::string problem = liqsph::cli::omp_num_threads_problem(); !problem.empty()) {
      std::fprintf(stderr, "error: %s\n", problem.c_str());
      return kExitUsage;
    }
    if (const std::string problem = liqsph::team_size_problem(); !problem.empty()) {
      std::fprintf(stderr, "error: %s\n", problem.c_str());
      return kExitUsage;
    }
  }
  if (resume)
    warn_of_another_team(control.checkpoint_path, spec, spec.threads > 0 ? spec.threads : omp_get_max_threads());
  if (out_dir.empty()) out_dir = "out/" + spec.name;
  try {
    liqsph::io::Hdf5ResultWriter writer(out_dir);
    std::signal(SIGUSR1, request_cancel);
    control.cancel_requested = [] { return g_cancel != 0; };
    if (control.checkpoint_path.empty()) {
      std::signal(SIGINT, request_cancel);
      std::signal(SIGTERM, request_cancel);
    } else {
      std::signal(SIGINT, request_suspend);
      std::signal(SIGTERM, request_suspend);
      control.suspend_requested = [] { return g_suspend != 0; };
      if (resume) control.resume_from = control.checkpoint_path;
    }
    // --events: the run's NDJSON event log beside its results (clients/cli/event_log.hpp)
    std::optional<liqsph::cli::EventLogSink> events;
    if (!events_path.empty()) events.emplace(writer, events_path);
    liqsph::ResultSink& sink = events ? static_cast<liqsph::ResultSink&>(*events) : writer;
    // the log's progress every 0.5 s of wall time, as the daemon's; the terminal's every 2 s
    double printed_at = -1e300;
    auto progress = [&](const liqsph::Progress& p) {
      if (!quiet && p.elapsed_s - printed_at >= 2.0 - 1e-9) {
        liqsph::cli::print_progress(stdout, p);
        printed_at = p.elapsed_s;
      }
      if (events) events->progress(p);
      return true;
    };
    liqsph::RunSummary summary;
    try {
      summary = liqsph::run_case(spec, sink, progress, events ? 0.5 : 2.0, control);
    } catch (const std::exception& e) {
      if (events) events->end("failed", e.what(), nullptr);
      throw;
    }
    if (events) {
      std::string message = summary.reason;
      if (summary.outcome == liqsph::RunOutcome::Unstable) message = "unstable: " + summary.reason;
      events->end(liqsph::cli::end_status(summary.outcome), message, &summary);
    }
    liqsph::cli::print_summary(stdout, summary);
    if (summary.outcome == liqsph::RunOutcome::Suspended) {
      std::printf("checkpoint: %s (go on with --resume)\n", control.checkpoint_path.string().c_str());
      return kExitSuspended;
    }
    std::printf("results: %s\n", std::filesystem::path(writer.h5_path()).string().c_str());
    std::printf("paraview: %s\n", std::filesystem::path(writer.xdmf_path()).string().c_str());
    if (summary.outcome == liqsph::RunOutcome::Unstable) return kExitUnstable;
    if (summary.outcome == liqsph::RunOutcome::Cancelled) return kExitCancelled;
    return kExitOk;
  } catch (const liqsph::CheckpointError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitUsage;
  } catch (const liqsph::CaseError& e) {
    std::fprintf(stderr, "%s: invalid case\n  %s: %s\n", path.c_str(),
                 e.where().empty() ? "(root)" : e.where().c_str(), e.what());
    return kExitBadCase;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitUsage;
  }
}
