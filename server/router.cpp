#include "server/router.hpp"

#include <ctime>

#include "api/status_json.hpp"
#include "server/problem.hpp"
#include "server/request_checks.hpp"
#include "server/routes.hpp"

namespace liqsphd {

namespace {

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// Percent-decoding of one query component ('+' is a space in forms); false on a bad escape.
bool decode(std::string_view in, std::string& out) {
  out.clear();
  for (std::size_t i = 0; i < in.size(); ++i) {
    if (in[i] == '%') {
      if (i + 2 >= in.size()) return false;
      const int a = hex_value(in[i + 1]), b = hex_value(in[i + 2]);
      if (a < 0 || b < 0) return false;
      out += static_cast<char>(a * 16 + b);
      i += 2;
    } else {
      out += in[i] == '+' ? ' ' : in[i];
    }
  }
  return true;
}

// Every parameter the routes read takes one value: one given twice (?dismissed=true&dismissed=false)
// is refused, not settled by whichever came last. Returns what is wrong, or "".
std::string parse_query(std::string_view q, std::map<std::string, std::string>& out) {
  while (!q.empty()) {
    const auto amp = q.find('&');
    const auto part = q.substr(0, amp);
    q = amp == std::string_view::npos ? std::string_view() : q.substr(amp + 1);
    if (part.empty()) continue;
    const auto eq = part.find('=');
    std::string k, v;
    if (!decode(part.substr(0, eq), k)) return "a %-escape is invalid";
    if (eq != std::string_view::npos && !decode(part.substr(eq + 1), v)) return "a %-escape is invalid";
    if (k.empty()) continue;  // "=x" names no parameter
    if (!out.emplace(k, v).second) return "'" + k + "' is given more than once; each parameter takes one value";
  }
  return "";
}

// Constant time in the secret's content (only its length can leak through timing).
bool same_secret(std::string_view a, std::string_view b) {
  if (a.size() != b.size() || b.empty()) return false;
  unsigned char diff = 0;
  for (std::size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i]);
  return diff == 0;
}

std::optional<Principal> authenticate(Service& svc, const Request& req) {
  if (svc.config.tokens.empty()) return Principal{};
  const auto it = req.find(http::field::authorization);
  if (it == req.end()) return std::nullopt;
  const std::string_view value(it->value().data(), it->value().size());
  if (!value.starts_with("Bearer ")) return std::nullopt;
  const auto secret = value.substr(7);
  for (const auto& t : svc.config.tokens)
    if (same_secret(secret, t.secret)) return Principal{t.name, t.admin};
  return std::nullopt;
}

Reply method_not_allowed(const std::string& allow) {
  auto r = problem(http::status::method_not_allowed, "method-not-allowed", "Method not allowed",
                   "this resource accepts " + allow);
  r.header("Allow", allow);
  return r;
}

// Matches the path and method; sets r.route to the pattern.
Reply dispatch(Ctx& c) {
  const auto& s = c.seg;
  const auto m = c.req.method();
  const bool get = m == http::verb::get || m == http::verb::head;
  auto only = [&](bool ok, const char* allow, const char* pattern, auto&& fn) {
    Reply r = ok ? fn() : method_not_allowed(allow);
    r.route = pattern;
    return r;
  };
  const std::size_t n = s.size();
  if (n == 0) return only(get, "GET", "/", [&] { return wants_html(c.req) ? ui_redirect() : landing(c); });
  if (n <= 2 && s[0] == "ui") {
    // "/ui" itself redirects, so the page's relative links resolve under /ui/
    if (n == 1 && !c.path.ends_with("/")) return only(get, "GET", "/ui/", [&] { return ui_redirect(); });
    return only(get, "GET", "/ui/{file}", [&] { return ui_file(c, n == 2 ? s[1] : ""); });
  }
  if (n == 1 && s[0] == "conformance") return only(get, "GET", "/conformance", [&] { return conformance(c); });
  if (n == 1 && s[0] == "health") return only(get, "GET", "/health", [&] { return health(c); });
  if (n == 1 && s[0] == "metrics") return only(get, "GET", "/metrics", [&] { return metrics_text(c); });
  if (n == 1 && s[0] == "processes") return only(get, "GET", "/processes", [&] { return process_list(c); });
  if (n >= 2 && s[0] == "processes" && s[1] == "sph-study") {
    if (n == 2) return only(get, "GET", "/processes/sph-study", [&] { return study_process_description(c); });
    if (n == 3 && s[2] == "execution")
      return only(m == http::verb::post, "POST", "/processes/sph-study/execution",
                  [&] { return execute_study_process(c); });
  }
  if (n >= 2 && s[0] == "processes" && s[1] != "sph") {
    Reply r = problem(http::status::not_found, problem_type::kNoSuchProcess, "No such process",
                      "the processes are 'sph' and 'sph-study'");
    r.route = "/processes/{id}";
    return r;
  }
  if (n == 2 && s[0] == "processes")
    return only(get, "GET", "/processes/sph", [&] { return process_description(c); });
  if (n == 3 && s[0] == "processes" && s[2] == "execution")
    return only(m == http::verb::post, "POST", "/processes/sph/execution", [&] { return execute_process(c); });
  if (n == 2 && s[0] == "schemas" && s[1] == "case")
    return only(get, "GET", "/schemas/case", [&] { return case_schema(c); });
  if (n == 2 && s[0] == "schemas" && s[1] == "study")
    return only(get, "GET", "/schemas/study", [&] { return study_schema(c); });
  if (n == 1 && s[0] == "studies") {
    if (m == http::verb::post) return only(true, "", "/studies", [&] { return submit_study(c); });
    return only(get, "GET, POST", "/studies", [&] { return study_list(c); });
  }
  if (n == 2 && s[0] == "studies") {
    if (m == http::verb::delete_) return only(true, "", "/studies/{id}", [&] { return study_dismiss(c, s[1]); });
    return only(get, "GET, DELETE", "/studies/{id}", [&] { return study_status(c, s[1]); });
  }
  if (n == 3 && s[0] == "studies" && s[2] == "table.csv")
    return only(get, "GET", "/studies/{id}/table.csv", [&] { return study_table_csv(c, s[1]); });
  if (n == 3 && s[0] == "studies" && s[2] == "events")
    return only(get, "GET", "/studies/{id}/events", [&] { return study_events(c, s[1]); });
  if (n == 4 && s[0] == "studies" && s[2] == "plots")
    return only(get, "GET", "/studies/{id}/plots/{name}.svg", [&] { return study_plot(c, s[1], s[3]); });
  if (n == 2 && s[0] == "estimators" && s[1] == "lateral-spread")
    return only(m == http::verb::post, "POST", "/estimators/lateral-spread", [&] { return estimate_lateral_spread(c); });
  if (n == 1 && s[0] == "estimate")
    return only(m == http::verb::post, "POST", "/estimate", [&] { return estimate_case(c); });
  if (n == 1 && s[0] == "cases") return only(get, "GET", "/cases", [&] { return case_list(c); });
  if (n == 2 && s[0] == "cases") return only(get, "GET", "/cases/{name}", [&] { return case_file(c, s[1]); });
  if (s[0] == "jobs") {
    if (n == 1) {
      if (m == http::verb::post) return only(true, "", "/jobs", [&] { return submit_case(c); });
      return only(get, "GET, POST", "/jobs", [&] { return job_list(c); });
    }
    const auto& id = s[1];
    if (n == 2) {
      if (m == http::verb::delete_) return only(true, "", "/jobs/{id}", [&] { return job_dismiss(c, id); });
      return only(get, "GET, DELETE", "/jobs/{id}", [&] { return job_status(c, id); });
    }
    if (n == 3 && s[2] == "events") return only(get, "GET", "/jobs/{id}/events", [&] { return job_events(c, id); });
    if (n == 3 && s[2] == "cancel")
      return only(m == http::verb::post, "POST", "/jobs/{id}/cancel", [&] { return job_cancel(c, id); });
    if (s[2] == "results") {
      if (n == 3) return only(get, "GET", "/jobs/{id}/results", [&] { return results_index(c, id); });
      if (n == 4 && s[3] == "probes")
        return only(get, "GET", "/jobs/{id}/results/probes", [&] { return probe_list(c, id); });
      if (n == 5 && s[3] == "probes")
        return only(get, "GET", "/jobs/{id}/results/probes/{name}", [&] { return probe_history(c, id, s[4]); });
      if (n == 4 && s[3] == "plots")
        return only(get, "GET", "/jobs/{id}/results/plots", [&] { return result_plot_list(c, id); });
      if (n == 5 && s[3] == "plots")
        return only(get, "GET", "/jobs/{id}/results/plots/{name}.svg", [&] { return result_plot(c, id, s[4]); });
      if (n == 4 && s[3] == "snapshots")
        return only(get, "GET", "/jobs/{id}/results/snapshots", [&] { return snapshot_list(c, id); });
      if (n == 5 && s[3] == "snapshots")
        return only(get, "GET", "/jobs/{id}/results/snapshots/{k}", [&] { return snapshot_data(c, id, s[4]); });
      if (n == 4)
        return only(get, "GET", "/jobs/{id}/results/{file}", [&] { return results_file(c, id, s[3]); });
    }
  }
  return problem(http::status::not_found, "not-found", "Not found", "no resource at this path");
}

}  // namespace

