// Routes: results index, HDF5/XDMF downloads (strong ETag, byte ranges), probe histories
// (JSON, CSV) and snapshots (JSON). Files are only ever the fixed names below inside the
// job's own folder: nothing in the request path becomes part of a file path.
//
// One rule for every result route (README, "The service"):
//  - before the job's run has begun (no run header yet: queued, or failed in set-up) and
//    after it was dismissed (its files are gone), every route is 404 result-not-ready;
//  - once the run has begun, every route answers. Until the job finished (successful or
//    failed) the answer is partial: `"partial": true` in a JSON body, `Result-Partial:
//    true` on every answer (CSV too) and `Cache-Control: no-cache`, since it will grow;
//  - results.h5 and results.xdmf are the exception: they are written in place and are
//    downloadable (404 result-not-ready before) only once the job finished; the index
//    lists only the links that answer now.
#include <sys/stat.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>

#include "api/snapshot_formats.hpp"
#include "api/status_json.hpp"
#include "server/json_text.hpp"
#include "server/problem.hpp"
#include "server/routes.hpp"
#include "server/probe_reader.hpp"
#include "server/snapshot_reader.hpp"

namespace liqsphd {

using nlohmann::json;

namespace {

bool finished(const JobRow& r) { return r.status == "successful" || r.status == "failed"; }

Reply not_ready(const JobRow& row, const std::string& why) {
  return problem(http::status::not_found, problem_type::kResultNotReady, "Result not ready",
                 "job '" + row.id + "' is " + row.status + "; " + why);
}

// The rule's first part: nullopt when the job has results to show (perhaps partial).
std::optional<Reply> no_results(const JobRow& row) {
  if (row.status == "dismissed") return dismissed_job(row.id);
  if (row.header_json.empty())
    return not_ready(row, finished(row) ? "its run never began, so it has no results"
                                        : "results appear once its run has begun");
  return std::nullopt;
}

// The rule's second part: mark an answer about a job that is still going.
Reply marked(Reply r, const JobRow& row) {
  if (!finished(row)) r.header("Result-Partial", "true").header("Cache-Control", "no-cache");
  return r;
}
Reply marked(json body, const JobRow& row) {
  body["partial"] = !finished(row);
  return marked(json_reply(body), row);
}

// The result file as it stands: results.h5 after the run, results.h5.partial during it.
std::filesystem::path live_h5(const std::filesystem::path& dir) {
  std::error_code ec;
  if (std::filesystem::exists(dir / "results.h5", ec)) return dir / "results.h5";
  return dir / "results.h5.partial";
}

struct ByteRange {
  std::uint64_t first = 0, last = 0;
};
enum class RangeParse { None, One, Unsatisfiable };

// One range of "bytes=a-b", "bytes=a-" or "bytes=-n". Several ranges are answered with the
// whole file (RFC 9110 lets a server ignore Range), as is any other unit.
RangeParse parse_range(std::string_view v, std::uint64_t size, ByteRange& r) {
  if (!v.starts_with("bytes=")) return RangeParse::None;
  v.remove_prefix(6);
  if (v.find(',') != std::string_view::npos) return RangeParse::None;
  const auto dash = v.find('-');
  if (dash == std::string_view::npos) return RangeParse::None;
  auto num = [](std::string_view s, std::uint64_t& out) {
    auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
    return ec == std::errc() && p == s.data() + s.size() && !s.empty();
  };
  const auto a = v.substr(0, dash), b = v.substr(dash + 1);
  std::uint64_t x = 0, y = 0;
  if (a.empty()) {
    if (!num(b, y)) return RangeParse::None;
    if (y == 0 || size == 0) return RangeParse::Unsatisfiable;
    r = {size - std::min(y, size), size - 1};
    return RangeParse::One;
  }
  if (!num(a, x)) return RangeParse::None;
  if (!b.empty() && (!num(b, y) || y < x)) return RangeParse::None;
  if (x >= size) return RangeParse::Unsatisfiable;
  r = {x, b.empty() ? size - 1 : std::min(y, size - 1)};
  return RangeParse::One;
}

// If-None-Match (RFC 9110 §13.1.2): "*" matches any current file; otherwise a list of
// entity tags, compared weakly (W/ ignored). A tag is read up to its closing quote, so a
// comma inside one does not split it.
bool none_match_hits(std::string_view v, const std::string& etag) {
  const auto trim = [](std::string_view s) {
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
    return s;
  };
  if (trim(v) == "*") return true;
  while (!v.empty()) {
    v = trim(v);
    if (v.starts_with(',')) {
      v.remove_prefix(1);
      continue;
    }
    if (v.starts_with("W/")) v.remove_prefix(2);
    if (!v.starts_with('"')) return false;  // not a list of entity tags: no match
    const auto close = v.find('"', 1);
    if (close == std::string_view::npos) return false;
    if (v.substr(0, close + 1) == etag) return true;
    v.remove_prefix(close + 1);
  }
  return false;
}

Reply download(Ctx& c, const std::filesystem::path& path, const char* type) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode))
    return problem(http::status::not_found, "not-found", "No such result file", "the run wrote no such file");
  const auto size = static_cast<std::uint64_t>(st.st_size);
  // Strong: the files never change once the run finished; a rerun gives a new inode/mtime.
  std::ostringstream tag;
  tag << '"' << std::hex << st.st_ino << '-' << size << '-' << st.st_mtim.tv_sec << '.' << st.st_mtim.tv_nsec << '"';
  const std::string etag = tag.str();
  Reply r;
  r.content_type = type;
  r.header("ETag", etag).header("Accept-Ranges", "bytes");
  if (auto it = c.req.find(http::field::if_none_match);
      it != c.req.end() && none_match_hits(std::string_view(it->value().data(), it->value().size()), etag)) {
    r.status = http::status::not_modified;
    return r;
  }
  ByteRange br{0, size ? size - 1 : 0};
  bool partial = false;
  if (auto it = c.req.find(http::field::range); it != c.req.end()) {
    bool honour = true;
    if (auto ir = c.req.find(http::field::if_range); ir != c.req.end()) honour = std::string(ir->value()) == etag;
    if (honour) {
      switch (parse_range(std::string_view(it->value().data(), it->value().size()), size, br)) {
        case RangeParse::None: break;
        case RangeParse::One: partial = true; break;
        case RangeParse::Unsatisfiable: {
          auto p = problem(http::status::range_not_satisfiable, "range-not-satisfiable", "Range not satisfiable",
                           "the file has " + std::to_string(size) + " bytes");
          p.header("Content-Range", "bytes */" + std::to_string(size));
          return p;
        }
      }
    }
  }
  if (partial) {
    r.status = http::status::partial_content;
    r.header("Content-Range", "bytes " + std::to_string(br.first) + "-" + std::to_string(br.last) + "/" +
                                  std::to_string(size));
    r.file = FileRange{path, br.first, br.last - br.first + 1};
  } else {
    r.file = FileRange{path, 0, size};
  }
  return r;
}

