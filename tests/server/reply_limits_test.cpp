// Large result replies (issue 8): a snapshot or probe history too large for one reply is
// refused by size (413) before it is read, even under an address-space limit that used to
// abort the daemon (a bad_alloc while building the reply as an nlohmann DOM ended in
// std::terminate); and clients that ask for large replies and never read them hold at most
// max-reply-bytes-in-flight of the daemon's memory (beyond it: 503 busy).
#include <gtest/gtest.h>

#include <sys/socket.h>

#include "daemon.hpp"

using namespace svctest;
using nlohmann::json;

namespace {

// One step of tests/server/data/tiny.json with a 0.7 m x 0.7 m column at spacing 0.003
// (~54,000 particles) and a snapshot at t = 0 with every field: ~900,000 values, ~18 MB
// of JSON text. A few seconds on one thread.
json big_snapshot_case(double spacing = 0.003) {
  auto doc = tiny_case(1e-4);
  doc["name"] = "big-snapshot";
  doc["spacing"] = spacing;
  doc["domain"] = {{"min", {-0.05, -0.1}}, {"max", {1.0, 1.0}}};
  doc["bodies"][0]["box"] = {{"min", {0, 0}}, {"max", {0.7, 0.7}}};
  doc["bodies"][1]["polyline"]["points"] = {{0, 0.8}, {0, 0}, {0.9, 0}, {0.9, 0.8}};  // clear of the column
  doc["output"]["snapshot_times"] = json::array({0.0});
  doc["output"].erase("snapshot_fields");
  doc["probes"] = json::array();
  doc["physics"]["walls"]["lennard_jones"]["cutoff"] = spacing;
  doc["stability"]["max_density_deviation"] = 10;  // one step: only its snapshot at t = 0 matters
  return doc;
}

long vm_rss_kib(pid_t pid) {
  const auto s = read_text("/proc/" + std::to_string(pid) + "/status");
  const auto at = s.find("VmRSS:");
  return at == std::string::npos ? -1 : std::stol(s.substr(at + 6));
}

// One finished big-snapshot job for the whole suite, in a data folder each test starts
// its own daemon on.
class ReplyLimits : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = make_temp_dir("replies");
    Daemon d(root_);
    auto r = d.post("/jobs", big_snapshot_case().dump());
    ASSERT_EQ(r.status, 201) << r.body;
    id_ = r.json()["jobID"];
    const auto done = d.wait_done(id_, 150);
    ASSERT_EQ(done["status"], "successful") << done.dump() << d.log();
    EXPECT_EQ(d.terminate(), 0);
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }
  static std::string snapshot() { return "/jobs/" + id_ + "/results/snapshots/0"; }
  static inline fs::path root_;
  static inline std::string id_;
};

TEST_F(ReplyLimits, ABigSnapshotIsRefusedBySizeUnderAnAddressSpaceLimit) {
  // As reported: the daemon under `prlimit --as` ~450 MB. The whole snapshot is over the
  // limit set here, and is refused without being read; one field of it is served.
  Daemon d(root_, {"--max-reply-values", "500000"}, rlim_t{450} << 20);
  auto r = d.get(snapshot());
  EXPECT_EQ(r.status, 413) << r.body;
  EXPECT_EQ(r.header("content-type"), "application/problem+json");
  const auto p = r.json();
  EXPECT_EQ(p["type"], "/problems/reply-too-large");
  const std::string detail = p["detail"];
  EXPECT_NE(detail.find("max-reply-values of 500000"), std::string::npos) << detail;
  EXPECT_NE(detail.find("?fields="), std::string::npos) << detail;
  EXPECT_NE(detail.find("results.h5"), std::string::npos) << detail;
  EXPECT_TRUE(d.alive()) << d.log();

  r = d.get(snapshot() + "?fields=pressure");
  ASSERT_EQ(r.status, 200) << r.body;
  const auto s = r.json();
  const std::size_t n = s["count"];
  EXPECT_GT(n, 40000u);
  EXPECT_EQ(s["fields"].size(), 2u) << "position is always included";
  EXPECT_EQ(s["fields"]["pressure"]["values"].size(), n);
  EXPECT_EQ(s["fields"]["position"]["values"][0].size(), s["fields"]["position"]["components"]);
  EXPECT_EQ(s["jobID"], id_);
  EXPECT_EQ(s["partial"], false);
  EXPECT_EQ(s["index"], 0);
  EXPECT_TRUE(d.alive()) << d.log();
  EXPECT_EQ(d.terminate(), 0);
}

