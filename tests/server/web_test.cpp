// No control from a web page (issue 8 section 4), and the one rule of the result routes
// (section 5), against a real daemon: DNS rebinding (a foreign Host) is 421 and changes
// nothing, a case without a JSON media type is 415 and stores nothing, a foreign Origin
// cannot change state, configured origins get proper CORS, ambiguous framing (two
// Authorization fields, an unknown Transfer-Encoding) is 400 and closes the connection,
// If-None-Match honours "*" and lists, and every result route follows the documented rule
// while a job runs, before it starts, after it is dismissed and once it finished.
#include <gtest/gtest.h>

#include <set>
#include <sstream>

#include "daemon.hpp"

using namespace svctest;
using nlohmann::json;

namespace {

const std::string kNotReady = "http://www.opengis.net/def/exceptions/ogcapi-processes-1/1.0/result-not-ready";

// A request with exactly the Host (none when empty) and headers given.
std::string raw(const std::string& method, const std::string& target, const std::string& host,
                const Headers& headers = {}, const std::string& body = "") {
  std::string r = method + " " + target + " HTTP/1.1\r\n";
  if (!host.empty()) r += "Host: " + host + "\r\n";
  r += "Connection: close\r\n";
  for (const auto& [k, v] : headers) r += k + ": " + v + "\r\n";
  if (!body.empty() || method == "POST") r += "Content-Length: " + std::to_string(body.size()) + "\r\n";
  return r + "\r\n" + body;
}

std::string problem_type(const Response& r) {
  auto j = json::parse(r.body, nullptr, false);
  return j.is_object() ? j.value("type", "") : "";
}

std::string submit(const Daemon& d, const std::string& body, const Headers& h = {}) {
  auto r = d.post("/jobs", body, h);
  EXPECT_EQ(r.status, 201) << r.body;
  return r.status == 201 ? r.json()["jobID"].get<std::string>() : "";
}

std::size_t job_count(const Daemon& d, const Headers& h = {}) { return d.get("/jobs", h).json()["jobs"].size(); }

TEST(Web, DnsRebindingHostIsMisdirectedAndChangesNothing) {
  auto root = make_temp_dir("web-host");
  Daemon d(root, {"--allowed-hosts", "sph.example.org, ops.example.org:9000"});
  const auto id = submit(d, source_file("tests/server/data/tiny.json"));
  ASSERT_EQ(d.wait_done(id)["status"], "successful");
  const std::string port = std::to_string(d.port());
  // The repro of the issue: a page on evil.example rebinds its name to 127.0.0.1.
  auto del = raw_request(d.port(), raw("DELETE", "/jobs/" + id, "evil.example:" + port));
  EXPECT_EQ(del.status, 421) << del.raw;
  EXPECT_EQ(del.header("content-type"), "application/problem+json");
  EXPECT_EQ(problem_type(del), "/problems/misdirected-request");
  EXPECT_NE(del.json()["detail"].get<std::string>().find("evil.example"), std::string::npos);
  EXPECT_EQ(raw_request(d.port(), raw("GET", "/jobs", "evil.example:" + port)).status, 421);
  EXPECT_EQ(raw_request(d.port(), raw("GET", "/jobs", "127.0.0.1.evil.example")).status, 421);
  EXPECT_EQ(d.get("/jobs/" + id).json()["status"], "successful") << "the job was not dismissed";
  // The loopback names (any port), the configured names, and HTTP/1.1 without a Host.
  for (const std::string& host : std::vector<std::string>{"localhost:" + port, "127.0.0.1", "[::1]:" + port, "LocalHost", "sph.example.org:443",
                                 "ops.example.org:9000"})
    EXPECT_EQ(raw_request(d.port(), raw("GET", "/jobs/" + id, host)).status, 200) << host;
  EXPECT_EQ(raw_request(d.port(), raw("GET", "/jobs", "ops.example.org:9001")).status, 421) << "port-bound entry";
  auto none = raw_request(d.port(), raw("GET", "/jobs", ""));
  EXPECT_EQ(none.status, 400);
  EXPECT_EQ(problem_type(none), "/problems/missing-host");
  EXPECT_EQ(raw_request(d.port(), "GET /health HTTP/1.0\r\n\r\n").status, 200) << "HTTP/1.0 may omit Host";
  EXPECT_EQ(d.terminate(), 0);
  fs::remove_all(root);
}

TEST(Web, WildcardAddressNeedsAllowedHostsAndStarNeedsTokens) {
  auto root = make_temp_dir("web-cfg");
  try {
    Daemon d(root, {"--address", "0.0.0.0", "--token", "alice:secret-123456"});
    ADD_FAILURE() << "liqsphd started on 0.0.0.0 without allowed-hosts";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("allowed-hosts"), std::string::npos) << e.what();
  }
  try {
    Daemon d(root, {"--allowed-hosts", "*"});
    ADD_FAILURE() << "liqsphd accepted allowed-hosts = * without tokens";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("DNS rebinding"), std::string::npos) << e.what();
  }
  for (const char* origin : {"*", "https://dash.example.org/app", "dash.example.org"}) {
    try {
      Daemon d(root, {"--allowed-origins", origin});
      ADD_FAILURE() << "liqsphd accepted allowed-origins = " << origin;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("allowed-origins"), std::string::npos) << e.what();
    }
  }
  fs::remove_all(root);
}

