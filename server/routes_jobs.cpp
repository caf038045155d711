// Routes: submit (POST /jobs, POST /processes/sph/execution), list, status, cancel,
// dismiss, events.
#include <charconv>
#include <variant>

#include "api/case_parser.hpp"
#include "api/json_parse.hpp"
#include "api/case_request.hpp"
#include "api/status_json.hpp"
#include "server/admission.hpp"
#include "server/job_json.hpp"
#include "server/problem.hpp"
#include "server/routes.hpp"

namespace liqsphd {

using nlohmann::json;

bool parse_int(const std::string& s, std::int64_t& out) {
  const auto* end = s.data() + s.size();
  auto [p, ec] = std::from_chars(s.data(), end, out);
  return ec == std::errc() && p == end && !s.empty();
}

// A case is JSON and must say so. Neither a missing Content-Type nor a form encoding is
// taken: those are what a cross-site <form> or a "simple" fetch() can send without a CORS
// preflight, so accepting them would let any web page submit jobs (issue 8 section 4).
bool json_content_type(const Request& req) {
  const auto it = req.find(http::field::content_type);
  if (it == req.end()) return false;
  std::string v(it->value());
  for (auto& ch : v) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  v = v.substr(0, v.find(';'));
  while (!v.empty() && (v.back() == ' ' || v.back() == '\t')) v.pop_back();
  return v == "application/json" || (v.starts_with("application/") && v.ends_with("+json"));
}

Reply not_json(const Request& req, const char* what) {
  const auto it = req.find(http::field::content_type);
  const std::string got = it == req.end() ? "no Content-Type" : "Content-Type '" + std::string(it->value()) + "'";
  return problem(http::status::unsupported_media_type, "unsupported-media-type", "Unsupported media type",
                 std::string("send ") + what + " with Content-Type: application/json (got " + got + ")")
      .header("Accept-Post", "application/json");
}

// Nesting deeper than any case needs is refused before parsing (api/json_parse.hpp).
bool nesting_within(const std::string& text, int max_depth) { return liqsph::api::json_nesting_within(text, max_depth); }

Reply too_deep() {
  return problem(http::status::bad_request, "malformed-json", "JSON nested too deeply",
                 "a case or study nests at most 32 levels",
                 {{"violations", json::array({{{"pointer", ""}, {"rule", "syntax"}, {"message", "nesting too deep"}}})}});
}

Reply invalid_case(const liqsph::api::ValidationError& e) {
  bool syntax = false;
  for (const auto& v : e.violations()) syntax |= v.rule == "syntax";
  const auto status = syntax ? http::status::bad_request : http::status::unprocessable_entity;
  const auto n = e.violations().size();
  return problem(status, syntax ? "malformed-json" : "invalid-case",
                 syntax ? "The body is not valid JSON" : "The case does not satisfy the case schema",
                 std::to_string(n) + " problem" + (n == 1 ? "" : "s") + " found; see 'violations'",
                 {{"violations", liqsph::api::violations_json(e.violations())}});
}

std::optional<Reply> new_work_refusal(Service& svc) {
  if (svc.draining)
    return problem(http::status::service_unavailable, "shutting-down", "Shutting down",
                   "the daemon is draining; submit again after it restarts")
        .header("Retry-After", "5");
  if (const auto gone = svc.store.file_problem(); !gone.empty())
    return problem(http::status::service_unavailable, "database-missing", "The database is gone", gone);
  if (const auto why = svc.disk.refusal(); !why.empty())
    return problem(http::status::insufficient_storage, "insufficient-storage", "No room for new jobs", why)
        .header("Retry-After", "60");
  return std::nullopt;
}

namespace {

// Shared by both submission routes: `case_text` is the case document as it will be stored.
Reply submit(Ctx& c, const std::string& case_text) {
  auto& svc = c.svc;
  if (auto refused = new_work_refusal(svc)) return *refused;
  std::optional<std::string> key;
  if (const auto it = c.req.find("Idempotency-Key"); it != c.req.end()) {
    std::string k(it->value());
    if (k.empty() || k.size() > 200 || k.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz"
                                                           "0123456789-_.:~+/=") != std::string::npos)
      return problem(http::status::bad_request, "bad-idempotency-key", "Bad Idempotency-Key",
                     "1 to 200 characters of A-Z a-z 0-9 - _ . : ~ + / =");
    key = k;
  }
  if (!nesting_within(case_text, 32)) return too_deep();
  liqsph::CaseSpec spec;
  try {
    spec = liqsph::api::parse_case(case_text);
  } catch (const liqsph::api::ValidationError& e) {
    return invalid_case(e);
  } catch (const nlohmann::json::exception& e) {
    // The parser's number overflow (1e999) escapes parse_case as out_of_range: still syntax.
    return problem(http::status::bad_request, "malformed-json", "The body is not valid JSON", e.what(),
                   {{"violations", json::array({{{"pointer", ""}, {"rule", "syntax"}, {"message", e.what()}}})}});
  } catch (const std::exception& e) {
    return problem(http::status::unprocessable_entity, "invalid-case", "The case cannot be compiled", e.what());
  }
  const auto limits = admission_violations(spec, svc.config.limits);
  if (!limits.empty())
    return problem(http::status::unprocessable_entity, "limit-exceeded", "The case exceeds this server's limits",
                   limits.front().message, {{"violations", liqsph::api::violations_json(limits)}});
  if (svc.store.count_by_status()["accepted"] >= svc.config.limits.max_queued)
    return problem(http::status::service_unavailable, "queue-full", "The queue is full",
                   "too many jobs are waiting; try again later")
        .header("Retry-After", "30");
  const auto estimate = submission_estimate(svc, spec);
  auto [row, fresh] = svc.store.create({c.who.name, spec.name, case_text, key, estimate ? estimate->dump() : ""});
  if (!fresh && row.case_json != case_text)
    return problem(http::status::unprocessable_entity, "idempotency-key-reused", "Idempotency-Key reused",
                   "this key was used for a different case (job " + row.id + ")");
  if (fresh) svc.executor->wake();
  Reply r = json_reply(status_info(row, c.base()), http::status::created);
  r.header("Location", "/jobs/" + row.id);
  if (!fresh) r.header("Idempotent-Replayed", "true");
  return r;
}

}  // namespace