TEST_F(ReplyLimits, TheWholeSnapshotUnderTheLimitIsServedAsBefore) {
  Daemon d(root_);
  auto r = d.get(snapshot());
  ASSERT_EQ(r.status, 200) << r.body.substr(0, 300);
  const auto s = r.json();
  const std::size_t n = s["count"];
  std::size_t values = 0;
  for (const auto& [name, f] : s["fields"].items()) {
    const std::size_t comps = f["components"];
    ASSERT_EQ(f["values"].size(), n) << name;
    values += comps * n;
    if (comps > 1) {
      EXPECT_EQ(f["values"][n - 1].size(), comps) << name;
    }
    EXPECT_TRUE(f["values"][0].is_number() || f["values"][0].is_array()) << name;
  }
  EXPECT_GT(values, 500000u);
  // Integral values are written as floating-point numbers ("1.0"), as nlohmann did.
  EXPECT_TRUE(s["fields"]["id"]["values"][1].is_number_float()) << s["fields"]["id"]["values"][1];
  EXPECT_EQ(s["fields"]["id"]["values"][1], 1.0);

  // A field the snapshot does not hold, misspelt here, is refused by name, not dropped
  r = d.get(snapshot() + "?fields=velocity,presure");
  ASSERT_EQ(r.status, 400) << r.body.substr(0, 300);
  const auto p = r.json();
  EXPECT_EQ(p["type"], "/problems/bad-query");
  const std::string detail = p["detail"];
  EXPECT_NE(detail.find("no field 'presure'; it holds "), std::string::npos) << detail;
  EXPECT_NE(detail.find("'pressure'"), std::string::npos) << detail;
  EXPECT_EQ(d.terminate(), 0);
}

TEST(ReplyLimitsAsReported, TheWholeSnapshotOf490kParticlesUnderAbout450MBIsRefusedNotFatal) {
  // The report's case: ~490,000 particles, every field (~7.8e6 values), daemon under
  // RLIMIT_AS 450 MB. Building the reply used to end in std::terminate (rc 134).
  auto root = make_temp_dir("reply490k");
  std::string id;
  {
    Daemon d(root);
    auto r = d.post("/jobs", big_snapshot_case(0.001).dump());
    ASSERT_EQ(r.status, 201) << r.body;
    id = r.json()["jobID"];
    ASSERT_EQ(d.wait_done(id, 150)["status"], "successful") << d.log();
    EXPECT_EQ(d.terminate(), 0);
  }
  Daemon d(root, {}, rlim_t{450} << 20);
  const std::string snap = "/jobs/" + id + "/results/snapshots/0";
  auto r = d.get(snap);
  EXPECT_EQ(r.status, 413) << r.body.substr(0, 300);
  EXPECT_NE(r.body.find("max-reply-values of 4000000"), std::string::npos) << r.body;
  EXPECT_TRUE(d.alive()) << d.log();
  r = d.get(snap + "?fields=pressure");
  ASSERT_EQ(r.status, 200) << r.body.substr(0, 300);
  EXPECT_GT(r.json()["count"], 480000);
  EXPECT_TRUE(d.alive()) << d.log();
  EXPECT_EQ(d.terminate(), 0);

  // With no size limit the reply may not fit in memory, but running out of it while
  // writing the text is an ordinary exception: served, or 503 out-of-memory; never fatal.
  Daemon u(root, {"--max-reply-values", "1e12"}, rlim_t{450} << 20);
  r = u.get(snap);
  EXPECT_TRUE(r.status == 200 || (r.status == 503 && r.body.find("out-of-memory") != std::string::npos))
      << r.status << " " << r.body.substr(0, 300);
  EXPECT_TRUE(u.alive()) << u.log();
  EXPECT_EQ(u.get("/jobs/" + id).status, 200);
  EXPECT_EQ(u.terminate(), 0);
  fs::remove_all(root);
}