// Every probe sample of the job's current attempt, from its event log, by probe name.
struct ProbeHistory {
  json quantities = json::array();
  json coordinates;  // samples x [x, y, z] (a line probe), [[x, y, z]] (a particle's start), or null
  std::string kind;
  std::vector<double> time;
  std::vector<json> values;  // one object {quantity: value} a sample
};

// The events of `type` that make up the run as it stands. A later attempt supersedes an
// earlier one from its own first key on (key: a sample's time, a snapshot's index): a
// re-queued run starts again at 0 and replaces everything, a resumed one goes on from its
// checkpoint and keeps what came before it.
struct Keyed {
  int attempt;
  double key;
  json item;
};
std::vector<json> current_run(std::vector<Keyed> all) {
  std::map<int, double> first;
  for (const auto& k : all) {
    auto [it, fresh] = first.emplace(k.attempt, k.key);
    if (!fresh) it->second = std::min(it->second, k.key);
  }
  std::vector<json> out;
  for (const auto& k : all) {
    auto later = first.upper_bound(k.attempt);
    double cutoff = INFINITY;
    for (; later != first.end(); ++later) cutoff = std::min(cutoff, later->second);
    if (k.key < cutoff) out.push_back(k.item);
  }
  return out;
}

std::map<std::string, ProbeHistory> probe_histories(Ctx& c, const JobRow& row) {
  std::map<std::string, ProbeHistory> out;
  auto header = json::parse(row.header_json.empty() ? "{}" : row.header_json, nullptr, false);
  if (header.is_object())
    for (const auto& p : header.value("probes", json::array())) {
      auto& h = out[p.value("name", "")];
      h.kind = p.value("kind", "");
      h.quantities = p.value("quantities", json::array());
      if (p.contains("coordinates")) h.coordinates = p["coordinates"];
    }
  std::vector<Keyed> all;
  for (const auto& e : c.svc.store.events_of(row.id, -1, "probe")) {
    auto j = json::parse(e.data, nullptr, false);
    if (!j.is_object()) continue;
    for (const auto& s : j.value("samples", json::array())) all.push_back({e.attempt, s.value("time", 0.0), s});
  }
  for (const auto& s : current_run(std::move(all))) {
    auto it = out.find(s.value("probe", ""));
    if (it == out.end()) continue;
    it->second.time.push_back(s.value("time", 0.0));
    // A sample too large for an event: its values are only in the result file (null here).
    it->second.values.push_back(s.value("in_results_file", false) ? json(nullptr) : s.value("values", json::object()));
  }
  return out;
}

