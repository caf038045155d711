// Routes: landing page, conformance, process list and description, the case schema, the
// shipped cases, health and metrics.
#include <fstream>
#include <sstream>

#include "api/case_parser.hpp"
#include "api/status_json.hpp"
#include "server/problem.hpp"
#include "server/routes.hpp"

namespace liqsphd {

using nlohmann::json;

namespace {
json link(const std::string& href, const char* rel, const char* type, const char* title) {
  return {{"href", href}, {"rel", rel}, {"type", type}, {"title", title}};
}
json process_summary(const std::string& base) {
  return {{"id", "sph"},
          {"title", "SPH simulation of liquefied soil"},
          {"description", "Runs one liqsph case (the inputs are the members of the case schema) and returns an HDF5 "
                          "result file with an XDMF sidecar, probe histories and snapshots."},
          {"version", "0.1.0"},
          {"jobControlOptions", json::array({"async-execute", "dismiss"})},
          {"outputTransmission", json::array({"reference"})},
          {"links", json::array({link(base + "/processes/sph", "self", "application/json", "process description"),
                                 link(base + "/processes/sph/execution",
                                      "http://www.opengis.net/def/rel/ogc/1.0/execute", "application/json",
                                      "execute")})}};
}
}  // namespace

Reply landing(Ctx& c) {
  const auto b = c.base();
  return json_reply(
      {{"title", "liqsphd"},
       {"description", "SPH simulation service for liquefied soil (OGC API - Processes 1.0)"},
       {"links", json::array({link(b + "/", "self", "application/json", "this document"),
                              link(b + "/conformance", "http://www.opengis.net/def/rel/ogc/1.0/conformance",
                                   "application/json", "conformance classes"),
                              link(b + "/processes", "http://www.opengis.net/def/rel/ogc/1.0/processes",
                                   "application/json", "processes"),
                              link(b + "/jobs", "http://www.opengis.net/def/rel/ogc/1.0/job-list", "application/json",
                                   "jobs"),
                              link(b + "/schemas/case", "describedby", "application/schema+json", "case schema"),
                              link(b + "/schemas/study", "describedby", "application/schema+json", "study schema"),
                              link(b + "/cases", "related", "application/json", "shipped cases"),
                              link(b + "/health", "status", "application/json", "health"),
                              link(b + "/metrics", "related", "text/plain", "Prometheus metrics")})}});
}

Reply conformance(Ctx&) {
  const std::string p = "http://www.opengis.net/spec/ogcapi-processes-1/1.0/conf/";
  return json_reply({{"conformsTo", json::array({p + "core", p + "json", p + "job-list", p + "dismiss"})}});
}

Reply process_list(Ctx& c) {
  return json_reply({{"processes", json::array({process_summary(c.base()), study_process_summary(c.base())})},
                     {"links", json::array({link(c.base() + "/processes", "self", "application/json", "processes")})}});
}

json process_inputs(const json& schema, const std::string& schema_href) {
  json inputs = json::object();
  const auto required = schema.value("required", json::array());
  for (const auto& [name, prop] : schema["properties"].items()) {
    const bool req = std::find(required.begin(), required.end(), name) != required.end();
    // The member's own schema refers to its schema's definitions: point at it there.
    inputs[name] = {{"title", name},
                    {"description", prop.value("description", "")},
                    {"minOccurs", req ? 1 : 0},
                    {"maxOccurs", 1},
                    {"schema", {{"$ref", schema_href + "#/properties/" + name}}}};
  }
  return inputs;
}

Reply process_description(Ctx& c) {
  static const json schema = json::parse(liqsph::api::case_schema_text());
  json d = process_summary(c.base());
  d["inputs"] = process_inputs(schema, c.base() + "/schemas/case");
  d["outputs"] = {{"results", {{"title", "HDF5 result file (with XDMF sidecar)"},
                               {"schema", {{"type", "string"}, {"contentMediaType", "application/x-hdf5"}}}}}};
  return json_reply(d);
}

Reply case_schema(Ctx&) {
  Reply r;
  r.content_type = "application/schema+json";
  r.body = liqsph::api::case_schema_text();
  return r;
}

namespace {
std::vector<std::string> case_names(const std::filesystem::path& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec))
    if (e.is_regular_file() && e.path().extension() == ".json") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}
}  // namespace