TEST(ReplyLimitsProbes, AProbeHistoryOverTheLimitIsRefusedBySizeInJsonAndCsv) {
  auto root = make_temp_dir("replyprobe");
  std::string id;
  {
    Daemon d(root);
    id = d.post("/jobs", tiny_case(0.02).dump()).json()["jobID"];
    ASSERT_EQ(d.wait_done(id)["status"], "successful");
    const auto h = d.get("/jobs/" + id + "/results/probes/toe").json();
    ASSERT_GT(h["time"].size(), 5u);
    EXPECT_EQ(h["values"]["pressure"].size(), h["time"].size());
    EXPECT_EQ(d.get("/jobs/" + id + "/results/probes/toe.csv").status, 200);
    EXPECT_EQ(d.terminate(), 0);
  }
  Daemon d(root, {"--max-reply-values", "20"});
  for (const std::string target : {"/probes/toe", "/probes/toe.csv"}) {
    const auto r = d.get("/jobs/" + id + "/results" + target);
    EXPECT_EQ(r.status, 413) << target << ": " << r.body;
    const std::string detail = r.json()["detail"];
    EXPECT_NE(detail.find("probe 'toe'"), std::string::npos) << detail;
    EXPECT_NE(detail.find("/probes/toe"), std::string::npos) << detail;
  }
  EXPECT_EQ(d.get("/jobs/" + id + "/results/probes").status, 200) << "the list reads no history";
  EXPECT_TRUE(d.alive());
  EXPECT_EQ(d.terminate(), 0);
  fs::remove_all(root);
}

// A client that sends its request and never reads: a small receive buffer, so the reply
// stays in the daemon.
int stalled_reader(int port, const std::string& target) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  const int small = 16 << 10;
  ::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &small, sizeof small);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) throw std::runtime_error("connect failed");
  timeval tv{5, 0};
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  send_all(fd, "GET " + target + " HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n");
  return fd;
}

long metric(const Daemon& d, const std::string& name) {
  const auto body = d.get("/metrics").body;
  const auto at = body.find("\n" + name + " ");
  return at == std::string::npos ? -1 : std::stol(body.substr(at + name.size() + 2));
}

TEST_F(ReplyLimits, StalledReadersOfBigRepliesHoldAtMostTheBytesInFlightBudget) {
  std::size_t reply = 0;
  {
    Daemon d(root_);
    reply = d.get(snapshot()).body.size();
    ASSERT_GT(reply, std::size_t{4} << 20);
    EXPECT_EQ(d.terminate(), 0);
  }
  // One snapshot reply fits the budget, a second does not.
  Daemon d(root_, {"--max-reply-bytes-in-flight", std::to_string(reply * 3 / 2)});
  ASSERT_EQ(d.get(snapshot()).status, 200);  // warms the daemon's heap
  const long before = vm_rss_kib(d.pid());
  constexpr int kClients = 12;  // without the budget: 12 replies held until the write timeout
  std::vector<int> fds;
  for (int i = 0; i < kClients; ++i) fds.push_back(stalled_reader(d.port(), snapshot()));
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (metric(d, "liqsphd_replies_refused_busy_total") < kClients - 1 &&
         std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_EQ(metric(d, "liqsphd_replies_refused_busy_total"), kClients - 1);
  EXPECT_EQ(metric(d, "liqsphd_reply_bytes_in_flight"), static_cast<long>(reply));
  // One reply held, and at most two more being built (two HTTP threads) at any time;
  // without the budget it would be all twelve.
  const long after = vm_rss_kib(d.pid());
  const long reply_kib = static_cast<long>(reply >> 10);
  EXPECT_LT(after - before, 5 * reply_kib) << "VmRSS " << before << " -> " << after << " KiB, reply " << reply_kib;

  int ok = 0, busy = 0;
  for (int fd : fds) {
    char buf[4096];
    const auto n = ::recv(fd, buf, sizeof buf, 0);
    const std::string head(buf, n > 0 ? static_cast<std::size_t>(n) : 0);
    if (head.starts_with("HTTP/1.1 200")) ++ok;
    if (head.starts_with("HTTP/1.1 503")) {
      ++busy;
      EXPECT_NE(head.find("Retry-After"), std::string::npos) << head;
      EXPECT_NE(head.find("/problems/busy"), std::string::npos) << head;
    }
  }
  EXPECT_EQ(ok, 1);
  EXPECT_EQ(busy, kClients - 1);
  for (int fd : fds) ::close(fd);  // unread bytes: a reset, and the write ends

  auto r = d.get(snapshot());
  for (int i = 0; r.status != 200 && i < 100; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    r = d.get(snapshot());
  }
  EXPECT_EQ(r.status, 200) << r.body.substr(0, 300);
  EXPECT_EQ(metric(d, "liqsphd_reply_bytes_in_flight"), 0);
  EXPECT_TRUE(d.alive()) << d.log();
  EXPECT_EQ(d.terminate(), 0);
}

}  // namespace
