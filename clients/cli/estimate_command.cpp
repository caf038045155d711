#include "clients/cli/estimate_command.hpp"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "api/case_parser.hpp"
#include "api/estimate_json.hpp"
#include "api/validation_error.hpp"
#include "clients/cli/case_input.hpp"
#include "clients/cli/exit_codes.hpp"
#include "clients/cli/http_client.hpp"
#include "clients/cli/thread_option.hpp"
#include "core/error.hpp"
#include "core/sim/openmp_runtime.hpp"

namespace liqsph::cli {

using nlohmann::json;

namespace {

int usage(bool asked) {
  std::fprintf(asked ? stdout : stderr,
               "usage: liqsph estimate CASE [--set NAME=VALUE ...] [--threads N] [--json] [--server URL [--token T]]\n"
               "  what the case will cost, without running it: particles, the time step and what\n"
               "  bounds it, steps, memory and the predicted wall time on N threads (default: one per\n"
               "  core this process may use). Locally the rate is the built-in one; --server asks a\n"
               "  liqsphd daemon (POST /estimate), which calibrates on the jobs it has finished\n"
               "  (--token, else $LIQSPH_TOKEN). --json prints the estimate as the API returns it.\n");
  return asked ? kExitOk : kExitUsage;
}

int print_violations(const std::string& path, const json& problem) {
  std::fprintf(stderr, "%s: invalid case\n", path.c_str());
  if (problem.contains("violations"))
    for (const auto& v : problem["violations"])
      std::fprintf(stderr, "  %s: [%s] %s\n", v.value("pointer", "").c_str(), v.value("rule", "").c_str(),
                   v.value("message", "").c_str());
  return kExitBadCase;
}

}  // namespace

int run_estimate_command(int argc, char** argv) {
  std::string path, server, token, cases_dir;
  std::vector<std::string> settings;
  if (const char* t = std::getenv("LIQSPH_TOKEN")) token = t;
  int threads = 0;
  bool as_json = false;
  for (int i = 2; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--help") || !std::strcmp(argv[i], "-h")) return usage(true);
    else if (!std::strcmp(argv[i], "--threads") && i + 1 < argc) {
      if (!parse_thread_count(argv[++i], threads)) return kExitUsage;
    }
    else if (!std::strcmp(argv[i], "--json")) as_json = true;
    else if (!std::strcmp(argv[i], "--server") && i + 1 < argc) server = argv[++i];
    else if (!std::strcmp(argv[i], "--token") && i + 1 < argc) token = argv[++i];
    else if (!std::strcmp(argv[i], "--set") && i + 1 < argc) settings.push_back(argv[++i]);
    else if (!std::strcmp(argv[i], "--cases-dir") && i + 1 < argc) cases_dir = argv[++i];
    else if (argv[i][0] != '-' && path.empty()) path = argv[i];
    else return usage(false);
  }
  if (path.empty() || threads < 0) return usage(false);
  std::string error;
  const auto input = load_case_input(path, settings, cases_dir, error);
  if (!input) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return kExitUsage;
  }
  std::stringstream ss;
  ss << input->text;
  json estimate;
  if (!server.empty()) {
    std::string error;
    const auto url = parse_url(server, error);
    if (!url) {
      std::fprintf(stderr, "error: %s: %s\n", server.c_str(), error.c_str());
      return kExitUsage;
    }
    try {
      const HttpResponse r = HttpClient(*url, token).request("POST", "/estimate", ss.str(), {{"Content-Type", "application/json"}});
      estimate = json::parse(r.body, nullptr, false);
      if (r.status == 422 || r.status == 400) return print_violations(path, estimate);
      if (r.status != 200) {
        std::fprintf(stderr, "error: the server answered %d: %s\n", r.status, r.body.c_str());
        return kExitUsage;
      }
    } catch (const HttpError& e) {
      std::fprintf(stderr, "error: %s\n", e.what());
      return kExitUsage;
    }
  } else {
    try {
      const CaseSpec spec = api::parse_case(ss.str());
      const int n = threads > 0 ? threads : spec.threads > 0 ? spec.threads : available_cores();
      const studies::SceneEstimate e = studies::estimate_scene(spec);
      const studies::CostPrediction p = studies::CostModel().predict(e.cost_key, e.dimension, e.kernel, n, e.particle_steps);
      estimate = api::estimate_json(spec, e, p, n);
    } catch (const api::ValidationError& e) {
      std::fprintf(stderr, "%s: invalid case (%zu problems)\n", path.c_str(), e.violations().size());
      for (const auto& v : e.violations())
        std::fprintf(stderr, "  %s: [%s] %s\n", v.pointer.c_str(), v.rule.c_str(), v.message.c_str());
      return kExitBadCase;
    } catch (const CaseError& e) {
      std::fprintf(stderr, "%s: cannot build the scene: %s\n", path.c_str(), e.what());
      return kExitBadCase;
    }
  }
  if (as_json) std::printf("%s\n", estimate.dump(2).c_str());
  else std::printf("%s", api::estimate_text(estimate).c_str());
  return kExitOk;
}

}  // namespace liqsph::cli