std::variant<std::string, Reply> case_text_of(Ctx& c, const std::string& body) {
  if (!nesting_within(body, 32)) return too_deep();
  const json doc = json::parse(body, nullptr, false);
  if (doc.is_discarded() || !doc.is_object() || !doc.contains("case")) return body;
  // the patch is written out again below, which would keep only the last of a repeated member
  if (auto twice = liqsph::api::duplicate_keys(body); !twice.empty())
    return invalid_case(liqsph::api::ValidationError(std::move(twice)));
  try {
    const auto shipped = [&](const std::string& name) { return shipped_case(c.svc.config.cases_dir, name); };
    return liqsph::api::resolve_case_request(doc, shipped).dump(2);
  } catch (const liqsph::api::ValidationError& e) {
    return invalid_case(e);
  }
}

Reply submit_case(Ctx& c) {
  if (!json_content_type(c.req)) return not_json(c.req, "the case");
  auto text = case_text_of(c, c.req.body());
  if (auto* refused = std::get_if<Reply>(&text)) return std::move(*refused);
  return submit(c, std::get<std::string>(text));
}

Reply execute_process(Ctx& c) {
  if (!json_content_type(c.req)) return not_json(c.req, "the execute request");
  if (!nesting_within(c.req.body(), 34)) return too_deep();
  // ordered_json keeps the members in the client's order, so the stored case reads as sent.
  auto doc = nlohmann::ordered_json::parse(c.req.body(), nullptr, false);
  if (doc.is_discarded())
    return problem(http::status::bad_request, "malformed-json", "The body is not valid JSON",
                   "expected {\"inputs\": {...the case...}}",
                   {{"violations", json::array({{{"pointer", ""}, {"rule", "syntax"}, {"message", "not JSON"}}})}});
  if (!doc.is_object() || !doc.contains("inputs") || !doc["inputs"].is_object())
    return problem(http::status::bad_request, "invalid-execute-request", "Not an OGC execute request",
                   "expected an object with an 'inputs' object (the case's members, or {\"case\": {...}})");
  // the inputs are written out again below, which would keep only the last of a repeated member
  if (auto twice = liqsph::api::duplicate_keys(c.req.body()); !twice.empty())
    return invalid_case(liqsph::api::ValidationError(std::move(twice)));
  auto inputs = doc["inputs"];
  if (inputs.size() == 1 && inputs.contains("case") && inputs["case"].is_object()) inputs = inputs["case"];
  // {"inputs": {"case": "<shipped name>", "patch": {...}}}: a shipped case by name
  auto text = case_text_of(c, inputs.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace));
  if (auto* refused = std::get_if<Reply>(&text)) return std::move(*refused);
  return submit(c, std::get<std::string>(text));
}

