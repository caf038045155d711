// Routes: studies (issue 10). POST /studies validates every member (as a case, then
// against this server's limits) before any is queued, and queues them all in one
// transaction, cheapest first. GET /studies/{id} gives each member's job and status and the
// table so far: each finished member's quantities are computed from its results.h5 (so a
// resumed member counts its whole run), with the analysis of api/study_table.hpp.
// DELETE /studies/{id} dismisses every member, as DELETE /jobs/{id} does one job.
#include <algorithm>

#include "api/case_parser.hpp"
#include "api/json_parse.hpp"
#include "api/status_json.hpp"
#include "api/study_spec.hpp"
#include "api/study_plots.hpp"
#include "api/study_table.hpp"
#include "core/io/results_replay.hpp"
#include "core/studies/quantity.hpp"
#include "server/admission.hpp"
#include "server/job_json.hpp"
#include "server/study_state.hpp"
#include "server/problem.hpp"
#include "server/routes.hpp"

namespace liqsphd {

using nlohmann::json;
namespace api = liqsph::api;

namespace {

Reply invalid_study(const api::ValidationError& e) {
  bool syntax = false;
  for (const auto& v : e.violations()) syntax |= v.rule == "syntax";
  const auto n = e.violations().size();
  return problem(syntax ? http::status::bad_request : http::status::unprocessable_entity,
                 syntax ? "malformed-json" : "invalid-study",
                 syntax ? "The body is not valid JSON" : "The study or one of its members is invalid",
                 std::to_string(n) + " problem" + (n == 1 ? "" : "s") + " found; see 'violations'",
                 {{"violations", api::violations_json(e.violations())}});
}

Reply no_such_study(const std::string& id) {
  return problem(http::status::not_found, "no-such-study", "No such study", "no study '" + id + "'");
}

// as a dismissed job answers (router.cpp, dismissed_job): gone, with what to do instead
Reply dismissed_study(const std::string& id) {
  return problem(http::status::gone, "study-dismissed", "Study dismissed",
                 "study '" + id + "' was dismissed (DELETE /studies/" + id +
                     "), and its members with it: their results were freed; submit the study again to recompute them");
}

// The study as the client sees it: overall status, members, the table so far.
json study_json(Ctx& c, const StudyRow& row) {
  const StudyState st = study_state(c.svc, row, c.base());
  const auto& count = st.count;
  const int n = st.members;
  json out{{"studyID", row.id}, {"name", row.name}, {"created", rfc3339(row.created)}};
  auto of = [&](const char* k) { return count.count(k) ? count.at(k) : 0; };
  std::string status;
  if (row.dismissed) status = "dismissed";
  else if (of("successful") == n) status = "successful";
  else if (of("accepted") == n) status = "accepted";
  else if (of("accepted") + of("running") > 0) status = "running";
  else status = "failed";  // every member finished, not all successfully (or some dismissed)
  out["status"] = status;
  // as an OGC statusInfo too: a study is the job of process sph-study (GET /jobs/{id} sends
  // a client there), its progress the share of members finished
  const int done = of("successful") + of("failed") + of("dismissed");
  out["jobID"] = row.id;
  out["processID"] = "sph-study";
  out["type"] = "process";
  out["progress"] = n > 0 ? 100 * done / n : 0;
  out["message"] = row.dismissed ? "dismissed, with its " + std::to_string(n) + " members"
                                 : std::to_string(done) + " of " + std::to_string(n) + " members finished";
  out["counts"] = count;
  out["members"] = st.list;
  out["table"] = api::study_table_json(st.study, st.rows);
  out["links"] = json::array({{{"href", c.base() + "/studies/" + row.id}, {"rel", "self"}, {"type", "application/json"}},
                              {{"href", c.base() + "/studies/" + row.id + "/table.csv"}, {"rel", "alternate"},
                               {"type", "text/csv"}},
                              {{"href", c.base() + "/studies/" + row.id + "/events"}, {"rel", "monitor"},
                               {"type", "text/event-stream"}}});
  for (const std::string& name : api::study_plot_names(out["table"]))
    out["links"].push_back({{"href", c.base() + "/studies/" + row.id + "/plots/" + name + ".svg"},
                            {"rel", "describedby"}, {"type", "image/svg+xml"}, {"title", name}});
  return out;
}

}  // namespace

json study_process_summary(const std::string& base) {
  auto link = [](const std::string& href, const char* rel, const char* title) {
    return json{{"href", href}, {"rel", rel}, {"type", "application/json"}, {"title", title}};
  };
  return {{"id", "sph-study"},
          {"title", "Convergence or sensitivity study of an SPH case"},
          {"description", "Runs a base case over axes (a spacing ladder, or any case member by JSON pointer) as "
                          "ordinary jobs, cheapest first, and returns the table of each member's wall time and "
                          "quantities of interest with the observed order, Richardson value and GCI "
                          "(schemas/study.schema.json)."},
          {"version", "0.1.0"},
          {"jobControlOptions", json::array({"async-execute", "dismiss"})},
          {"outputTransmission", json::array({"value"})},
          {"links", json::array({link(base + "/processes/sph-study", "self", "process description"),
                                 link(base + "/processes/sph-study/execution",
                                      "http://www.opengis.net/def/rel/ogc/1.0/execute", "execute")})}};
}

Reply study_process_description(Ctx& c) {
  static const json schema = json::parse(api::study_schema_text());
  json d = study_process_summary(c.base());
  d["inputs"] = process_inputs(schema, c.base() + "/schemas/study");
  d["outputs"] = {{"table", {{"title", "the study table and its analysis"}, {"schema", {{"type", "object"}}}}}};
  return json_reply(d);
}

Reply study_schema(Ctx&) {
  Reply r;
  r.content_type = "application/schema+json";
  r.body = api::study_schema_text();
  return r;
}

// POST /processes/sph-study/execution: {"inputs": {the study's members}} or
// {"inputs": {"study": {...}}}.
Reply execute_study_process(Ctx& c) {
  if (!json_content_type(c.req)) return not_json(c.req, "the execute request");
  if (!nesting_within(c.req.body(), 34)) return too_deep();
  auto doc = json::parse(c.req.body(), nullptr, false);
  if (doc.is_discarded())
    return problem(http::status::bad_request, "malformed-json", "The body is not valid JSON",
                   "expected {\"inputs\": {...the study...}}");
  if (!doc.is_object() || !doc.contains("inputs") || !doc["inputs"].is_object())
    return problem(http::status::bad_request, "invalid-execute-request", "Not an OGC execute request",
                   "expected an object with an 'inputs' object (the study's members, or {\"study\": {...}})");
  // the inputs are written out again below, which would keep only the last of a repeated member
  if (auto twice = api::duplicate_keys(c.req.body()); !twice.empty())
    return invalid_study(api::ValidationError(std::move(twice)));
  auto inputs = doc["inputs"];
  if (inputs.size() == 1 && inputs.contains("study") && inputs["study"].is_object()) inputs = inputs["study"];
  return submit_study_text(c, inputs.dump());
}

Reply submit_study(Ctx& c) {
  if (!json_content_type(c.req)) return not_json(c.req, "the study");
  return submit_study_text(c, c.req.body());
}

Reply submit_study_text(Ctx& c, const std::string& text) {
  if (auto refused = new_work_refusal(c.svc)) return *refused;
  if (!nesting_within(text, 32)) return too_deep();
  api::Study study;
  try {
    const auto resolve = [&](const std::string& name) { return shipped_case(c.svc.config.cases_dir, name); };
    study = api::parse_study(text, resolve,
                             {static_cast<std::size_t>(std::max(1, c.svc.config.limits.max_study_members))});
  } catch (const api::ValidationError& e) {
    return invalid_study(e);
  } catch (const json::exception& e) {
    return problem(http::status::bad_request, "malformed-json", "The body is not valid JSON", e.what());
  }
  // this server's limits, member by member, before anything is stored
  std::vector<api::Violation> over;
  for (const auto& m : study.members)
    for (auto v : admission_violations(m.spec, c.svc.config.limits)) {
      v.pointer = "/base" + v.pointer;
      v.message = "member " + std::to_string(m.index) + " (" + api::describe_axis_values(m.axis_values) + "): " + v.message;
      over.push_back(std::move(v));
    }
  if (!over.empty())
    return problem(http::status::unprocessable_entity, "limit-exceeded", "A member exceeds this server's limits",
                   over.front().message, {{"violations", api::violations_json(over)}});
  if (c.svc.store.count_by_status()["accepted"] + static_cast<std::int64_t>(study.members.size()) >
      c.svc.config.limits.max_queued)
    return problem(http::status::service_unavailable, "queue-full", "The queue is full",
                   "the study's " + std::to_string(study.members.size()) + " members do not fit in the queue now")
        .header("Retry-After", "30");

  // stored self-contained: the base inline, so a changed shipped case cannot change the study
  json stored = json::parse(text);
  stored["base"] = study.base;
  NewStudy ns{c.who.name, study.name, stored.dump(), {}};
  for (std::size_t i : study.run_order()) {
    const auto& m = study.members[i];
    const auto estimate = submission_estimate(c.svc, m.spec);
    ns.members.push_back({static_cast<int>(m.index), m.spec.name, m.case_doc.dump(), m.axis_values.dump(),
                          estimate ? estimate->dump() : ""});
  }
  const StudyRow row = c.svc.store.create_study(ns);
  c.svc.executor->wake();
  Reply r = json_reply(study_json(c, row), http::status::created);
  r.header("Location", "/studies/" + row.id);
  return r;
}

Reply study_status(Ctx& c, const std::string& id) {
  const auto row = visible_study(c, id);
  if (!row) return no_such_study(id);
  if (row->dismissed) return dismissed_study(id);
  return json_reply(study_json(c, *row));
}

Reply study_list(Ctx& c) {
  std::int64_t limit = 50;
  if (auto it = c.query.find("limit"); it != c.query.end() && (!parse_int(it->second, limit) || limit < 1 || limit > 200))
    return problem(http::status::bad_request, "bad-query", "Bad limit", "limit must be an integer in 1..200");
  bool with_dismissed = false;
  if (auto it = c.query.find("dismissed"); it != c.query.end()) {
    if (it->second != "true" && it->second != "false")
      return problem(http::status::bad_request, "bad-query", "Bad dismissed",
                     "dismissed must be true or false, not '" + it->second + "'");
    with_dismissed = it->second == "true";
  }
  json studies = json::array();
  for (const auto& row : c.svc.store.list_studies(c.who.admin ? "" : c.who.name, with_dismissed, static_cast<int>(limit))) {
    json s = study_json(c, row);
    // the list says where each stands; its members and table are one GET away
    s["href"] = c.base() + "/studies/" + row.id;
    s.erase("members");
    s.erase("table");
    studies.push_back(std::move(s));
  }
  // the self link keeps the query that chose the list (it dropped it)
  std::string self = c.base() + "/studies";
  std::string query = with_dismissed ? "dismissed=true" : "";
  if (c.query.count("limit")) query += (query.empty() ? "" : "&") + std::string("limit=") + std::to_string(limit);
  if (!query.empty()) self += "?" + query;
  return json_reply({{"studies", studies},
                     {"links", json::array({{{"href", self}, {"rel", "self"}, {"type", "application/json"}}})}});
}

Reply study_table_csv(Ctx& c, const std::string& id) {
  const auto row = visible_study(c, id);
  if (!row) return no_such_study(id);
  if (row->dismissed) return dismissed_study(id);
  const StudyState st = study_state(c.svc, *row, c.base());
  Reply r;
  r.content_type = "text/csv; charset=utf-8";
  r.body = api::study_table_csv(st.study, st.rows);
  return r;
}

Reply study_plot(Ctx& c, const std::string& id, const std::string& file) {
  const auto row = visible_study(c, id);
  if (!row) return no_such_study(id);
  if (row->dismissed) return dismissed_study(id);
  const StudyState st = study_state(c.svc, *row, c.base());
  const json table = api::study_table_json(st.study, st.rows);
  const std::string name = file.ends_with(".svg") ? file.substr(0, file.size() - 4) : file;
  const auto svg = api::study_plot_svg(table, name);
  if (!svg) {
    std::string names;
    for (const auto& n : api::study_plot_names(table)) names += (names.empty() ? "" : ", ") + n + ".svg";
    return problem(http::status::not_found, "not-found", "No such plot", "this study's plots are " + names);
  }
  Reply r;
  r.content_type = "image/svg+xml";
  r.body = *svg;
  return r;
}

Reply study_events(Ctx& c, const std::string& id) {
  const auto row = visible_study(c, id);
  if (!row) return no_such_study(id);
  // still answers once dismissed, as a job's stream does: a client following it gets its end
  if (auto f = c.query.find("format"); f != c.query.end() && f->second != "sse")
    return problem(http::status::bad_request, "bad-query", "Unknown format", "a study's stream is sse only");
  StreamStart s;
  s.study_id = id;
  s.base = c.base();
  if (auto refused = stream_start_refusal(c, s, "GET /studies/{id}")) return std::move(*refused);
  Reply r;
  r.stream = s;
  return r;
}

Reply study_dismiss(Ctx& c, const std::string& id) {
  const auto row = visible_study(c, id);
  if (!row) return no_such_study(id);
  if (row->dismissed) return dismissed_study(id);
  for (const auto& m : c.svc.store.study_members(id))
    if (m.job.status != "dismissed") (void)job_dismiss(c, m.job.id);
  c.svc.store.mark_study_dismissed(id);
  return json_reply(study_json(c, *c.svc.store.get_study(id)));
}

}  // namespace liqsphd