// The samples of probe `name` whose values are only in the result file, read from it.
void fill_from_file(Ctx& c, const JobRow& row, const std::string& name, ProbeHistory& h) {
  std::vector<double> times;
  for (std::size_t i = 0; i < h.values.size(); ++i)
    if (h.values[i].is_null()) times.push_back(h.time[i]);
  if (times.empty()) return;
  const auto rows = read_probe_rows(live_h5(c.svc.executor->job_dir(row.id)), name, times);
  for (std::size_t i = 0; i < h.values.size(); ++i)
    if (h.values[i].is_null()) {
      auto r = rows.find(h.time[i]);
      h.values[i] = r == rows.end() ? json::object() : r->second;
    }
}

// Numbers in a history: a time and each quantity's width a sample.
double history_values(const ProbeHistory& h) {
  double width = 1;
  for (const auto& q : h.quantities) width += q.value("width", 1);
  return width * static_cast<double>(h.time.size());
}

std::string csv_number(const json& v) { return v.is_number() ? v.dump() : ""; }

// A result reply over max-reply-values numbers, refused before its values are read: as
// text it would be ~20 bytes a number, built whole in memory.
Reply too_large(const std::string& what, double values, double max_values, const std::string& how) {
  char n[32], m[32];
  std::snprintf(n, sizeof n, "%.0f", values);
  std::snprintf(m, sizeof m, "%.0f", max_values);
  return problem(http::status::payload_too_large, "reply-too-large", "Reply too large",
                 what + " would be " + n + " numbers, over this service's max-reply-values of " + m + "; " + how);
}

}  // namespace

Reply results_index(Ctx& c, const std::string& id) {
  auto row = visible_job(c, id);
  if (!row) return no_such_job(id);
  if (auto refused = no_results(*row)) return std::move(*refused);
  const std::string self = c.base() + "/jobs/" + id + "/results";
  auto link = [](std::string href, const char* rel, const char* type, std::string title) {
    return json{{"href", std::move(href)}, {"rel", rel}, {"type", type}, {"title", std::move(title)}};
  };
  json links = json::array();
  const auto dir = c.svc.executor->job_dir(id);
  std::error_code ec;
  if (finished(*row) && std::filesystem::is_regular_file(dir / "results.h5", ec))
    links.push_back(link(self + "/results.h5", "enclosure", "application/x-hdf5", "HDF5 result file"));
  if (finished(*row) && std::filesystem::is_regular_file(dir / "results.xdmf", ec))
    links.push_back(link(self + "/results.xdmf", "alternate", "application/xml", "XDMF sidecar for ParaView"));
  links.push_back(link(self + "/probes", "related", "application/json", "probe histories"));
  links.push_back(link(self + "/snapshots", "related", "application/json", "snapshots"));
  if (finished(*row)) links.push_back(link(self + "/plots", "related", "application/json", "the probes' views as SVG"));
  return marked(json{{"jobID", id}, {"status", row->status}, {"links", links}}, *row);
}

Reply results_file(Ctx& c, const std::string& id, const std::string& file) {
  auto row = visible_job(c, id);
  if (!row) return no_such_job(id);
  const char* type = file == "results.h5" ? "application/x-hdf5" : file == "results.xdmf" ? "application/xml" : nullptr;
  if (!type) return problem(http::status::not_found, "not-found", "No such result", "results.h5 or results.xdmf");
  if (auto refused = no_results(*row)) return std::move(*refused);
  if (!finished(*row)) return not_ready(*row, file + " can be downloaded once the job is successful or failed");
  return download(c, c.svc.executor->job_dir(id) / file, type);
}

