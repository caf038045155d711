// Event streams under hostile clients, with a real daemon: clients that never read cost a
// bounded amount of memory and are disconnected after the stall timeout, the job they
// watch still succeeds, and a reconnect with Last-Event-ID gets exactly what they missed.
// Events are bounded in size (a large probe sample stays in the result file), a
// Last-Event-ID past the end gets the real end event again, and every event says which
// run attempt emitted it.
#include <gtest/gtest.h>

#include <fcntl.h>

#include <set>

#include "daemon.hpp"

using namespace svctest;
using nlohmann::json;

namespace {

// tiny.json for 0.6 s (6000 steps) with a probe sample every step, including a 100-point
// line probe: about 6 KB of event per step, some 36 MB of event log in all.
json chatty_case(double end_time = 0.6) {
  auto doc = tiny_case(end_time);
  doc["name"] = "tiny-chatty";
  doc["output"]["probe_interval"] = 1e-4;
  doc["probes"].push_back({{"name", "profile"}, {"type", "line"}, {"from", {0.0, 0.01}}, {"to", {0.4, 0.01}},
                           {"samples", 100}, {"fields", {"velocity"}}});
  return doc;
}

// A client that asks for the stream and never reads it, with a small receive buffer.
int stalled_client(int port, const std::string& target) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  const int small = 2048;
  ::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &small, sizeof small);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) throw std::runtime_error("connect failed");
  send_all(fd, build_request("GET", target, "", {}));
  return fd;
}

// Whatever has arrived, without waiting for more.
std::string take_available(int fd) {
  std::string out;
  char buf[65536];
  for (;;) {
    const auto n = ::recv(fd, buf, sizeof buf, MSG_DONTWAIT);
    if (n <= 0) break;
    out.append(buf, static_cast<std::size_t>(n));
  }
  return out;
}

// Reads until the peer closes; false if it is still open after `timeout_s`.
bool reads_to_eof(int fd, double timeout_s) {
  timeval tv{static_cast<long>(timeout_s), 0};
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  char buf[65536];
  for (;;) {
    const auto n = ::recv(fd, buf, sizeof buf, 0);
    if (n == 0) return true;
    if (n < 0) return errno == ECONNRESET;
  }
}

// The daemon started on data directory `root` (its command line names it).
pid_t daemon_pid(const fs::path& root) {
  for (const auto& e : fs::directory_iterator("/proc")) {
    const auto name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    auto cmd = read_text(e.path() / "cmdline");
    std::replace(cmd.begin(), cmd.end(), '\0', ' ');
    if (cmd.find(LIQSPHD_BIN) != std::string::npos && cmd.find((root / "var").string()) != std::string::npos)
      return static_cast<pid_t>(std::stol(name));
  }
  return -1;
}

// A VmRSS/VmHWM line of /proc/PID/status, in KiB.
long vm_kib(pid_t pid, const std::string& key) {
  const auto s = read_text("/proc/" + std::to_string(pid) + "/status");
  const auto at = s.find(key + ":");
  return at == std::string::npos ? -1 : std::stol(s.substr(at + key.size() + 1));
}

long open_streams(const Daemon& d) {
  const auto body = d.get("/metrics").body;
  const std::string key = "\nliqsphd_open_streams ";
  const auto at = body.find(key);
  return at == std::string::npos ? -1 : std::stol(body.substr(at + key.size()));
}

std::vector<SseEvent> events_of_raw(const std::string& raw) {
  const auto head = raw.find("\r\n\r\n");
  if (head == std::string::npos) return {};
  return parse_sse(dechunk(raw.substr(head + 4)));
}

// Ids of the events that are not progress reports (a replay keeps only the newest
// progress report of a batch, by design).
std::vector<long> lasting_ids(const std::vector<SseEvent>& events) {
  std::vector<long> out;
  for (const auto& e : events)
    if (e.event != "progress") out.push_back(e.id);
  return out;
}

}  // namespace