TEST(Web, CaseWithoutJsonMediaTypeIs415AndStoresNothing) {
  auto root = make_temp_dir("web-type");
  Daemon d(root);
  const auto tiny = source_file("tests/server/data/tiny.json");
  const std::string execute = json{{"inputs", json::parse(tiny)}}.dump();
  struct Try {
    std::string target, body;
    Headers h;
  };
  const std::vector<Try> tries = {
      {"/jobs", tiny, {{"Content-Type", "application/x-www-form-urlencoded"}}},  // a cross-site <form>
      {"/jobs", tiny, {}},                                                        // curl -d without -H
      {"/jobs", tiny, {{"Content-Type", "text/plain;charset=UTF-8"}}},           // a "simple" fetch()
      {"/jobs", tiny, {{"Content-Type", "multipart/form-data; boundary=x"}}},
      {"/jobs", tiny, {{"Content-Type", "application/jsonx"}}},
      {"/processes/sph/execution", execute, {{"Content-Type", "application/x-www-form-urlencoded"}}},
      {"/processes/sph/execution", execute, {}},
  };
  for (const auto& t : tries) {
    auto r = raw_request(d.port(), raw("POST", t.target, "127.0.0.1", t.h, t.body));
    EXPECT_EQ(r.status, 415) << t.target << " " << (t.h.empty() ? "(none)" : t.h[0].second) << "\n" << r.raw;
    EXPECT_EQ(problem_type(r), "/problems/unsupported-media-type");
    EXPECT_EQ(r.header("accept-post"), "application/json");
  }
  EXPECT_EQ(job_count(d), 0u) << "nothing stored";
  // JSON under its parameters and the +json suffix are JSON.
  EXPECT_FALSE(submit(d, tiny, {{"Content-Type", "application/json; charset=utf-8"}}).empty());
  EXPECT_FALSE(submit(d, tiny, {{"Content-Type", "Application/Vnd.Liqsph+JSON"}}).empty());
  EXPECT_EQ(job_count(d), 2u);
  EXPECT_EQ(d.terminate(), 0);
  fs::remove_all(root);
}