std::optional<nlohmann::json> shipped_case(const std::filesystem::path& dir, const std::string& name) {
  // only names listed by /cases: a name cannot reach outside the cases folder
  const auto names = case_names(dir);
  if (std::find(names.begin(), names.end(), name) == names.end()) return std::nullopt;
  std::ifstream in(dir / (name + ".json"), std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  try {
    return nlohmann::json::parse(ss.str());
  } catch (const nlohmann::json::exception&) {
    return std::nullopt;
  }
}

Reply case_list(Ctx& c) {
  json list = json::array();
  const auto model = calibrated_cost_model(c.svc);
  for (const auto& n : case_names(c.svc.config.cases_dir)) {
    json entry{{"name", n}, {"href", c.base() + "/cases/" + n}};
    if (const auto doc = shipped_case(c.svc.config.cases_dir, n)) {
      entry["description"] = doc->value("description", std::string());
      try {
        entry["cost"] = rough_cost(c.svc, liqsph::api::parse_case(*doc), model);
      } catch (const std::exception& e) {
        entry["problem"] = e.what();  // a broken file in the cases folder: listed, with why
      }
      const json end = doc->contains("numerics") ? (*doc)["numerics"].value("end_time", json(nullptr)) : json(nullptr);
      entry["run"] = {{"href", c.base() + "/jobs"}, {"method", "POST"},
                      {"body", {{"case", n}, {"patch", {{"numerics", {{"end_time", end}}}}}}},
                      {"title", "submit by name; the patch (a JSON Merge Patch, RFC 7396) changes any member, e.g. the end time"}};
    }
    list.push_back(entry);
  }
  return json_reply({{"cases", list}});
}

Reply case_file(Ctx& c, const std::string& raw) {
  std::string name = raw.ends_with(".json") ? raw.substr(0, raw.size() - 5) : raw;
  // Only names listed by /cases: a path cannot reach outside the cases folder.
  const auto names = case_names(c.svc.config.cases_dir);
  if (std::find(names.begin(), names.end(), name) == names.end())
    return problem(http::status::not_found, "no-such-case", "No such case", "see GET /cases");
  std::ifstream in(c.svc.config.cases_dir / (name + ".json"), std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  Reply r;
  r.body = ss.str();
  return r;
}

// What an operator (or a load balancer) needs at a glance: whether the database answers,
// whether work is taken and, if not, why. 200 while reads are served (even when work is
// refused: a full disk, a drain); 503 when the database itself does not answer.
Reply health(Ctx& c) {
  json reasons = json::array();
  json database = {{"state", "ok"}};
  std::map<std::string, std::int64_t> counts;
  try {
    counts = c.svc.store.count_by_status();
  } catch (const std::exception& e) {
    database = {{"state", "error"}, {"detail", e.what()}};
    reasons.push_back(std::string("the database does not answer: ") + e.what());
  }
  if (const auto gone = c.svc.store.file_problem(); !gone.empty()) {
    database = {{"state", "missing"}, {"detail", gone}};
    reasons.push_back(gone);
  }
  // Writes that gave up lately (a lock held by another process, a full disk) while reads
  // still answer: say so, or /health would look fine while every submission fails.
  const auto failure = c.svc.store.last_write_failure();
  const bool writes_failing = failure.at > 0 && JobStore::now() - failure.at < 60;
  if (writes_failing && database["state"] == "ok") {
    database = {{"state", "writes-failing"}, {"detail", failure.what}, {"since", rfc3339(failure.at)}};
    reasons.push_back("database writes failed in the last minute: " + failure.what);
  }
  auto refusal = c.svc.disk.refusal();
  const auto free = c.svc.disk.free_bytes();
  if (refusal.empty() && free < (std::uint64_t{1} << 20))
    refusal = "the data folder is full (" + human_bytes(free) + " free)";
  if (!refusal.empty()) reasons.push_back(refusal);
  if (c.svc.draining) reasons.push_back("draining: the daemon is shutting down");
  const std::string executor_problem = c.svc.executor->problem();
  if (!executor_problem.empty()) reasons.push_back(executor_problem);
  if (c.svc.orphan_job_folders > 0)
    reasons.push_back(std::to_string(c.svc.orphan_job_folders) +
                      " job folder(s) under jobs/ have no job in the database (found at start-up)");
  const bool db_ok = database["state"] == "ok" || database["state"] == "writes-failing";
  const bool accepting = db_ok && !writes_failing && refusal.empty() && !c.svc.draining;
  const char* status = !db_ok ? "unavailable" : c.svc.draining ? "draining" : reasons.empty() ? "ok" : "degraded";
  json disk = {{"min_free_bytes", c.svc.disk.min_free_bytes()}};
  if (free != UINT64_MAX) disk["free_bytes"] = free;
  json body = {{"status", status},
               {"accepting_jobs", accepting},
               {"reasons", reasons},
               {"database", database},
               {"disk", disk},
               {"executor", {{"name", c.svc.executor->name()},
                             {"state", executor_problem.empty() ? "ok" : executor_problem}}},
               {"running", c.svc.executor->running()}};
  if (c.svc.config.executor == "local") body["workers"] = c.svc.config.workers;
  if (db_ok) body["queued"] = counts["accepted"];
  return json_reply(body, db_ok ? http::status::ok : http::status::service_unavailable);
}

Reply metrics_text(Ctx& c) {
  std::ostringstream o;
  const auto counts = c.svc.store.count_by_status();
  o << "# HELP liqsphd_queue_depth Accepted jobs waiting for a worker.\n# TYPE liqsphd_queue_depth gauge\n"
    << "liqsphd_queue_depth " << counts.at("accepted") << "\n";
  o << "# HELP liqsphd_jobs Jobs in the store by status.\n# TYPE liqsphd_jobs gauge\n";
  for (const auto& [s, n] : counts) o << "liqsphd_jobs{status=\"" << s << "\"} " << n << "\n";
  o << "# HELP liqsphd_workers_busy Workers running a job.\n# TYPE liqsphd_workers_busy gauge\n"
    << "liqsphd_workers_busy " << c.svc.executor->running() << "\n";
  o << c.svc.metrics.render();
  Reply r;
  r.content_type = "text/plain; version=0.0.4; charset=utf-8";
  r.body = o.str();
  return r;
}

}  // namespace liqsphd