// 16 clients that never read follow a job that logs ~36 MB of events: the daemon's peak
// RSS stays within 40 MB of idle, and the job succeeds. The run alone takes about 15 MB;
// each stream may add its 64 KiB buffer, one chunk in flight and one event of at most
// max-event-bytes (64 KiB), about 3 MB for 16. Unbounded, every stream would end up
// holding the whole log (16 x 36 MB). Each client then resumes from the last event it got.
TEST(StreamLimits, StalledClientsCostBoundedMemoryAndResumeWithoutLoss) {
  auto root = make_temp_dir("stalled");
  Daemon d(root, {"--max-streams", "32"});
  const pid_t pid = daemon_pid(root);
  ASSERT_GT(pid, 0);
  const long idle_kib = vm_kib(pid, "VmRSS");
  const std::string id = d.post("/jobs", chatty_case().dump()).json()["jobID"];
  std::vector<int> clients;
  for (int i = 0; i < 16; ++i) clients.push_back(stalled_client(d.port(), "/jobs/" + id + "/events"));
  EXPECT_EQ(d.wait_done(id, 300)["status"], "successful");
  const long peak_kib = vm_kib(pid, "VmHWM");
  std::printf("daemon RSS idle %ld KiB, peak with 16 stalled streams %ld KiB\n", idle_kib, peak_kib);
  EXPECT_LT(peak_kib - idle_kib, 40 * 1024) << "idle " << idle_kib << " KiB, peak " << peak_kib << " KiB";

  const auto full = events_of_raw(d.get("/jobs/" + id + "/events").raw);
  ASSERT_FALSE(full.empty());
  ASSERT_EQ(full.back().event, "end");
  const auto want = lasting_ids(full);
  for (std::size_t i = 0; i < clients.size(); i += 5) {
    // What this client has, cut off wherever it happens to be; then Last-Event-ID.
    auto got = events_of_raw(take_available(clients[i]));
    ::close(clients[i]);
    clients[i] = -1;
    const long last = got.empty() ? 0 : got.back().id;
    const auto rest = events_of_raw(
        d.get("/jobs/" + id + "/events", {{"Last-Event-ID", std::to_string(last)}}).raw);
    ASSERT_FALSE(rest.empty());
    EXPECT_GT(rest.front().id, last);
    got.insert(got.end(), rest.begin(), rest.end());
    auto ids = lasting_ids(got);
    EXPECT_EQ(ids, want) << "client " << i << " resumed after " << last;
  }
  for (int fd : clients)
    if (fd >= 0) ::close(fd);
  EXPECT_EQ(d.terminate(), 0);
  fs::remove_all(root);
}

// With a 1 s stall timeout, clients that never read are disconnected while the job still
// runs, and the job is not disturbed.
TEST(StreamLimits, StalledClientsAreDisconnectedAfterTheStallTimeout) {
  auto root = make_temp_dir("stall-timeout");
  Daemon d(root, {"--stream-stall-timeout", "1"});
  const std::string id = d.post("/jobs", chatty_case(1.2).dump()).json()["jobID"];
  std::vector<int> clients;
  for (int i = 0; i < 4; ++i) clients.push_back(stalled_client(d.port(), "/jobs/" + id + "/events"));
  bool dropped = false;
  std::string status;
  for (int i = 0; i < 300 && !dropped; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    status = d.get("/jobs/" + id).json()["status"];
    dropped = open_streams(d) == 0;
  }
  EXPECT_TRUE(dropped) << "the stalled streams are still open";
  EXPECT_EQ(status, "running") << "the job ended before the streams were dropped: inconclusive";
  for (int fd : clients) {
    EXPECT_TRUE(reads_to_eof(fd, 10)) << "the daemon did not close a stalled stream";
    ::close(fd);
  }
  EXPECT_EQ(d.wait_done(id, 300)["status"], "successful");
  EXPECT_EQ(d.terminate(), 0);
  fs::remove_all(root);
}

