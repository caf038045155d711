// The daemon against hostile and broken input: a corpus of requests, each with the status
// and problem type it must get, then proof that the daemon still serves and that the job
// stored before the corpus is intact. Plus slowloris and idle connections.
#include <gtest/gtest.h>

#include <cstdio>
#include <set>
#include <tuple>

#include "daemon.hpp"

using namespace svctest;
using nlohmann::json;

namespace {

const std::string kOgc = "http://www.opengis.net/def/exceptions/ogcapi-processes-1/1.0/";

struct Case {
  std::string name, bytes;
  int status;
  std::string type;  // "" = not checked (no body expected)
};

std::string req(const std::string& method, const std::string& target, const std::string& body = "",
                const Headers& h = {}) {
  return build_request(method, target, body, h);
}

json with(json d, const std::string& pointer, const json& value) {
  d[json::json_pointer(pointer)] = value;
  return d;
}
std::string reqj(const std::string& method, const std::string& target, const json& body) {
  return build_request(method, target, body.dump(), {});
}

std::vector<Case> corpus(const std::string& id, const std::string& tiny_text) {
  const auto tiny = json::parse(tiny_text);
  const std::string ghost = "0123456789abcdef0123456789abcdef";
  const std::string big(2 << 20, 'x');
  std::string many_headers = "GET /health HTTP/1.1\r\nHost: 127.0.0.1\r\n";
  for (int i = 0; i < 2000; ++i) many_headers += "X-Filler-" + std::to_string(i) + ": yes\r\n";
  many_headers += "\r\n";
  std::string deep = std::string(100000, '[') + std::string(100000, ']');
  json many_unknown = tiny;
  for (int i = 0; i < 300; ++i) many_unknown["unknown_" + std::to_string(i)] = i;
  const std::string J = "/jobs/" + id;
  // issue 8 section 2: bounded inputs
  auto line_probe = [](long samples) {
    return json{{"name", "profile"}, {"type", "line"}, {"from", {0.0, 0.05}}, {"to", {0.1, 0.05}}, {"samples", samples}};
  };
  json many_probes = tiny;
  for (int i = 0; i < 1001; ++i) many_probes["probes"].push_back({{"name", "f" + std::to_string(i)}, {"type", "surge_front"}});
  // ~449k particles x 8 values x 601 snapshots = 2.2e9 values (cap 2e9)
  json many_snapshots = with(tiny, "/spacing", 0.00015);
  many_snapshots["output"]["snapshot_times"] = json::array();
  for (int i = 0; i < 600; ++i) many_snapshots["output"]["snapshot_times"].push_back(i * 0.00025);
  // 1e6 steps x a 20000-sample line probe every step: ~480 GB of history (cap 16 GiB)
  json huge_history = with(with(with(tiny, "/numerics/end_time", 100), "/output/probe_interval", 0), "/probes/-", line_probe(20000));
  std::string overflow = tiny.dump();
  overflow.replace(overflow.find("\"spacing\":0.005"), 15, "\"spacing\":1e999");
  return {
      // HTTP framing
      {"garbage request line", "GARBAGE\r\n\r\n", 400, "/problems/bad-request"},
      {"header without colon", "GET / HTTP/1.1\r\nHost x\r\n\r\n", 400, "/problems/bad-request"},
      {"huge header value", "GET / HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Big: " + std::string(40000, 'a') + "\r\n\r\n", 431,
       "/problems/headers-too-large"},
      {"thousands of headers", many_headers, 431, "/problems/headers-too-large"},
      {"body over the limit", req("POST", "/jobs", big), 413, "/problems/payload-too-large"},
      {"chunked body over the limit",
       "POST /jobs HTTP/1.1\r\nHost: 127.0.0.1\r\nTransfer-Encoding: chunked\r\n\r\n200000\r\n" + std::string(0x200000, 'y') +
           "\r\n0\r\n\r\n",
       413, "/problems/payload-too-large"},
      {"bad content-length", "POST /jobs HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Length: abc\r\n\r\n", 400,
       "/problems/bad-request"},
      {"bad chunk size", "POST /jobs HTTP/1.1\r\nHost: 127.0.0.1\r\nTransfer-Encoding: chunked\r\n\r\nzz\r\n", 400,
       "/problems/bad-request"},
      {"NUL in header", std::string("GET / HTTP/1.1\r\nHost: 127.0.0.1\r\nX-A: a\0b\r\n\r\n", 46), 400,
       "/problems/bad-request"},
      {"target not a path", "GET http:x HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n", 400, "/problems/bad-request"},
      // routing
      {"unknown path", req("GET", "/nope"), 404, "/problems/not-found"},
      {"PUT /jobs", req("PUT", "/jobs", "{}"), 405, "/problems/method-not-allowed"},
      {"DELETE /", req("DELETE", "/"), 405, "/problems/method-not-allowed"},
      {"POST /conformance", req("POST", "/conformance", "{}"), 405, "/problems/method-not-allowed"},
      {"PATCH a job", req("PATCH", J, "{}"), 405, "/problems/method-not-allowed"},
      {"GET execution", req("GET", "/processes/sph/execution"), 405, "/problems/method-not-allowed"},
      {"unknown process", req("GET", "/processes/other"), 404, kOgc + "no-such-process"},
      {"short job id", req("GET", "/jobs/0123"), 404, kOgc + "no-such-job"},
      {"unknown job id", req("GET", "/jobs/" + ghost), 404, kOgc + "no-such-job"},
      {"dismiss unknown job", req("DELETE", "/jobs/" + ghost), 404, kOgc + "no-such-job"},
      {"dot-dot as job id", req("GET", "/jobs/../results"), 404, kOgc + "no-such-job"},
      {"traversal past results", req("GET", J + "/results/../../liqsphd.sqlite"), 404, "/problems/not-found"},
      {"encoded traversal in file", req("GET", J + "/results/..%2f..%2fliqsphd.sqlite"), 404, "/problems/not-found"},
      {"database by name", req("GET", J + "/results/liqsphd.sqlite"), 404, "/problems/not-found"},
      {"partial file by name", req("GET", J + "/results/results.h5.partial"), 404, "/problems/not-found"},
      {"encoded id traversal", req("GET", "/jobs/%2e%2e%2f%2e%2e/results/results.h5"), 404, kOgc + "no-such-job"},
      {"case traversal", req("GET", "/cases/..%2fREADME.md"), 404, "/problems/no-such-case"},
      {"unknown case", req("GET", "/cases/nope"), 404, "/problems/no-such-case"},
      // queries
      {"unknown status filter", req("GET", "/jobs?status=bogus"), 400, "/problems/bad-query"},
      {"limit zero", req("GET", "/jobs?limit=0"), 400, "/problems/bad-query"},
      {"limit not a number", req("GET", "/jobs?limit=abc"), 400, "/problems/bad-query"},
      {"limit overflow", req("GET", "/jobs?limit=99999999999999999999999"), 400, "/problems/bad-query"},
      {"negative cursor", req("GET", "/jobs?cursor=-1"), 400, "/problems/bad-query"},
      {"bad percent escape", req("GET", "/jobs?x=%zz"), 400, "/problems/bad-query"},
      {"truncated percent escape", req("GET", "/jobs?x=%4"), 400, "/problems/bad-query"},
      {"unknown stream format", req("GET", J + "/events?format=xml"), 400, "/problems/bad-query"},
      {"bad Last-Event-ID", req("GET", J + "/events", "", {{"Last-Event-ID", "abc"}}), 400,
       "/problems/bad-last-event-id"},
      {"negative Last-Event-ID", req("GET", J + "/events", "", {{"Last-Event-ID", "-5"}}), 400,
       "/problems/bad-last-event-id"},
      {"snapshot out of range", req("GET", J + "/results/snapshots/99"), 404, "/problems/no-such-snapshot"},
      {"snapshot not a number", req("GET", J + "/results/snapshots/-1"), 404, "/problems/no-such-snapshot"},
      {"huge snapshot index", req("GET", J + "/results/snapshots/184467440737095516160"), 404,
       "/problems/no-such-snapshot"},
      {"unknown probe", req("GET", J + "/results/probes/nope"), 404, "/problems/no-such-probe"},
      // an unknown probe format was taken as JSON, and .csv?format=json as CSV
      {"unknown probe format", req("GET", J + "/results/probes/nope?format=xml"), 400, "/problems/bad-query"},
      {"probe formats that disagree", req("GET", J + "/results/probes/nope.csv?format=json"), 400,
       "/problems/bad-query"},
      {"a parameter given twice", req("GET", "/jobs?limit=1&limit=2"), 400, "/problems/bad-query"},
      {"unsatisfiable range", req("GET", J + "/results/results.h5", "", {{"Range", "bytes=999999999-"}}), 416,
       "/problems/range-not-satisfiable"},
      // submissions
      {"empty body", req("POST", "/jobs", ""), 400, "/problems/malformed-json"},
      {"truncated JSON", req("POST", "/jobs", "{\"name\": "), 400, "/problems/malformed-json"},
      {"invalid UTF-8", req("POST", "/jobs", "{\"name\": \"\xff\xfe\xfd\"}"), 400, "/problems/malformed-json"},
      {"overlong UTF-8", req("POST", "/jobs", "{\"name\": \"\xc0\xaf\"}"), 400, "/problems/malformed-json"},
      {"deep nesting", req("POST", "/jobs", deep), 400, "/problems/malformed-json"},
      {"number overflow", req("POST", "/jobs", overflow), 400, "/problems/malformed-json"},
      {"array instead of object", req("POST", "/jobs", "[1,2,3]"), 422, "/problems/invalid-case"},
      {"null document", req("POST", "/jobs", "null"), 422, "/problems/invalid-case"},
      {"string spacing", reqj("POST", "/jobs", with(tiny, "/spacing", "0.005")), 422, "/problems/invalid-case"},
      {"negative spacing", reqj("POST", "/jobs", with(tiny, "/spacing", -1)), 422, "/problems/invalid-case"},
      {"vanishing spacing", reqj("POST", "/jobs", with(tiny, "/spacing", 1e-300)), 422, "/problems/invalid-case"},
      {"dimension 4", reqj("POST", "/jobs", with(tiny, "/dimension", 4)), 422, "/problems/invalid-case"},
      {"unknown member", reqj("POST", "/jobs", with(tiny, "/foo", 1)), 422, "/problems/invalid-case"},
      {"300 unknown members", reqj("POST", "/jobs", many_unknown), 422, "/problems/invalid-case"},
      {"negative probe interval", reqj("POST", "/jobs", with(tiny, "/output/probe_interval", -1)), 422,
       "/problems/invalid-case"},
      {"absurd end time", reqj("POST", "/jobs", with(with(tiny, "/numerics/end_time", 1e6), "/output/snapshot_times", json::array({0}))),
       422, "/problems/limit-exceeded"},
      {"too many steps", reqj("POST", "/jobs", with(tiny, "/numerics/time_step/dt", 1e-12)), 422,
       "/problems/limit-exceeded"},
      {"too many particles",
       reqj("POST", "/jobs", with(with(tiny, "/spacing", 0.0001), "/numerics/max_particles", 100000000)), 422,
       "/problems/limit-exceeded"},
      // issue 8 section 2: bounded inputs
      {"line probe of 1e6 samples", reqj("POST", "/jobs", with(tiny, "/probes/-", line_probe(1000000))), 422,
       "/problems/limit-exceeded"},
      {"line probe of 1e9 samples", reqj("POST", "/jobs", with(tiny, "/probes/-", line_probe(1000000000))), 422,
       "/problems/invalid-case"},
      {"1001 surge_front probes", reqj("POST", "/jobs", many_probes), 422, "/problems/limit-exceeded"},
      {"snapshot values past the cap", reqj("POST", "/jobs", many_snapshots), 422, "/problems/limit-exceeded"},
      {"result size past the cap", reqj("POST", "/jobs", huge_history), 422, "/problems/limit-exceeded"},
      {"neighbour grid past the cap", reqj("POST", "/jobs", with(tiny, "/domain/max", json::array({10000, 0.3}))), 422,
       "/problems/limit-exceeded"},
      {"wall layers 2^32+1", reqj("POST", "/jobs", with(tiny, "/bodies/1/layers", 4294967297ULL)), 422,
       "/problems/invalid-case"},
      {"wall layers 2^31", reqj("POST", "/jobs", with(tiny, "/bodies/1/layers", 2147483648ULL)), 422,
       "/problems/invalid-case"},
      {"spacing 4.9e-324", reqj("POST", "/jobs", with(tiny, "/spacing", 4.9e-324)), 422, "/problems/invalid-case"},
      {"radius 1e300", reqj("POST", "/jobs", with(tiny, "/bodies/-", json::parse(R"({"kind": "wall",
         "circle": {"center": [0.2, 0.1], "radius": 1e300}})"))), 422, "/problems/invalid-case"},
      {"gravity 1e308", reqj("POST", "/jobs", with(tiny, "/physics/gravity/1", -1e308)), 422, "/problems/invalid-case"},
      {"sound speed 1e-300", reqj("POST", "/jobs", with(tiny, "/materials/water/sound_speed", 1e-300)), 422,
       "/problems/invalid-case"},
      {"sound speed 1e300", reqj("POST", "/jobs", with(tiny, "/materials/water/sound_speed", 1e300)), 422,
       "/problems/invalid-case"},
      {"end time 1e300", reqj("POST", "/jobs", with(tiny, "/numerics/end_time", 1e300)), 422, "/problems/invalid-case"},
      {"text/plain body", req("POST", "/jobs", tiny_text, {{"Content-Type", "text/plain"}}), 415,
       "/problems/unsupported-media-type"},
      {"bad idempotency key", req("POST", "/jobs", tiny_text, {{"Idempotency-Key", "has spaces in it"}}), 400,
       "/problems/bad-idempotency-key"},
      {"long idempotency key", req("POST", "/jobs", tiny_text, {{"Idempotency-Key", std::string(300, 'k')}}), 400,
       "/problems/bad-idempotency-key"},
      {"execute without inputs", req("POST", "/processes/sph/execution", "{}"), 400,
       "/problems/invalid-execute-request"},
      {"execute inputs not object", req("POST", "/processes/sph/execution", "{\"inputs\": 5}"), 400,
       "/problems/invalid-execute-request"},
      {"execute not JSON", req("POST", "/processes/sph/execution", "nope"), 400, "/problems/malformed-json"},
      {"execute invalid case", req("POST", "/processes/sph/execution", "{\"inputs\": {\"name\": 5}}"), 422,
       "/problems/invalid-case"},
      // issue 8 section 4: web-page control
      {"rebinding Host on a dismiss", "DELETE " + J + " HTTP/1.1\r\nHost: evil.example:8080\r\nConnection: close\r\n\r\n",
       421, "/problems/misdirected-request"},
      {"rebinding Host on a list", "GET /jobs HTTP/1.1\r\nHost: evil.example\r\nConnection: close\r\n\r\n", 421,
       "/problems/misdirected-request"},
      {"loopback name as a prefix", "GET /jobs HTTP/1.1\r\nHost: localhost.evil.example\r\nConnection: close\r\n\r\n",
       421, "/problems/misdirected-request"},
      {"Host with a path", "GET /jobs HTTP/1.1\r\nHost: 127.0.0.1/x\r\nConnection: close\r\n\r\n", 400,
       "/problems/bad-host"},
      {"Host with a bad port", "GET /jobs HTTP/1.1\r\nHost: 127.0.0.1:80x\r\nConnection: close\r\n\r\n", 400,
       "/problems/bad-host"},
      {"no Host in HTTP/1.1", "GET /jobs HTTP/1.1\r\nConnection: close\r\n\r\n", 400, "/problems/missing-host"},
      {"two Hosts", req("GET", "/jobs", "", {{"Host", "evil.example"}}), 400, "/problems/duplicate-field"},
      {"two Authorization fields", req("GET", "/jobs", "", {{"Authorization", "Bearer a"}, {"Authorization", "Bearer b"}}),
       400, "/problems/duplicate-field"},
      {"two Content-Types",
       req("POST", "/jobs", tiny_text, {{"Content-Type", "application/json"}, {"Content-Type", "text/plain"}}), 400,
       "/problems/duplicate-field"},
      {"two different Content-Lengths",
       "POST /jobs HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\nContent-Length: 2\r\n"
       "Content-Length: 3\r\n\r\n{} ",
       400, "/problems/bad-request"},
      {"two equal Content-Lengths",
       "POST /jobs HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\nContent-Length: 2\r\n"
       "Content-Length: 2\r\n\r\n{}",
       400, "/problems/duplicate-field"},
      {"xchunked with Content-Length",
       "POST /jobs HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\nTransfer-Encoding: xchunked\r\n"
       "Content-Length: 2\r\n\r\n{}",
       400, "/problems/bad-transfer-encoding"},
      {"xchunked alone",
       "POST /jobs HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\nTransfer-Encoding: xchunked\r\n\r\n",
       400, "/problems/bad-transfer-encoding"},
      {"gzip then chunked",
       "POST /jobs HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\nTransfer-Encoding: gzip, chunked\r\n"
       "\r\n0\r\n\r\n",
       400, "/problems/bad-transfer-encoding"},
      {"Content-Length then chunked",
       "POST /jobs HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Length: 2\r\nTransfer-Encoding: chunked\r\n\r\n{}", 400,
       "/problems/bad-request"},
      {"chunked twice",
       "POST /jobs HTTP/1.1\r\nHost: 127.0.0.1\r\nTransfer-Encoding: chunked\r\nTransfer-Encoding: chunked\r\n\r\n0\r\n\r\n",
       400, "/problems/bad-request"},
      {"form-encoded case", req("POST", "/jobs", tiny_text, {{"Content-Type", "application/x-www-form-urlencoded"}}), 415,
       "/problems/unsupported-media-type"},
      {"case without Content-Type",
       "POST /jobs HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\nContent-Length: " +
           std::to_string(tiny_text.size()) + "\r\n\r\n" + tiny_text,
       415, "/problems/unsupported-media-type"},
      {"form-encoded execute",
       req("POST", "/processes/sph/execution", "{\"inputs\": " + tiny_text + "}",
           {{"Content-Type", "application/x-www-form-urlencoded"}}),
       415, "/problems/unsupported-media-type"},
      {"foreign Origin submits", req("POST", "/jobs", tiny_text, {{"Origin", "http://evil.example"}}), 403,
       "/problems/forbidden-origin"},
      {"foreign Origin dismisses", req("DELETE", J, "", {{"Origin", "http://evil.example"}}), 403,
       "/problems/forbidden-origin"},
      {"null Origin dismisses", req("DELETE", J, "", {{"Origin", "null"}}), 403, "/problems/forbidden-origin"},
      {"own host on another port", req("DELETE", J, "", {{"Origin", "http://127.0.0.1:1"}}), 403,
       "/problems/forbidden-origin"},
      {"foreign preflight",
       req("OPTIONS", "/jobs", "", {{"Origin", "http://evil.example"}, {"Access-Control-Request-Method", "DELETE"}}), 403,
       "/problems/forbidden-origin"},
  };
}

TEST(BadInput, CorpusGetsProblemsAndLeavesStoredJobsIntact) {
  auto root = make_temp_dir("bad");
  Daemon d(root);
  const auto tiny = source_file("tests/server/data/tiny.json");
  auto sub = d.post("/jobs", tiny);
  ASSERT_EQ(sub.status, 201);
  const std::string id = sub.json()["jobID"];
  ASSERT_EQ(d.wait_done(id)["status"], "successful");
  const auto before_status = d.get("/jobs/" + id).json();
  const auto before_h5 = d.get("/jobs/" + id + "/results/results.h5").body;
  const auto before_events = d.get("/jobs/" + id + "/events?format=ndjson").body;
  ASSERT_GT(before_h5.size(), 1000u);

  const auto cases = corpus(id, tiny);
  ASSERT_GE(cases.size(), 50u);
  for (const auto& c : cases) {
    const auto t0 = std::chrono::steady_clock::now();
    auto r = raw_request(d.port(), c.bytes);
    // Every answer comes at once: none of these waits for a timeout.
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 2.0) << c.name;
    EXPECT_EQ(r.status, c.status) << c.name << "\n" << r.raw.substr(0, 400);
    if (r.status >= 400) {
      EXPECT_EQ(r.header("content-type"), "application/problem+json") << c.name;
      json p = json::parse(r.body, nullptr, false);
      ASSERT_TRUE(p.is_object()) << c.name << ": " << r.body.substr(0, 200);
      EXPECT_EQ(p["type"], c.type) << c.name;
      EXPECT_EQ(p["status"], c.status) << c.name;
      if (c.type == "/problems/invalid-case") {
        EXPECT_FALSE(p["violations"].empty()) << c.name;
      }
    }
  }
  // Still serving, nothing new stored, the job as it was.
  EXPECT_TRUE(d.alive());
  EXPECT_EQ(d.get("/health").status, 200);
  EXPECT_EQ(d.get("/jobs").json()["jobs"].size(), 1u);
  auto after_status = d.get("/jobs/" + id).json();
  EXPECT_EQ(after_status, before_status);
  EXPECT_EQ(d.get("/jobs/" + id + "/results/results.h5").body, before_h5);
  EXPECT_EQ(d.get("/jobs/" + id + "/events?format=ndjson").body, before_events);
  EXPECT_EQ(d.terminate(), 0);
  fs::remove_all(root);
}

TEST(BadInput, ViolationsCarryJsonPointers) {
  auto root = make_temp_dir("ptr");
  Daemon d(root);
  auto doc = json::parse(source_file("tests/server/data/tiny.json"));
  doc["spacing"] = -1;
  doc["bodies"][0]["box"]["min"] = "origin";
  auto r = d.post("/jobs", doc.dump());
  ASSERT_EQ(r.status, 422);
  std::set<std::string> pointers;
  const auto body = r.json();
  for (const auto& v : body["violations"]) pointers.insert(v["pointer"].get<std::string>());
  EXPECT_TRUE(pointers.count("/spacing")) << r.body;
  EXPECT_TRUE(pointers.count("/bodies/0/box/min")) << r.body;
  // a member given twice, which JSON parsers resolve by keeping the last, is named: in an
  // inline case, in a shipped case's patch and in an OGC execute request
  const std::string tiny = source_file("tests/server/data/tiny.json");
  for (const auto& [path, body, pointer] :
       {std::tuple{"/jobs", "{\"spacing\": 0.5, " + tiny.substr(tiny.find('{') + 1), "/spacing"},
        std::tuple{"/jobs", std::string(R"({"case": "poiseuille", "patch": {"numerics": {"end_time": 0.1, "end_time": 9}}})"),
                   "/patch/numerics/end_time"},
        std::tuple{"/processes/sph/execution", "{\"inputs\": {\"spacing\": 0.5, " + tiny.substr(tiny.find('{') + 1) + "}",
                   "/inputs/spacing"}}) {
    r = d.post(path, body);
    ASSERT_EQ(r.status, 422) << body.substr(0, 80) << ": " << r.body;
    ASSERT_EQ(r.json()["violations"].size(), 1u) << r.body;
    EXPECT_EQ(r.json()["violations"][0]["pointer"], pointer) << r.body;
    EXPECT_EQ(r.json()["violations"][0]["rule"], "duplicate_key") << r.body;
  }
  // a shipped case named by something other than a string: one problem, at /case, not the
  // inline case's missing members
  for (const std::string& bad : {R"({"case": 5})", R"({"case": ["dam-break"], "patch": {}})"}) {
    r = d.post("/jobs", bad);
    ASSERT_EQ(r.status, 422) << bad << ": " << r.body;
    ASSERT_EQ(r.json()["violations"].size(), 1u) << r.body;
    EXPECT_EQ(r.json()["violations"][0]["pointer"], "/case") << r.body;
    EXPECT_EQ(r.json()["violations"][0]["rule"], "type") << r.body;
  }
  EXPECT_EQ(d.get("/jobs").json()["jobs"].size(), 0u);
  EXPECT_EQ(d.terminate(), 0);
  fs::remove_all(root);
}

TEST(BadInput, SlowlorisAndIdleConnectionsAreCutOff) {
  auto root = make_temp_dir("slow");
  Daemon d(root, {"--request-timeout", "1"});
  const int fd = connect_to(d.port(), 5);
  ASSERT_TRUE(send_all(fd, "GET /health HTTP/1.1\r\nHost: 127.0.0.1\r\n"));
  const auto t0 = std::chrono::steady_clock::now();
  bool closed = false;
  for (int i = 0; i < 20 && !closed; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    if (!send_all(fd, "X-Drip: " + std::to_string(i) + "\r\n")) closed = true;
    // Meanwhile other clients are served at once.
    EXPECT_EQ(d.get("/health").status, 200);
    char b;
    if (::recv(fd, &b, 1, MSG_DONTWAIT) == 0) closed = true;
  }
  const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_TRUE(closed);
  EXPECT_LT(waited, 3.0);
  ::close(fd);
  const int idle = connect_to(d.port(), 5);
  char b;
  const auto t1 = std::chrono::steady_clock::now();
  EXPECT_EQ(::recv(idle, &b, 1, 0), 0);  // closed by the server, no bytes
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count(), 3.0);
  ::close(idle);
  EXPECT_EQ(d.terminate(), 0);
  fs::remove_all(root);
}

// issue 8 section 2: each submission cap is a 422 limit-exceeded whose violation names the
// field to change, and nothing is stored.
TEST(BadInput, LimitExceededNamesTheField) {
  auto root = make_temp_dir("caps");
  Daemon d(root);
  const auto tiny = json::parse(source_file("tests/server/data/tiny.json"));
  auto pointer_of = [&](const json& doc) {
    auto r = d.post("/jobs", doc.dump());
    EXPECT_EQ(r.status, 422) << r.body.substr(0, 300);
    const auto p = r.json();
    EXPECT_EQ(p["type"], "/problems/limit-exceeded") << r.body.substr(0, 300);
    return p["violations"].empty() ? std::string() : p["violations"][0]["pointer"].get<std::string>();
  };
  auto doc = tiny;
  doc["probes"].push_back({{"name", "profile"}, {"type", "line"}, {"from", {0.0, 0.05}}, {"to", {0.1, 0.05}},
                           {"samples", 1000000}});
  EXPECT_EQ(pointer_of(doc), "/probes/2/samples");
  doc = tiny;
  for (int i = 0; i < 1001; ++i) doc["probes"].push_back({{"name", "f" + std::to_string(i)}, {"type", "surge_front"}});
  EXPECT_EQ(pointer_of(doc), "/probes");
  doc = tiny;
  doc["numerics"]["end_time"] = 100;
  doc["output"]["probe_interval"] = 0;
  doc["probes"].push_back({{"name", "profile"}, {"type", "line"}, {"from", {0.0, 0.05}}, {"to", {0.1, 0.05}},
                           {"samples", 20000}});
  EXPECT_EQ(pointer_of(doc), "/output/probe_interval");
  doc = tiny;
  doc["domain"]["max"] = {10000, 0.3};
  EXPECT_EQ(pointer_of(doc), "/domain");
  EXPECT_EQ(d.get("/jobs").json()["jobs"].size(), 0u);
  EXPECT_EQ(d.terminate(), 0);
  fs::remove_all(root);
}

// issue 8 section 2: a DELETE stops a running job within a bounded time, in its set-up
// too (core/sim/cancel.hpp: polled every fill row, every 4096 particles placed, every probe
// set up or sampled, every snapshot field, every step). The set-up here would take tens of
// seconds on one core: 10000 particle probes (the schema's most) each pick their particle
// among 444k (7.3 s for set-up and one step with `liqsph run --threads 1` here).
TEST(BadInput, DeleteDuringALongSetUpFreesTheWorker) {
  auto root = make_temp_dir("cancel");
  Daemon d(root, {"--max-probes", "10000", "--max-body-bytes", "16777216"});
  auto doc = tiny_case(0.01);
  doc["spacing"] = 0.00015;  // 667 x 667 fluid particles
  doc["probes"] = json::array();
  for (int i = 0; i < 10000; ++i)
    doc["probes"].push_back({{"name", "p" + std::to_string(i)}, {"type", "particle"},
                             {"position", {0.001 * (i % 100), 0.05}}, {"fields", {"velocity"}}});
  auto sub = d.post("/jobs", doc.dump());
  ASSERT_EQ(sub.status, 201) << sub.body.substr(0, 400);
  const std::string id = sub.json()["jobID"];
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (d.get("/jobs/" + id).json()["status"] != "running") {
    ASSERT_LT(std::chrono::steady_clock::now(), deadline) << "the job never started";
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // well inside the set-up
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(d.del("/jobs/" + id).status, 200);
  // The one worker is free again: a second job runs to the end at once.
  auto next = d.post("/jobs", tiny_case(0.01).dump());
  ASSERT_EQ(next.status, 201) << next.body;
  const auto done = d.wait_done(next.json()["jobID"], 60);
  const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(done["status"], "successful");
  // The bound is one solver step or one snapshot write (milliseconds at this size) plus the
  // second job's own ~0.1 s run; 5 s leaves room for a loaded machine, and is far below
  // the set-up that a run stopped only between steps would finish first.
  EXPECT_LT(waited, 5.0);
  std::printf("DELETE to second job done: %.2f s\n", waited);
  EXPECT_EQ(d.get("/jobs/" + id).status, 410);  // dismissed: gone
  // Whatever the machine's speed: it stopped inside its set-up, before the run began (a
  // run stopped only between steps would have logged its header first).
  const auto log = d.get("/jobs/" + id + "/events?format=ndjson").body;
  EXPECT_NE(log.find("\"event\":\"end\""), std::string::npos) << log.substr(0, 300);
  EXPECT_EQ(log.find("\"event\":\"header\""), std::string::npos) << log.substr(0, 300);
  EXPECT_EQ(d.terminate(), 0);
  fs::remove_all(root);
}

}  // namespace