Reply job_list(Ctx& c) {
  static const std::vector<std::string> kStatuses{"accepted", "running", "successful", "failed", "dismissed"};
  std::vector<std::string> statuses;
  if (auto it = c.query.find("status"); it != c.query.end()) {
    std::string_view rest = it->second;
    while (!rest.empty()) {
      const auto comma = rest.find(',');
      std::string s(rest.substr(0, comma));
      rest = comma == std::string_view::npos ? std::string_view() : rest.substr(comma + 1);
      if (std::find(kStatuses.begin(), kStatuses.end(), s) == kStatuses.end())
        return problem(http::status::bad_request, "bad-query", "Unknown status",
                       "status must be accepted, running, successful, failed or dismissed (comma-separated)");
      statuses.push_back(s);
    }
  }
  std::int64_t limit = 100;
  if (auto it = c.query.find("limit"); it != c.query.end() && (!parse_int(it->second, limit) || limit < 1 || limit > 1000))
    return problem(http::status::bad_request, "bad-query", "Bad limit", "limit must be an integer in 1..1000");
  std::optional<std::int64_t> before;
  if (auto it = c.query.find("cursor"); it != c.query.end()) {
    std::int64_t v = 0;
    if (!parse_int(it->second, v) || v < 0)
      return problem(http::status::bad_request, "bad-query", "Bad cursor", "use the cursor from a 'next' link");
    before = v;
  }
  // OGC's dismiss ends a job: the list leaves dismissed jobs out unless asked for them
  if (statuses.empty()) statuses = {"accepted", "running", "successful", "failed"};
  const auto rows = c.svc.store.list(c.who.admin ? "" : c.who.name, statuses, before, static_cast<int>(limit));
  json jobs = json::array();
  for (const auto& r : rows) jobs.push_back(status_info(r, c.base()));
  std::string filter = "limit=" + std::to_string(limit);
  if (auto it = c.query.find("status"); it != c.query.end()) filter += "&status=" + it->second;
  json links = json::array({{{"href", c.base() + "/jobs?" + filter}, {"rel", "self"}, {"type", "application/json"}}});
  if (static_cast<std::int64_t>(rows.size()) == limit)
    links.push_back({{"href", c.base() + "/jobs?" + filter + "&cursor=" + std::to_string(rows.back().n)},
                     {"rel", "next"},
                     {"type", "application/json"}});
  return json_reply({{"jobs", jobs}, {"links", links}});
}

Reply job_status(Ctx& c, const std::string& id) {
  auto row = visible_job(c, id);
  if (!row) {
    // an OGC client of process sph-study polls /jobs/{jobID}: the study answers there
    if (visible_study(c, id)) {
      Reply r = json_reply({{"jobID", id}, {"processID", "sph-study"}, {"href", c.base() + "/studies/" + id}},
                           http::status::see_other);
      r.header("Location", "/studies/" + id);
      return r;
    }
    return no_such_job(id);
  }
  if (row->status == "dismissed") return dismissed_job(id);
  Reply r = json_reply(status_info(*row, c.base()));
  if (!is_terminal(row->status)) r.header("Retry-After", "1");  // for polling loops
  return r;
}