std::string Ctx::base() const {
  const auto it = req.find(http::field::host);
  std::string host = it == req.end() ? "localhost" : std::string(it->value());
  // A Host header is the client's to write: keep only what a host[:port] may hold.
  for (char ch : host)
    if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '.' || ch == ':' || ch == '-' || ch == '[' ||
          ch == ']'))
      return "http://localhost";
  return "http://" + host;
}

std::string rfc3339(double t) {
  if (t <= 0) return "";
  const std::time_t s = static_cast<std::time_t>(t);
  std::tm tm{};
  gmtime_r(&s, &tm);
  char buf[96];
  const int ms = static_cast<int>((t - static_cast<double>(s)) * 1000);
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900, tm.tm_mon + 1,
                tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec, ms);
  return buf;
}

Reply json_reply(const nlohmann::json& j, http::status status) {
  Reply r;
  r.status = status;
  r.body = liqsph::api::dump(j, 2);
  return r;
}

Reply no_such_job(const std::string& id) {
  return problem(http::status::not_found, problem_type::kNoSuchJob, "No such job",
                 "no job with id '" + id + "'");
}

Reply dismissed_job(const std::string& id) {
  return problem(http::status::gone, "job-dismissed", "Job dismissed",
                 "job '" + id + "' was dismissed (DELETE /jobs/" + id +
                     "): it is ended and its results were freed; submit the case again to recompute them");
}