TEST(Web, ForeignOriginCannotChangeState) {
  auto root = make_temp_dir("web-origin");
  Daemon d(root);
  const auto tiny = source_file("tests/server/data/tiny.json");
  const auto id = submit(d, tiny);
  const Headers evil{{"Origin", "http://evil.example"}};
  auto post = d.post("/jobs", tiny, evil);
  EXPECT_EQ(post.status, 403) << post.raw;
  EXPECT_EQ(problem_type(post), "/problems/forbidden-origin");
  EXPECT_EQ(d.post("/processes/sph/execution", json{{"inputs", json::parse(tiny)}}.dump(), evil).status, 403);
  EXPECT_EQ(d.del("/jobs/" + id, evil).status, 403);
  EXPECT_EQ(d.del("/jobs/" + id, {{"Origin", "null"}}).status, 403) << "a sandboxed page";
  EXPECT_EQ(job_count(d), 1u);
  EXPECT_NE(d.get("/jobs/" + id).json()["status"], "dismissed");
  // Reading is not changing: a foreign page's GET is answered, without CORS headers, so its
  // browser does not hand the answer to the page.
  auto get = d.get("/jobs/" + id, evil);
  EXPECT_EQ(get.status, 200);
  EXPECT_EQ(get.header("access-control-allow-origin"), "");
  // A page served by this very server (Origin = http://<Host>) is same-origin.
  const Headers self{{"Origin", "http://127.0.0.1"}};
  EXPECT_EQ(d.post("/jobs", tiny, self).status, 201);
  EXPECT_EQ(d.del("/jobs/" + id, self).status, 200);
  EXPECT_EQ(d.terminate(), 0);
  fs::remove_all(root);
}

TEST(Web, ConfiguredOriginGetsCorsAndOthersNothing) {
  auto root = make_temp_dir("web-cors");
  const std::string dash = "https://dash.example.org";
  Daemon d(root, {"--allowed-origins", dash + ", http://localhost:3000", "--token", "alice:secret-123456"});
  const Headers auth{{"Authorization", "Bearer secret-123456"}};
  // The preflight carries no credentials (browsers never send them there): answered first.
  auto pre = raw_request(d.port(), raw("OPTIONS", "/jobs", "127.0.0.1",
                                       {{"Origin", dash},
                                        {"Access-Control-Request-Method", "POST"},
                                        {"Access-Control-Request-Headers", "authorization,content-type,idempotency-key"}}));
  EXPECT_EQ(pre.status, 204) << pre.raw;
  EXPECT_EQ(pre.header("access-control-allow-origin"), dash);
  EXPECT_EQ(pre.header("content-length"), "");
  for (const char* m : {"GET", "POST", "DELETE"})
    EXPECT_NE(pre.header("access-control-allow-methods").find(m), std::string::npos) << m;
  for (const char* h : {"Authorization", "Content-Type", "Idempotency-Key", "Last-Event-ID"})
    EXPECT_NE(pre.header("access-control-allow-headers").find(h), std::string::npos) << h;
  EXPECT_NE(pre.header("vary").find("Origin"), std::string::npos);
  // The actual request: CORS headers, and the Location the page needs is exposed.
  Headers h = auth;
  h.emplace_back("Origin", dash);
  auto post = d.post("/jobs", source_file("tests/server/data/tiny.json"), h);
  ASSERT_EQ(post.status, 201) << post.raw;
  EXPECT_EQ(post.header("access-control-allow-origin"), dash);
  EXPECT_NE(post.header("access-control-expose-headers").find("Location"), std::string::npos);
  EXPECT_EQ(post.header("vary"), "Origin");
  const std::string id = post.json()["jobID"];
  // The event stream (an EventSource on that page) carries them as well.
  d.wait_done(id, 120, auth);
  Headers hs = auth;
  hs.emplace_back("Origin", dash);
  auto stream = d.get("/jobs/" + id + "/events", hs);
  EXPECT_EQ(stream.status, 200);
  EXPECT_EQ(stream.header("access-control-allow-origin"), dash);
  EXPECT_EQ(stream.header("vary"), "Origin");
  // Errors reach the allowed page too, so it can show why.
  auto unauth = d.get("/jobs", {{"Origin", dash}});
  EXPECT_EQ(unauth.status, 401);
  EXPECT_EQ(unauth.header("access-control-allow-origin"), dash);
  // Another origin: its preflight and its writes are refused, and nothing names it.
  auto other_pre = raw_request(
      d.port(), raw("OPTIONS", "/jobs", "127.0.0.1", {{"Origin", "https://evil.example"}, {"Access-Control-Request-Method", "POST"}}));
  EXPECT_EQ(other_pre.status, 403);
  EXPECT_EQ(other_pre.header("access-control-allow-origin"), "");
  EXPECT_EQ(other_pre.header("access-control-allow-methods"), "");
  Headers evil = auth;
  evil.emplace_back("Origin", "https://evil.example");
  EXPECT_EQ(d.del("/jobs/" + id, evil).status, 403);
  auto read = d.get("/jobs/" + id, evil);
  EXPECT_EQ(read.status, 200);
  EXPECT_EQ(read.header("access-control-allow-origin"), "");
  EXPECT_EQ(read.header("vary"), "Origin") << "caches must not serve one origin's answer to another";
  Headers local = auth;
  local.emplace_back("Origin", "http://localhost:3000");
  EXPECT_EQ(d.del("/jobs/" + id, local).status, 200);
  EXPECT_EQ(d.terminate(), 0);
  fs::remove_all(root);
}