Reply probe_list(Ctx& c, const std::string& id) {
  auto row = visible_job(c, id);
  if (!row) return no_such_job(id);
  if (auto refused = no_results(*row)) return std::move(*refused);
  json probes = json::array();
  for (const auto& [name, h] : probe_histories(c, *row)) {
    const std::string href = c.base() + "/jobs/" + id + "/results/probes/" + name;
    probes.push_back({{"name", name}, {"kind", h.kind}, {"quantities", h.quantities}, {"samples", h.time.size()},
                      {"links", json::array({{{"href", href}, {"type", "application/json"}},
                                             {{"href", href + ".csv"}, {"type", "text/csv"}}})}});
  }
  return marked(json{{"jobID", id}, {"probes", probes}}, *row);
}

Reply probe_history(Ctx& c, const std::string& id, const std::string& raw) {
  auto row = visible_job(c, id);
  if (!row) return no_such_job(id);
  if (auto refused = no_results(*row)) return std::move(*refused);
  std::string name = raw;
  // the format from ?format= or the name's .csv or .json, which must not disagree (an unknown
  // ?format= was taken as JSON, and .csv?format=json as CSV)
  std::string format;
  if (const auto f = c.query.find("format"); f != c.query.end()) {
    format = f->second;
    if (format != "json" && format != "csv")
      return problem(http::status::bad_request, "bad-query", "Unknown format",
                     "a probe's format is json (default) or csv, not '" + format + "'");
  }
  std::string suffix;
  for (const char* known : {"csv", "json"})
    if (name.ends_with(std::string(".") + known)) {
      name.resize(name.size() - 1 - std::string(known).size());
      suffix = known;
      break;
    }
  if (!suffix.empty() && !format.empty() && suffix != format)
    return problem(http::status::bad_request, "bad-query", "Conflicting format",
                   "the name asks for ." + suffix + " and ?format= for " + format);
  const bool csv = (suffix.empty() ? format : suffix) == "csv";
  auto all = probe_histories(c, *row);
  const auto it = all.find(name);
  if (it == all.end()) return problem(http::status::not_found, "no-such-probe", "No such probe", "no probe '" + name + "'");
  auto& h = it->second;
  const double max_values = c.svc.config.limits.max_reply_values;
  if (const double n = history_values(h); n > max_values)
    return too_large("the history of probe '" + name + "'", n, max_values,
                     "download results.h5 (byte ranges are served; the probe is /probes/" + name +
                         ") once the job finished");
  fill_from_file(c, *row, name, h);
  if (!csv) {
    // Written as text, members in the order nlohmann's object gave them before.
    std::set<std::string> names;
    for (const auto& q : h.quantities) names.insert(q.value("name", ""));
    std::string o = "{\"kind\":";
    json_text::string(o, h.kind);
    o += finished(*row) ? ",\"partial\":false" : ",\"partial\":true";
    o += ",\"probe\":";
    json_text::string(o, name);
    if (!h.coordinates.is_null()) o += ",\"coordinates\":" + liqsph::api::dump(h.coordinates);
    o += ",\"quantities\":" + liqsph::api::dump(h.quantities) + ",\"time\":[";
    for (std::size_t i = 0; i < h.time.size(); ++i) {
      if (i) o += ',';
      json_text::number(o, h.time[i]);
    }
    o += "],\"values\":{";
    bool first = true;
    for (const auto& qn : names) {
      if (!first) o += ',';
      first = false;
      json_text::string(o, qn);
      o += ":[";
      for (std::size_t i = 0; i < h.values.size(); ++i) {
        if (i) o += ',';
        const auto v = h.values[i].find(qn);
        o += v == h.values[i].end() ? "null" : liqsph::api::dump(*v);
      }
      o += ']';
    }
    o += "}}";
    Reply r;
    r.body = std::move(o);
    return marked(std::move(r), *row);
  }
  std::ostringstream o;
  o << "time";
  for (const auto& q : h.quantities) {
    const int w = q.value("width", 1);
    const std::string qn = q.value("name", "");
    // a line probe's sample k is named by where it sits: NAME[k]@x=..;y=..
    const bool along_line = h.kind == "line" && h.coordinates.is_array() && static_cast<int>(h.coordinates.size()) == w;
    for (int k = 0; k < w; ++k) {
      o << ',' << qn << (w > 1 ? "[" + std::to_string(k) + "]" : "");
      if (along_line) {
        const json& c = h.coordinates[static_cast<std::size_t>(k)];
        o << "@x=" << c[0].dump() << ";y=" << c[1].dump();
        if (c.size() > 2 && c[2].is_number() && c[2].get<double>() != 0) o << ";z=" << c[2].dump();
      }
    }
  }
  o << "\n";
  for (std::size_t i = 0; i < h.time.size(); ++i) {
    o << json(h.time[i]).dump();
    for (const auto& q : h.quantities) {
      const auto& v = h.values[i].value(q.value("name", ""), json(nullptr));
      const int w = q.value("width", 1);
      for (int k = 0; k < w; ++k) o << ',' << (v.is_array() ? csv_number(k < int(v.size()) ? v[k] : json()) : csv_number(v));
    }
    o << "\n";
  }
  Reply r;
  r.content_type = "text/csv; charset=utf-8";
  r.body = o.str();
  return marked(std::move(r), *row);
}

