// Durability: kill -9 in the middle of a run, restart on the same data directory: the
// running job is re-queued and completes with the result of an uninterrupted run, and
// every job accepted before the crash is still there and runs. SIGTERM drains cleanly.
#include <gtest/gtest.h>

#include "daemon.hpp"

using namespace svctest;
using nlohmann::json;

namespace {

json long_case() {
  auto doc = tiny_case(0.6);  // 6000 steps: a few seconds on one thread
  doc["name"] = "tiny-long";
  doc["output"]["snapshot_times"] = json::array({0.0, 0.3, 0.6});
  return doc;
}

// Waits until the job runs and has made some progress.
void wait_running(const Daemon& d, const std::string& id, int min_progress) {
  for (int i = 0; i < 2000; ++i) {
    auto j = d.get("/jobs/" + id).json();
    if (j["status"] == "running" && j["progress"].get<int>() >= min_progress) return;
    ASSERT_NE(j["status"], "successful") << "finished before it could be interrupted";
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  FAIL() << "job never ran";
}

TEST(Crash, KillDashNineRequeuesAndLosesNothing) {
  auto root = make_temp_dir("crash");
  auto d = std::make_unique<Daemon>(root);
  const auto doc = long_case();
  const std::string a = d->post("/jobs", doc.dump()).json()["jobID"];
  auto small = tiny_case(0.02);
  const std::string b = d->post("/jobs", small.dump()).json()["jobID"];
  const std::string c = d->post("/jobs", small.dump(), {{"Idempotency-Key", "c"}}).json()["jobID"];
  wait_running(*d, a, 10);
  d->kill9();
  ASSERT_TRUE(fs::exists(d->data_dir() / "jobs" / a / "results.h5.partial"));

  d->start();  // same data directory
  auto listed = d->get("/jobs").json()["jobs"];
  ASSERT_EQ(listed.size(), 3u);
  for (const auto& j : listed) EXPECT_TRUE(j["status"] == "accepted" || j["status"] == "running") << j.dump();
  auto sa = d->wait_done(a);
  EXPECT_EQ(sa["status"], "successful");
  EXPECT_EQ(sa["attempts"], 2);
  EXPECT_EQ(sa["summary"]["steps"], 6000);
  EXPECT_EQ(d->wait_done(b)["status"], "successful");
  EXPECT_EQ(d->wait_done(c)["status"], "successful");
  // The idempotency key survived the crash too.
  EXPECT_EQ(d->post("/jobs", small.dump(), {{"Idempotency-Key", "c"}}).json()["jobID"], c);

  // The event log spans both attempts with increasing ids and says the job was re-queued.
  auto events = parse_sse(d->get("/jobs/" + a + "/events").body);
  long last = 0;
  bool requeued = false;
  for (const auto& e : events) {
    EXPECT_GT(e.id, last);
    last = e.id;
    requeued |= e.event == "status" && json::parse(e.data).value("requeued", false);
  }
  EXPECT_TRUE(requeued);
  EXPECT_EQ(events.back().event, "end");

  // Same numbers as an uninterrupted run (the solver's tolerance: relative 1e-9).
  write_text(root / "service.h5", d->get("/jobs/" + a + "/results/results.h5").body);
  write_text(root / "long.json", doc.dump());
  ASSERT_EQ(run_cli(root / "long.json", root / "cli"), 0);
  EXPECT_EQ(compare_h5("'" + (root / "service.h5").string() + "' '" + (root / "cli/results.h5").string() +
                       "' --rtol 1e-9"),
            0);
  EXPECT_FALSE(fs::exists(d->data_dir() / "jobs" / a / "results.h5.partial"));
  EXPECT_EQ(d->terminate(), 0);
  fs::remove_all(root);
}

TEST(Crash, SigtermDrainsRequeuesAndExitsZero) {
  auto root = make_temp_dir("drain");
  auto d = std::make_unique<Daemon>(root);
  const std::string a = d->post("/jobs", long_case().dump()).json()["jobID"];
  wait_running(*d, a, 5);
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(d->terminate(), 0);
  // The run stops at its next progress report (every 0.1 s here), not at its end.
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 5.0);
  EXPECT_NE(read_text(root / "daemon.log").find("draining"), std::string::npos);
  d->start();
  auto s = d->wait_done(a);
  EXPECT_EQ(s["status"], "successful");
  EXPECT_EQ(s["attempts"], 2);
  EXPECT_EQ(d->terminate(), 0);
  fs::remove_all(root);
}

// recovery = resume: kill -9 after a checkpoint, restart: the job goes on from it, and the
// result (file, probe history) equals an uninterrupted run bit for bit.
TEST(Crash, KillDashNineResumesFromCheckpoint) {
  auto root = make_temp_dir("resume");
  const std::vector<std::string> flags{"--recovery", "resume", "--checkpoint-every", "0.2"};
  auto d = std::make_unique<Daemon>(root, flags);
  const auto doc = long_case();
  const std::string a = d->post("/jobs", doc.dump()).json()["jobID"];
  wait_running(*d, a, 30);
  const auto ckpt = d->data_dir() / "jobs" / a / "checkpoint.ckpt";
  for (int i = 0; i < 500 && !fs::exists(ckpt); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_TRUE(fs::exists(ckpt));
  d->kill9();
  d->start();
  auto s = d->wait_done(a);
  EXPECT_EQ(s["status"], "successful");
  EXPECT_EQ(s["attempts"], 2);
  EXPECT_EQ(s["summary"]["resumed"], true);
  EXPECT_GE(s["summary"]["resume_count"].get<int>(), 1);
  EXPECT_EQ(s["summary"]["steps"], 6000);
  EXPECT_FALSE(fs::exists(ckpt));  // a finished job keeps no checkpoint
  EXPECT_EQ(d->get("/jobs/" + a + "/results/snapshots").json()["snapshots"].size(), 3u);

  write_text(root / "service.h5", d->get("/jobs/" + a + "/results/results.h5").body);
  write_text(root / "probe.json", d->get("/jobs/" + a + "/results/probes/toe").body);
  write_text(root / "long.json", doc.dump());
  ASSERT_EQ(run_cli(root / "long.json", root / "cli"), 0);
  EXPECT_EQ(compare_h5("'" + (root / "service.h5").string() + "' '" + (root / "cli/results.h5").string() +
                       "' --probe-json '" + (root / "probe.json").string() + "'"),
            0);

  // SIGTERM in resume mode checkpoints the running job; the next start goes on from it.
  const std::string b = d->post("/jobs", doc.dump()).json()["jobID"];
  wait_running(*d, b, 20);
  EXPECT_EQ(d->terminate(), 0);
  EXPECT_TRUE(fs::exists(d->data_dir() / "jobs" / b / "checkpoint.ckpt"));
  d->start();
  auto sb = d->wait_done(b);
  EXPECT_EQ(sb["status"], "successful");
  EXPECT_EQ(sb["summary"]["resumed"], true);
  EXPECT_EQ(d->terminate(), 0);
  fs::remove_all(root);
}

}  // namespace
