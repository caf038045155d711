#include "server/job_json.hpp"

#include "server/routes.hpp"

namespace liqsphd {

using nlohmann::json;

bool is_terminal(const std::string& s) { return s == "successful" || s == "failed" || s == "dismissed"; }

namespace {
json parse_or_null(const std::string& text) {
  if (text.empty()) return nullptr;
  auto j = json::parse(text, nullptr, false);
  return j.is_discarded() ? json(nullptr) : j;
}
json link(const std::string& href, const char* rel, const char* type, const char* title) {
  return {{"href", href}, {"rel", rel}, {"type", type}, {"title", title}};
}

// The run block is the last progress report, sent every progress-period while the job ran:
// once the job is over, it would still say "92 %, ETA 0.29 s" beside "progress": 100. A
// finished job's block says where the run ended (the summary's time, steps, wall time and
// mean rate) and that nothing remains (eta_s 0); its monitors stay the last ones seen.
void finish_run_block(json& run, const JobRow& row, const json& summary) {
  if (!run.is_object()) return;
  run["eta_s"] = 0.0;
  run["progress"] = row.progress;
  run["finished"] = true;
  if (!summary.is_object()) return;
  for (const auto& [from, to] : {std::pair{"time", "time"}, std::pair{"steps", "step"},
                                 std::pair{"wall_seconds", "elapsed_s"},
                                 std::pair{"particle_steps_per_second", "particle_steps_per_second"}})
    if (summary.contains(from) && !summary[from].is_null()) run[to] = summary[from];
}
}  // namespace

std::string shown_status(const JobRow& row) {
  return row.status == "running" && !row.exec_status.empty() ? row.exec_status : row.status;
}

json status_info(const JobRow& row, const std::string& base) {
  const std::string self = base + "/jobs/" + row.id;
  // A job handed to a cluster is 'running' in the queue of record from its claim on; while
  // the cluster still queues it, a client is shown 'accepted' and the cluster's reason.
  const bool on_cluster = row.status == "running" && !row.exec_status.empty();
  const std::string shown = shown_status(row);
  const std::string message = on_cluster && row.message.empty() ? row.exec_message : row.message;
  json j{{"jobID", row.id},       {"processID", "sph"},          {"type", "process"},
         {"status", shown},       {"message", message},      {"created", rfc3339(row.created)},
         {"updated", rfc3339(row.updated)}, {"progress", row.progress}, {"case_name", row.case_name},
         {"attempts", row.attempts}};
  if (row.started > 0) j["started"] = rfc3339(row.started);
  // where the cluster runs it (its own tools know it by this id: squeue -j, sacct -j)
  if (!row.exec_ref.empty()) {
    const auto colon = row.exec_ref.find(':');
    j["executor"] = {{"name", row.exec_ref.substr(0, colon)},
                     {"job_id", colon == std::string::npos ? "" : row.exec_ref.substr(colon + 1)},
                     {"state", row.exec_message}};
  }
  if (row.finished > 0) j["finished"] = rfc3339(row.finished);
  const auto summary = parse_or_null(row.summary_json);
  auto live = parse_or_null(row.live_json);
  // a run shorter than one progress period has no live block: its summary makes one
  if (live.is_null() && is_terminal(row.status) && summary.is_object()) live = json::object();
  if (!live.is_null()) {
    if (is_terminal(row.status)) finish_run_block(live, row, summary);
    j["run"] = live;
  }
  // the estimate made at submission (POST /estimate's document), beside the run's own ETA
  if (auto estimate = parse_or_null(row.estimate_json); !estimate.is_null()) j["estimate"] = estimate;
  if (auto header = parse_or_null(row.header_json); !header.is_null()) {
    j["setup"] = header;
    j["modules"] = header.value("modules", json::array());
  }
  if (!summary.is_null()) {
    j["summary"] = summary;
    j["module_timings"] = summary.value("modules", json::array());
    if (row.status == "failed")
      j["failure"] = {{"reason", row.message},
                      {"monitor", summary.value("monitor", "")},
                      {"value", summary.value("value", json(nullptr))},
                      {"limit", summary.value("limit", json(nullptr))}};
  } else if (row.status == "failed") {
    j["failure"] = {{"reason", row.message}};
  }
  json links = json::array({link(self, "self", "application/json", "this job"),
                            link(self + "/events", "monitor", "text/event-stream", "live events (SSE)")});
  if (row.status == "successful" || row.status == "failed")
    links.push_back(link(self + "/results", "http://www.opengis.net/def/rel/ogc/1.0/results", "application/json",
                         "results"));
  j["links"] = links;
  return j;
}

}  // namespace liqsphd