Reply snapshot_list(Ctx& c, const std::string& id) {
  auto row = visible_job(c, id);
  if (!row) return no_such_job(id);
  if (auto refused = no_results(*row)) return std::move(*refused);
  std::vector<Keyed> all;
  for (const auto& e : c.svc.store.events_of(id, -1, "snapshot")) {
    auto j = json::parse(e.data, nullptr, false);
    if (j.is_object()) all.push_back({e.attempt, j.value("index", 0.0), j});
  }
  return marked(json{{"jobID", id}, {"snapshots", current_run(std::move(all))}}, *row);
}

Reply snapshot_data(Ctx& c, const std::string& id, const std::string& index) {
  auto row = visible_job(c, id);
  if (!row) return no_such_job(id);
  std::size_t k = 0;
  auto [p, ec] = std::from_chars(index.data(), index.data() + index.size(), k);
  if (ec != std::errc() || p != index.data() + index.size() || k > 999999)
    return problem(http::status::not_found, "no-such-snapshot", "No such snapshot", "snapshots are numbered 0, 1, ...");
  if (auto refused = no_results(*row)) return std::move(*refused);
  std::vector<std::string> only;
  if (auto it = c.query.find("fields"); it != c.query.end()) {
    std::stringstream ss(it->second);
    for (std::string f; std::getline(ss, f, ',');) only.push_back(f);
  }
  const double max_values = c.svc.config.limits.max_reply_values;
  auto snap = read_snapshot(live_h5(c.svc.executor->job_dir(id)), k, only, id, !finished(*row), max_values);
  if (snap.status == SnapshotText::Status::Missing)
    return problem(http::status::not_found, "no-such-snapshot", "No such snapshot", "snapshot " + index + " was not written");
  if (snap.status == SnapshotText::Status::NotHeld) {
    auto list = [](const std::vector<std::string>& names) {
      std::string out;
      for (const auto& n : names) out += (out.empty() ? "'" : ", '") + n + "'";
      return out;
    };
    return problem(http::status::bad_request, "bad-query", "Unknown field",
                   "snapshot " + index + " holds no field " + list(snap.not_held) + "; it holds " + list(snap.held) +
                       " (the case's output.snapshot_fields choose them)");
  }
  if (snap.status == SnapshotText::Status::TooLarge)
    return too_large("snapshot " + index + (only.empty() ? " with all its fields" : " with the fields asked for"),
                     snap.values, max_values,
                     "ask for fewer fields with ?fields=NAME,... (position is always included), or download "
                     "results.h5 (byte ranges are served) once the job finished");
  Reply r;
  if (auto f = c.query.find("format"); f != c.query.end() && f->second != "json") {
    // CSV and VTU from the same document (api/snapshot_formats.hpp)
    if (f->second != "csv" && f->second != "vtu")
      return problem(http::status::bad_request, "bad-query", "Unknown format", "format is json (default), csv or vtu");
    const json doc = json::parse(snap.json);
    r.body = f->second == "csv" ? liqsph::api::snapshot_csv(doc) : liqsph::api::snapshot_vtu(doc);
    r.content_type = f->second == "csv" ? "text/csv; charset=utf-8" : "application/xml";
    r.header("Content-Disposition", "attachment; filename=\"snapshot-" + index + "." + f->second + "\"");
    return marked(std::move(r), *row);
  }
  r.body = std::move(snap.json);
  return marked(std::move(r), *row);
}

}  // namespace liqsphd