Reply job_dismiss(Ctx& c, const std::string& id) {
  auto row = visible_job(c, id);
  if (!row) {
    // an OGC client of process sph-study dismisses at /jobs/{jobID}, as GET answers there
    if (visible_study(c, id)) return study_dismiss(c, id);
    return no_such_job(id);
  }
  auto d = c.svc.store.dismiss(id);
  if (!d) return no_such_job(id);
  if (d->before == "dismissed") return dismissed_job(id);
  // A running job stops within one step; its worker then removes its files.
  if (!c.svc.executor->dismiss(id)) {
    std::error_code ec;
    std::filesystem::remove_all(c.svc.executor->job_dir(id), ec);
  }
  c.svc.hub.publish(id, {d->end_seq, "end", R"({"status":"dismissed"})"});
  row = c.svc.store.get(id);
  return json_reply(status_info(*row, c.base()));
}

// Cancelling is not dismissing: the run stops (within one solver step) and the job becomes
// `failed` with "cancelled by the client", keeping what it computed so far (results.h5 is
// closed as a cancelled run's), until a DELETE frees it. A queued job fails at once, with
// no results; a finished job has nothing to cancel (409).
Reply job_cancel(Ctx& c, const std::string& id) {
  auto row = visible_job(c, id);
  if (!row) return no_such_job(id);
  const auto t = c.svc.store.cancel_queued(id, "cancelled by the client before it started");
  if (!t) return no_such_job(id);
  if (t->before == "dismissed") return dismissed_job(id);
  if (t->before == "accepted") {
    c.svc.hub.publish(id, {t->end_seq, "end", t->end_data});
    return json_reply(status_info(*c.svc.store.get(id), c.base()));
  }
  if (t->before != "running")
    return problem(http::status::conflict, "job-finished", "Job already finished",
                   "job '" + id + "' is " + t->before + ": there is nothing to cancel; its results stay until "
                   "you dismiss it (DELETE /jobs/" + id + ")");
  c.svc.executor->cancel(id);
  // Asynchronous: the worker stops within one step and records the outcome; poll the job.
  Reply r = json_reply(status_info(*c.svc.store.get(id), c.base()), http::status::accepted);
  r.header("Location", "/jobs/" + id).header("Retry-After", "1");
  return r;
}

Reply job_events(Ctx& c, const std::string& id) {
  auto row = visible_job(c, id);
  if (!row) return no_such_job(id);
  StreamStart s;
  s.job_id = id;
  if (auto it = c.query.find("format"); it != c.query.end()) {
    if (it->second == "ndjson") s.ndjson = true;
    else if (it->second != "sse")
      return problem(http::status::bad_request, "bad-query", "Unknown format", "format is sse (default) or ndjson");
  } else if (auto a = c.req.find(http::field::accept); a != c.req.end() &&
                                                         std::string(a->value()).find("application/x-ndjson") != std::string::npos) {
    s.ndjson = true;
  }
  if (auto refused = stream_start_refusal(c, s, "GET /jobs/{id}")) return std::move(*refused);
  Reply r;
  r.stream = s;
  return r;
}

std::optional<Reply> stream_start_refusal(Ctx& c, StreamStart& s, const std::string& poll_instead) {
  std::string last;
  if (auto it = c.req.find("Last-Event-ID"); it != c.req.end()) last = std::string(it->value());
  else if (auto q = c.query.find("last_event_id"); q != c.query.end()) last = q->second;
  if (!last.empty() && (!parse_int(last, s.after) || s.after < 0))
    return problem(http::status::bad_request, "bad-last-event-id", "Bad Last-Event-ID",
                   "Last-Event-ID is the id of an event this stream sent (a non-negative integer)");
  if (c.svc.metrics.open_streams.load() >= c.svc.config.limits.max_streams)
    return problem(http::status::service_unavailable, "too-many-streams", "Too many open streams",
                   "this server holds at most " + std::to_string(c.svc.config.limits.max_streams) + " streams; poll " +
                       poll_instead + " or retry later")
        .header("Retry-After", "10");
  return std::nullopt;
}

}  // namespace liqsphd