TEST(Web, TwoAuthorizationFieldsAre400NotTheFirst) {
  auto root = make_temp_dir("web-auth");
  Daemon d(root, {"--token", "alice:secret-123456"});
  const std::string good = "Bearer secret-123456", bad = "Bearer wrong-wrong";
  EXPECT_EQ(d.get("/jobs", {{"Authorization", good}}).status, 200);
  EXPECT_EQ(d.get("/jobs", {{"Authorization", bad}}).status, 401);
  for (const auto& [first, second] : {std::pair{good, bad}, std::pair{bad, good}, std::pair{good, good}}) {
    auto r = d.get("/jobs", {{"Authorization", first}, {"Authorization", second}});
    EXPECT_EQ(r.status, 400) << first << " then " << second;
    EXPECT_EQ(problem_type(r), "/problems/duplicate-field");
    EXPECT_EQ(r.header("connection"), "close");
  }
  EXPECT_EQ(d.terminate(), 0);
  fs::remove_all(root);
}

// Sends `bytes` on one kept-alive connection and reads until the server closes it; `closed`
// tells whether it did (rather than the guard timeout running out).
Response send_and_read(int port, const std::string& bytes, bool& closed) {
  const int fd = connect_to(port, 10);
  send_all(fd, bytes);
  std::string out;
  char buf[65536];
  closed = false;
  for (;;) {
    const auto n = ::recv(fd, buf, sizeof buf, 0);
    if (n == 0) closed = true;
    if (n <= 0) break;
    out.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fd);
  return parse_response(out);
}

