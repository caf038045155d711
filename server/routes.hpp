#pragma once
// The routes of the API, one function each, grouped by file: routes_meta.cpp (landing,
// conformance, processes, schemas, cases, health, metrics), routes_jobs.cpp (submit, list,
// status, cancel, dismiss, events), routes_results.cpp (results, downloads, probes, snapshots).
// router.cpp matches the path and method, authenticates, and calls one of these.
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <variant>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "api/validation_error.hpp"
#include "core/case_spec.hpp"
#include "core/studies/cost_model.hpp"
#include "server/job_store.hpp"
#include "server/reply.hpp"
#include "server/service.hpp"

namespace liqsphd {

struct Principal {
  std::string name;  // "" when the daemon has no tokens (loopback only): one shared owner
  bool admin = false;
};

struct Ctx {
  Service& svc;
  const Request& req;
  std::string path;
  std::map<std::string, std::string> query;
  Principal who;
  std::vector<std::string> seg;  // path segments
  std::string base() const;      // "http://host" as the client addressed us, for links
};

// The job, when it exists and this principal may see it (others' jobs look absent).
std::optional<JobRow> visible_job(Ctx& c, const std::string& id);
// The study, likewise (a study's id answers at /jobs/{id} too, for OGC's process sph-study).
std::optional<StudyRow> visible_study(Ctx& c, const std::string& id);
Reply no_such_job(const std::string& id);
// 410 Gone for a job that was dismissed (DELETE): OGC's dismiss ends the job and frees its
// results, so the job and its results no longer answer 200 (its event log still streams,
// so a client following it sees the "end" event).
Reply dismissed_job(const std::string& id);
std::string rfc3339(double unix_seconds);
Reply json_reply(const nlohmann::json& j, http::status status = http::status::ok);
// A whole decimal integer query value (routes_jobs.cpp); false for "", "12x", overflow.
bool parse_int(const std::string& s, std::int64_t& out);

Reply landing(Ctx& c);
Reply conformance(Ctx& c);
Reply process_list(Ctx& c);
Reply process_description(Ctx& c);
// An OGC process description's "inputs": one per top-level member of a JSON schema, each
// referring to its definition at schema_href (routes_meta.cpp).
nlohmann::json process_inputs(const nlohmann::json& schema, const std::string& schema_href);
Reply case_schema(Ctx& c);
Reply case_list(Ctx& c);
Reply case_file(Ctx& c, const std::string& name);
// A case of the cases folder by name (as GET /cases lists them), parsed; nullopt otherwise.
std::optional<nlohmann::json> shipped_case(const std::filesystem::path& dir, const std::string& name);
Reply health(Ctx& c);

// The dashboard (routes_ui.cpp): GET /ui/{file} ("" is index.html), open without a token;
// GET / from a browser (Accept: text/html) is sent there.
bool wants_html(const Request& req);
Reply ui_redirect();
Reply ui_file(Ctx& c, const std::string& name);
Reply metrics_text(Ctx& c);

// Submission checks shared by /jobs and /studies (routes_jobs.cpp).
bool json_content_type(const Request& req);
Reply not_json(const Request& req, const char* what);
bool nesting_within(const std::string& text, int max_depth);
Reply too_deep();
Reply invalid_case(const liqsph::api::ValidationError& e);
// Draining, the database file gone, the disk below its floor: why no new job is taken now.
std::optional<Reply> new_work_refusal(Service& svc);

// The case a submission names: the body itself, or {"case": "<shipped name>", "patch": {...}}
// resolved (api/case_request.hpp); a Reply when that fails (an unknown name, a bad patch).
std::variant<std::string, Reply> case_text_of(Ctx& c, const std::string& body);
Reply submit_case(Ctx& c);       // POST /jobs: the body is the case, or a shipped case by name
Reply execute_process(Ctx& c);   // POST /processes/sph/execution: OGC execute request
Reply job_list(Ctx& c);
Reply job_status(Ctx& c, const std::string& id);
Reply job_dismiss(Ctx& c, const std::string& id);  // DELETE /jobs/{id}: end it, free its results
Reply job_cancel(Ctx& c, const std::string& id);   // POST /jobs/{id}/cancel: stop it, keep its results
Reply job_events(Ctx& c, const std::string& id);
// Shared by the job and study streams: Last-Event-ID (header or ?last_event_id) into
// `s.after`, and the server's stream limit. A Reply when the stream cannot start.
std::optional<Reply> stream_start_refusal(Ctx& c, StreamStart& s, const std::string& poll_instead);

// routes_studies.cpp (issue 10): POST /studies, GET and DELETE /studies/{id}
Reply submit_study(Ctx& c);
Reply submit_study_text(Ctx& c, const std::string& study_text);
Reply execute_study_process(Ctx& c);  // POST /processes/sph-study/execution
Reply study_process_description(Ctx& c);
nlohmann::json study_process_summary(const std::string& base);
Reply study_schema(Ctx& c);
Reply study_list(Ctx& c);  // GET /studies: newest first, ?limit=N, ?dismissed=true
Reply study_status(Ctx& c, const std::string& id);
Reply study_dismiss(Ctx& c, const std::string& id);
Reply study_table_csv(Ctx& c, const std::string& id);  // GET /studies/{id}/table.csv
Reply study_events(Ctx& c, const std::string& id);  // GET /studies/{id}/events (SSE)
Reply study_plot(Ctx& c, const std::string& id, const std::string& file);  // GET /studies/{id}/plots/{name}.svg

// routes_estimate.cpp (issue 10 §4): POST /estimate, and the estimate stored with each job
Reply estimate_case(Ctx& c);
// POST /estimators/lateral-spread (issue 12 §4): the empirical estimates of a site block
Reply estimate_lateral_spread(Ctx& c);
nlohmann::json case_estimate(Service& svc, const liqsph::CaseSpec& spec);
// The cost model calibrated on this server's finished jobs, and a case's cost from it without
// building the scene (GET /cases lists one per shipped case).
liqsph::studies::CostModel calibrated_cost_model(Service& svc);
nlohmann::json rough_cost(Service& svc, const liqsph::CaseSpec& spec, const liqsph::studies::CostModel& model);
// At submission: the estimate, unless the scene is too big to build on the HTTP thread
std::optional<nlohmann::json> submission_estimate(Service& svc, const liqsph::CaseSpec& spec);

// routes_plots.cpp: GET /jobs/{id}/results/plots[/{name}.svg], a finished run's views
Reply result_plot_list(Ctx& c, const std::string& id);
Reply result_plot(Ctx& c, const std::string& id, const std::string& file);

Reply results_index(Ctx& c, const std::string& id);
Reply results_file(Ctx& c, const std::string& id, const std::string& file);
Reply probe_list(Ctx& c, const std::string& id);
Reply probe_history(Ctx& c, const std::string& id, const std::string& name);
Reply snapshot_list(Ctx& c, const std::string& id);
Reply snapshot_data(Ctx& c, const std::string& id, const std::string& index);

}  // namespace liqsphd