std::optional<JobRow> visible_job(Ctx& c, const std::string& id) {
  // Ids are 32 lowercase hex digits: anything else cannot name a job (nor a folder).
  if (id.size() != 32 || id.find_first_not_of("0123456789abcdef") != std::string::npos) return std::nullopt;
  auto row = c.svc.store.get(id);
  if (!row || (!c.who.admin && row->owner != c.who.name)) return std::nullopt;
  return row;
}

std::optional<StudyRow> visible_study(Ctx& c, const std::string& id) {
  auto s = c.svc.store.get_study(id);
  if (!s || (!c.who.admin && s->owner != c.who.name)) return std::nullopt;
  return s;
}

namespace {

Reply route_checked(Service& svc, const Request& req) {
  try {
    if (auto refused = check_request(svc.config, req)) return std::move(*refused);
    const std::string target(req.target());
    if (target.empty() || target[0] != '/')
      return problem(http::status::bad_request, "bad-request", "Bad request target", "the target must be a path");
    const auto qpos = target.find('?');
    Ctx c{svc, req, target.substr(0, qpos), {}, {}, {}};
    if (qpos != std::string::npos) {
      const std::string bad = parse_query(std::string_view(target).substr(qpos + 1), c.query);
      if (!bad.empty()) return problem(http::status::bad_request, "bad-query", "Malformed query string", bad);
    }
    std::string_view p = c.path;
    while (!p.empty()) {
      p.remove_prefix(1);
      const auto slash = p.find('/');
      const auto seg = p.substr(0, slash);
      if (!seg.empty()) c.seg.emplace_back(seg);
      p = slash == std::string_view::npos ? std::string_view() : p.substr(slash);
    }
    // the health check, the dashboard's files and a browser's landing (sent to them) need no token
    const bool open = (c.seg.size() == 1 && c.seg[0] == "health") || (!c.seg.empty() && c.seg[0] == "ui") ||
                      (c.seg.empty() && wants_html(req));
    if (!open) {
      auto who = authenticate(svc, req);
      if (!who) {
        auto r = problem(http::status::unauthorized, "unauthorized", "Authentication required",
                         "send 'Authorization: Bearer <token>'");
        r.header("WWW-Authenticate", "Bearer realm=\"liqsphd\"");
        r.route = "auth";
        return r;
      }
      c.who = *who;
    }
    return dispatch(c);
  } catch (const DbError& e) {
    // The store gave up (JobStore::Patience) or the disk is full: this one request fails,
    // saying why, and nothing it would have written is half-stored (one transaction).
    if (e.busy())
      return problem(http::status::service_unavailable, "database-busy", "The database is busy", e.what())
          .header("Retry-After", "5");
    if (e.full())
      return problem(http::status::insufficient_storage, "insufficient-storage", "The disk is full", e.what())
          .header("Retry-After", "60");
    return problem(http::status::internal_server_error, "database-error", "Database error", e.what());
  } catch (const std::bad_alloc&) {
    return problem(http::status::service_unavailable, "out-of-memory", "Out of memory",
                   "the daemon could not get the memory for this request; try again later")
        .header("Retry-After", "5");
  } catch (const std::exception& e) {
    return problem(http::status::internal_server_error, "internal", "Internal error", e.what());
  }
}

}  // namespace

Reply route(Service& svc, const Request& req) {
  Reply r = route_checked(svc, req);
  try {
    add_cors(svc.config, req, r);
    if (r.stream)
      for (const auto& [k, v] : r.headers) r.stream->extra_headers += k + ": " + v + "\r\n";
  } catch (const std::exception&) {
    // Only an allocation can fail here; the answer goes out without CORS headers.
  }
  return r;
}

}  // namespace liqsphd