TEST(Web, UnknownTransferEncodingIs400AndClosesTheConnection) {
  auto root = make_temp_dir("web-te");
  Daemon d(root);
  const auto tiny = source_file("tests/server/data/tiny.json");
  // Each hides a second request where a server that guessed the framing would read one.
  const std::string smuggled = "POST /jobs HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\n"
                               "Content-Length: " + std::to_string(tiny.size()) + "\r\n\r\n" + tiny;
  const std::vector<std::pair<std::string, std::string>> heads = {
      {"xchunked with Content-Length", "Transfer-Encoding: xchunked\r\nContent-Length: 5\r\n\r\nhello"},
      {"xchunked alone", "Transfer-Encoding: xchunked\r\n\r\n"},
      {"gzip, chunked", "Transfer-Encoding: gzip, chunked\r\n\r\n0\r\n\r\n"},
      {"chunked, identity", "Transfer-Encoding: chunked, identity\r\n\r\n"},
  };
  for (const auto& [name, head] : heads) {
    bool closed = false;
    auto r = send_and_read(d.port(),
                           "POST /jobs HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\n" + head + smuggled,
                           closed);
    EXPECT_EQ(r.status, 400) << name << "\n" << r.raw;
    EXPECT_EQ(problem_type(r), "/problems/bad-transfer-encoding") << name;
    EXPECT_EQ(r.header("connection"), "close") << name;
    EXPECT_TRUE(closed) << name << ": the server kept the connection open";
    EXPECT_EQ(r.body.find("HTTP/1.1"), std::string::npos) << name << ": a second answer followed";
  }
  // Half a megabyte still on its way when the server answers: the answer arrives whole and
  // the connection ends with a FIN. (The server drains such bytes briefly before closing,
  // because over a real network the reset that closing on unread bytes sends can overtake
  // the answer; Linux loopback delivers the answer either way, so that part is not proven.)
  bool closed = false;
  auto r = send_and_read(d.port(),
                         "POST /jobs HTTP/1.1\r\nHost: 127.0.0.1\r\nTransfer-Encoding: xchunked\r\n\r\n" +
                             std::string(512 << 10, 'z'),
                         closed);
  EXPECT_EQ(r.status, 400) << r.raw.substr(0, 300);
  EXPECT_TRUE(closed);
  EXPECT_EQ(job_count(d), 0u) << "the hidden submissions were not read";
  // A proper chunked body on a kept-alive connection still works.
  std::ostringstream chunked;
  chunked << "POST /jobs HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\nConnection: close\r\n"
          << "Transfer-Encoding: chunked\r\n\r\n" << std::hex << tiny.size() << "\r\n" << tiny << "\r\n0\r\n\r\n";
  EXPECT_EQ(raw_request(d.port(), chunked.str()).status, 201);
  EXPECT_EQ(d.terminate(), 0);
  fs::remove_all(root);
}

TEST(Web, IfNoneMatchHonoursStarAndLists) {
  auto root = make_temp_dir("web-inm");
  Daemon d(root);
  const auto id = submit(d, source_file("tests/server/data/tiny.json"));
  ASSERT_EQ(d.wait_done(id)["status"], "successful");
  const std::string url = "/jobs/" + id + "/results/results.h5";
  auto full = d.get(url);
  ASSERT_EQ(full.status, 200);
  const std::string etag = full.header("etag");
  ASSERT_EQ(etag.front(), '"');
  for (const std::string& inm : std::vector<std::string>{"*", etag, "\"nope\", " + etag, "\"a,b\"," + etag, "W/" + etag}) {
    auto r = d.get(url, {{"If-None-Match", inm}});
    EXPECT_EQ(r.status, 304) << inm;
    EXPECT_EQ(r.header("etag"), etag) << inm;
    EXPECT_TRUE(r.body.empty()) << inm;
  }
  for (const std::string& inm : std::vector<std::string>{"\"nope\"", "\"nope\", \"other\"", etag.substr(1), "\"" + etag})
    EXPECT_EQ(d.get(url, {{"If-None-Match", inm}}).status, 200) << inm;
  EXPECT_EQ(d.get("/jobs/" + id + "/results/results.xdmf", {{"If-None-Match", "*"}}).status, 304);
  EXPECT_EQ(d.terminate(), 0);
  fs::remove_all(root);
}

// Every result route of `id`, as (target, answers JSON).
std::vector<std::pair<std::string, bool>> result_routes(const std::string& id) {
  const std::string r = "/jobs/" + id + "/results";
  return {{r, true}, {r + "/probes", true}, {r + "/probes/toe", true}, {r + "/probes/toe.csv", false},
          {r + "/snapshots", true}, {r + "/snapshots/0", true}};
}

void expect_not_ready(const Daemon& d, const std::string& id, const std::string& when) {
  for (const auto& [target, is_json] : result_routes(id)) {
    auto r = d.get(target);
    EXPECT_EQ(r.status, 404) << when << ": " << target;
    EXPECT_EQ(problem_type(r), kNotReady) << when << ": " << target;
  }
  for (const char* file : {"results.h5", "results.xdmf"})
    EXPECT_EQ(problem_type(d.get("/jobs/" + id + "/results/" + file)), kNotReady) << when << ": " << file;
}