// A client that reads, but far slower than the job logs, is told that it is dropped and
// where to resume (after a second behind the live stream here); it resumes without loss.
TEST(StreamLimits, ASlowClientIsToldWhereToResume) {
  auto root = make_temp_dir("slow");
  Daemon d(root, {"--stream-stall-timeout", "1", "--stream-buffer-bytes", "4096"});
  const std::string id = d.post("/jobs", chatty_case(1.2).dump()).json()["jobID"];
  const int fd = stalled_client(d.port(), "/jobs/" + id + "/events");
  std::string raw;
  char buf[2048];
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  for (;;) {  // about 40 KB/s against the job's megabytes per second
    const auto n = ::recv(fd, buf, sizeof buf, 0);
    if (n <= 0 || std::chrono::steady_clock::now() > deadline) break;
    raw.append(buf, static_cast<std::size_t>(n));
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ::close(fd);
  EXPECT_EQ(d.get("/jobs/" + id).json()["status"], "running") << "the job ended first: inconclusive";
  const auto head = raw.find("\r\n\r\n");
  ASSERT_NE(head, std::string::npos);
  const auto text = dechunk(raw.substr(head + 4));
  EXPECT_TRUE(raw.ends_with("\r\n0\r\n\r\n")) << "the stream did not end cleanly";
  EXPECT_NE(text.find(": dropped: too far behind; reconnect with Last-Event-ID: "), std::string::npos);
  auto got = parse_sse(text);
  ASSERT_GE(got.size(), 2u);
  ASSERT_EQ(got.back().event, "dropped");
  const long resume = json::parse(got.back().data)["resume_after"];
  got.pop_back();
  EXPECT_GE(resume, got.back().id);  // (past it only by progress events a replay skips)
  const auto rest = events_of_raw(d.get("/jobs/" + id + "/events", {{"Last-Event-ID", std::to_string(resume)}}).raw);
  ASSERT_FALSE(rest.empty());
  EXPECT_EQ(rest.back().event, "end");
  got.insert(got.end(), rest.begin(), rest.end());
  EXPECT_EQ(lasting_ids(got), lasting_ids(events_of_raw(d.get("/jobs/" + id + "/events").raw)));
  EXPECT_EQ(d.terminate(), 0);
  fs::remove_all(root);
}

// max-event-bytes = 4096: a probe batch of about 6 KB is split over several events, and a
// sample of about 24 KB (a 400-point line) is logged as a reference to the result file,
// whose values GET .../probes/{name} still returns in full.
TEST(StreamLimits, ProbeEventsStayUnderMaxEventBytes) {
  auto root = make_temp_dir("event-size");
  Daemon d(root, {"--max-event-bytes", "4096"});
  auto doc = tiny_case(0.02);
  doc["output"]["probe_interval"] = 0.002;
  for (int k = 0; k < 3; ++k)
    doc["probes"].push_back({{"name", "mid" + std::to_string(k)}, {"type", "line"}, {"from", {0.0, 0.01 * (k + 1)}},
                             {"to", {0.1, 0.01 * (k + 1)}}, {"samples", 30}, {"fields", {"velocity"}}});
  doc["probes"].push_back({{"name", "wide"}, {"type", "line"}, {"from", {0.0, 0.02}}, {"to", {0.4, 0.02}},
                           {"samples", 400}, {"fields", {"velocity"}}});
  // Enough probes for the run header to exceed 4096 bytes too.
  for (int k = 0; k < 40; ++k) doc["probes"].push_back({{"name", "f" + std::to_string(k)}, {"type", "surge_front"}});
  // So large that the sink does not even build its JSON.
  doc["probes"].push_back({{"name", "huge"}, {"type", "line"}, {"from", {0.0, 0.03}}, {"to", {0.4, 0.03}},
                           {"samples", 2000}, {"fields", {"velocity"}}});
  const std::string id = d.post("/jobs", doc.dump()).json()["jobID"];
  ASSERT_EQ(d.wait_done(id)["status"], "successful");

  const auto body = d.get("/jobs/" + id + "/events?format=ndjson").body;
  std::set<std::pair<std::string, double>> seen;
  std::set<double> times;
  int probe_events = 0, references = 0;
  std::size_t at = 0;
  while (at < body.size()) {
    const auto eol = body.find('\n', at);
    const auto line = body.substr(at, eol - at);
    at = eol + 1;
    auto j = json::parse(line);
    const auto data_at = line.find("\"data\":");
    ASSERT_NE(data_at, std::string::npos);
    EXPECT_LE(line.size() - data_at - 8, 4096u) << j["event"] << ": its data exceeds max-event-bytes";
    if (j["event"] == "header") {
      // Its probe list left out, and where to find it.
      EXPECT_FALSE(j["data"].contains("probes"));
      EXPECT_EQ(j["data"]["probe_count"], 47);
      EXPECT_EQ(j["data"]["probes_href"], "/jobs/" + id + "/results/probes");
    }
    if (j["event"] != "probe") continue;
    ++probe_events;
    for (const auto& s : j["data"]["samples"]) {
      const std::string probe = s["probe"];
      EXPECT_TRUE(seen.insert({probe, s["time"].get<double>()}).second) << "sample sent twice";
      times.insert(s["time"].get<double>());
      if (probe == "wide" || probe == "huge") {
        ++references;
        EXPECT_EQ(s.value("in_results_file", false), true);
        EXPECT_EQ(s["href"], "/jobs/" + id + "/results/probes/" + probe);
        EXPECT_FALSE(s.contains("values"));
      }
    }
  }
  EXPECT_EQ(references, 2 * static_cast<int>(times.size()));
  EXPECT_GT(probe_events, static_cast<int>(times.size())) << "no batch was split";
  EXPECT_EQ(seen.size(), times.size() * 47);  // front, toe, mid0..2, wide, huge, f0..39 at every time
  const auto huge = d.get("/jobs/" + id + "/results/probes/huge").json();
  ASSERT_EQ(huge["values"]["velocity_x"].size(), times.size());
  EXPECT_EQ(huge["values"]["velocity_x"][0].size(), 2000u);

  // The full profile from the result file, equal to what results.h5 holds.
  auto wide = d.get("/jobs/" + id + "/results/probes/wide");
  ASSERT_EQ(wide.status, 200);
  const auto w = wide.json();
  ASSERT_EQ(w["time"].size(), times.size());
  ASSERT_EQ(w["quantities"].size(), 3u);  // velocity_x, velocity_y, support: 400 points each
  for (const auto& q : w["quantities"]) {
    const auto& column = w["values"][q["name"].get<std::string>()];
    ASSERT_EQ(column.size(), times.size()) << q.dump();
    for (const auto& row : column) EXPECT_EQ(row.size(), 400u) << q.dump();
  }
  write_text(root / "service.h5", d.get("/jobs/" + id + "/results/results.h5").body);
  write_text(root / "wide.json", wide.body);
  const auto h5 = "'" + (root / "service.h5").string() + "'";
  EXPECT_EQ(compare_h5(h5 + " " + h5 + " --probe-json '" + (root / "wide.json").string() + "'"), 0);
  EXPECT_EQ(d.terminate(), 0);
  fs::remove_all(root);
}

// Last-Event-ID at or beyond a finished job's last event: the job's real end event, with
// its real id, and nothing invented.
TEST(StreamLimits, LastEventIdBeyondTheEndGetsTheRealEnd) {
  auto root = make_temp_dir("beyond-end");
  Daemon d(root);
  const std::string id = d.post("/jobs", tiny_case(0.02).dump()).json()["jobID"];
  ASSERT_EQ(d.wait_done(id)["status"], "successful");
  const auto full = parse_sse(d.get("/jobs/" + id + "/events").body);
  ASSERT_EQ(full.back().event, "end");
  const auto end = full.back();
  for (long after : {end.id, end.id + 1, end.id + 1000000}) {
    const auto got = parse_sse(d.get("/jobs/" + id + "/events", {{"Last-Event-ID", std::to_string(after)}}).body);
    ASSERT_EQ(got.size(), 1u) << "after " << after;
    EXPECT_EQ(got[0].event, "end");
    EXPECT_EQ(got[0].id, end.id);
    EXPECT_EQ(json::parse(got[0].data), json::parse(end.data));
  }
  // The same while the job runs: nothing until its end, then that end.
  const std::string running = d.post("/jobs", tiny_case(0.3).dump()).json()["jobID"];
  const auto live = parse_sse(d.get("/jobs/" + running + "/events", {{"Last-Event-ID", "1000000"}}).body);
  const auto whole = parse_sse(d.get("/jobs/" + running + "/events").body);
  ASSERT_EQ(live.size(), 1u);
  EXPECT_EQ(live[0].event, "end");
  EXPECT_EQ(live[0].id, whole.back().id);
  const auto nd = d.get("/jobs/" + id + "/events?format=ndjson", {{"Last-Event-ID", std::to_string(end.id + 5)}}).body;
  const auto j = json::parse(nd.substr(0, nd.find('\n')));
  EXPECT_EQ(j["event"], "end");
  EXPECT_EQ(j["id"], end.id);
  EXPECT_EQ(nd.find('\n'), nd.size() - 1) << "more than the end event: " << nd;
  EXPECT_EQ(d.terminate(), 0);
  fs::remove_all(root);
}

// kill -9 during attempt 1, restart: the replay spans both attempts and every event says
// which one it belongs to, in SSE (a member of data) and in NDJSON (the envelope).
TEST(StreamLimits, EveryEventNamesItsAttemptAcrossARequeue) {
  auto root = make_temp_dir("attempts");
  auto d = std::make_unique<Daemon>(root);
  auto doc = tiny_case(0.6);
  const std::string id = d->post("/jobs", doc.dump()).json()["jobID"];
  for (int i = 0; i < 2000; ++i) {
    auto j = d->get("/jobs/" + id).json();
    if (j["status"] == "running" && j["progress"].get<int>() >= 10) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  d->kill9();
  d->start();
  // Follows attempt 2 live from here (the replay first, then the hub's events).
  const auto live = parse_sse(d->get("/jobs/" + id + "/events").body);
  ASSERT_EQ(d->wait_done(id)["attempts"], 2);
  ASSERT_FALSE(live.empty());
  EXPECT_EQ(live.back().event, "end");
  int previous = 0;
  bool requeued = false, saw[3] = {false, false, false};
  for (const auto& e : live) {
    const auto data = json::parse(e.data);
    ASSERT_TRUE(data.contains("attempt")) << e.event << " " << e.data;
    const int a = data["attempt"];
    ASSERT_GE(a, 0);
    EXPECT_GE(a, previous) << "attempts interleave at event " << e.id;
    ASSERT_LE(a, 2);
    previous = a;
    saw[a] = true;
    if (e.event == "status" && data.value("requeued", false)) {
      requeued = true;
      EXPECT_EQ(a, 1) << "the re-queue closes attempt 1";
    }
    if (e.event == "status" && data.value("status", "") == "running") {
      EXPECT_EQ(a, data["attempt"]);
    }
  }
  EXPECT_TRUE(requeued);
  EXPECT_TRUE(saw[0] && saw[1] && saw[2]);
  EXPECT_EQ(json::parse(live.back().data)["attempt"], 2);

  // NDJSON: the same attempt in the envelope, for the same ids.
  std::map<long, int> by_id;
  for (const auto& e : live) by_id[e.id] = json::parse(e.data)["attempt"];
  const auto nd = d->get("/jobs/" + id + "/events?format=ndjson").body;
  std::size_t at = 0, lines = 0;
  while (at < nd.size()) {
    const auto eol = nd.find('\n', at);
    const auto j = json::parse(nd.substr(at, eol - at));
    at = eol + 1;
    if (!j.contains("id")) continue;
    ++lines;
    ASSERT_TRUE(j.contains("attempt"));
    const long eid = j["id"];
    if (by_id.count(eid)) EXPECT_EQ(j["attempt"], by_id[eid]) << "event " << eid;
  }
  EXPECT_GT(lines, 0u);
  EXPECT_EQ(d->terminate(), 0);
  fs::remove_all(root);
}