// After a DELETE the job is gone (OGC dismiss): every result route answers 410.
void expect_gone(const Daemon& d, const std::string& id) {
  for (const auto& [target, is_json] : result_routes(id)) {
    auto r = d.get(target);
    EXPECT_EQ(r.status, 410) << target;
    EXPECT_EQ(problem_type(r), "/problems/job-dismissed") << target;
  }
  for (const char* file : {"results.h5", "results.xdmf"})
    EXPECT_EQ(d.get("/jobs/" + id + "/results/" + file).status, 410) << file;
}

std::set<std::string> link_targets(const json& index) {
  std::set<std::string> out;
  for (const auto& l : index["links"]) {
    const std::string href = l["href"];
    out.insert(href.substr(href.rfind('/') + 1));
  }
  return out;
}

TEST(Web, EveryResultRouteFollowsOneRule) {
  auto root = make_temp_dir("web-partial");
  Daemon d(root);
  auto slow = tiny_case(20.0);  // minutes of work on one thread; dismissed below
  slow["output"]["probe_interval"] = 0.01;
  const auto running = submit(d, slow.dump());
  const auto queued = submit(d, slow.dump());  // one worker: it waits behind the first
  const std::string R = "/jobs/" + running + "/results";
  // The run has begun once its first snapshot is listed (the rule says the list answers
  // from the run's start, so poll it).
  bool begun = false;
  for (int i = 0; i < 1200 && !begun; ++i) {
    auto r = d.get(R + "/snapshots");
    begun = r.status == 200 && !r.json()["snapshots"].empty();
    if (!begun) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ASSERT_TRUE(begun);
  ASSERT_EQ(d.get("/jobs/" + running).json()["status"], "running");
  for (const auto& [target, is_json] : result_routes(running)) {
    auto r = d.get(target);
    EXPECT_EQ(r.status, 200) << target << "\n" << r.body.substr(0, 300);
    EXPECT_EQ(r.header("result-partial"), "true") << target;
    EXPECT_EQ(r.header("cache-control"), "no-cache") << target;
    if (is_json) {
      EXPECT_EQ(r.json()["partial"], true) << target;
    }
  }
  // The files are written in place: not downloadable, and not listed, until the end.
  EXPECT_EQ(link_targets(d.get(R).json()), (std::set<std::string>{"probes", "snapshots"}));
  for (const char* file : {"results.h5", "results.xdmf"}) {
    auto r = d.get(R + "/" + file);
    EXPECT_EQ(r.status, 404) << file;
    EXPECT_EQ(problem_type(r), kNotReady) << file;
  }
  expect_not_ready(d, queued, "queued");
  ASSERT_EQ(d.del("/jobs/" + running).status, 200);
  expect_gone(d, running);
  ASSERT_EQ(d.del("/jobs/" + queued).status, 200);
  // Finished: the same routes, whole, and the files with them.
  const auto done = submit(d, source_file("tests/server/data/tiny.json"));
  ASSERT_EQ(d.wait_done(done)["status"], "successful");
  for (const auto& [target, is_json] : result_routes(done)) {
    auto r = d.get(target);
    EXPECT_EQ(r.status, 200) << target;
    EXPECT_EQ(r.header("result-partial"), "") << target;
    if (is_json) {
      EXPECT_EQ(r.json()["partial"], false) << target;
    }
  }
  EXPECT_EQ(link_targets(d.get("/jobs/" + done + "/results").json()),
            (std::set<std::string>{"results.h5", "results.xdmf", "probes", "snapshots", "plots"}));  // plots once finished
  EXPECT_EQ(d.get("/jobs/" + done + "/results/results.h5").status, 200);
  EXPECT_EQ(d.terminate(), 0);
  fs::remove_all(root);
}

}  // namespace
