// Cancel and dismiss are two things (issue 11 §1). POST /jobs/{id}/cancel stops a running
// job and keeps what it computed (failed, "cancelled by the client", its results.h5
// readable); DELETE /jobs/{id} is OGC's dismiss: the job ends, its results are freed, and
// from then on the job and its results answer 410 Gone, never 200.
#include <gtest/gtest.h>

#include "daemon.hpp"

using namespace svctest;
using nlohmann::json;

namespace {

std::string problem_type(const Response& r) {
  auto j = json::parse(r.body, nullptr, false);
  return j.is_object() ? j.value("type", "") : "";
}

std::string submit(const Daemon& d, const json& doc) {
  auto r = d.post("/jobs", doc.dump(), {{"Content-Type", "application/json"}});
  EXPECT_EQ(r.status, 201) << r.body;
  return r.json()["jobID"];
}

// Waits until the job's run has begun (its first snapshot is listed).
bool wait_begun(const Daemon& d, const std::string& id) {
  for (int i = 0; i < 1200; ++i) {
    auto r = d.get("/jobs/" + id + "/results/snapshots");
    if (r.status == 200 && !r.json()["snapshots"].empty()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return false;
}

TEST(CancelDismiss, DismissingAFinishedJobFreesItAndItIsGone) {
  auto root = make_temp_dir("dismiss-done");
  Daemon d(root);
  const auto id = submit(d, tiny_case(0.02));
  ASSERT_EQ(d.wait_done(id)["status"], "successful");
  ASSERT_EQ(d.get("/jobs/" + id + "/results/results.h5").status, 200);
  ASSERT_TRUE(fs::exists(d.data_dir() / "jobs" / id));

  auto del = d.del("/jobs/" + id);
  ASSERT_EQ(del.status, 200) << del.body;  // OGC: the statusInfo, now dismissed
  EXPECT_EQ(del.json()["status"], "dismissed");
  EXPECT_FALSE(fs::exists(d.data_dir() / "jobs" / id)) << "its results are freed";

  for (const std::string target : {"", "/results", "/results/results.h5", "/results/probes", "/results/snapshots/0"}) {
    auto r = d.get("/jobs/" + id + target);
    EXPECT_EQ(r.status, 410) << target << ": " << r.body;
    EXPECT_EQ(problem_type(r), "/problems/job-dismissed") << target;
    // Not the misleading "results exist once it is successful".
    EXPECT_NE(r.body.find("dismissed"), std::string::npos) << r.body;
  }
  EXPECT_EQ(d.del("/jobs/" + id).status, 410);
  EXPECT_EQ(d.post("/jobs/" + id + "/cancel", "").status, 410);
  // The job list leaves it out, unless asked for dismissed jobs by name.
  EXPECT_EQ(d.get("/jobs").json()["jobs"].size(), 0u);
  const auto dismissed = d.get("/jobs?status=dismissed").json()["jobs"];
  ASSERT_EQ(dismissed.size(), 1u);
  EXPECT_EQ(dismissed[0]["jobID"], id);
  // Its event log still answers, so a client that was following it (watch, reconnecting
  // with Last-Event-ID) gets the job's end rather than an error.
  auto events = d.get("/jobs/" + id + "/events?format=ndjson");
  EXPECT_EQ(events.status, 200);
  EXPECT_NE(events.body.find("\"event\":\"end\""), std::string::npos) << events.body.substr(0, 300);
  EXPECT_EQ(d.terminate(), 0);
  fs::remove_all(root);
}

TEST(CancelDismiss, CancellingARunningJobKeepsItsResults) {
  auto root = make_temp_dir("cancel-running");
  Daemon d(root);
  const auto id = submit(d, tiny_case(20.0));  // minutes on one thread: cancelled below
  ASSERT_TRUE(wait_begun(d, id));
  auto c = d.post("/jobs/" + id + "/cancel", "");
  ASSERT_EQ(c.status, 202) << c.body;
  EXPECT_EQ(c.header("location"), "/jobs/" + id);

  const auto st = d.wait_done(id, 60);
  EXPECT_EQ(st["status"], "failed");
  EXPECT_EQ(st["message"].get<std::string>().rfind("cancelled by the client", 0), 0u) << st.dump();
  EXPECT_EQ(st["summary"]["outcome"], "cancelled");
  // What it computed stays: the file, closed as a cancelled run's, and the result routes.
  auto h5 = d.get("/jobs/" + id + "/results/results.h5");
  ASSERT_EQ(h5.status, 200);
  EXPECT_EQ(h5.body.substr(1, 3), "HDF");
  EXPECT_EQ(d.get("/jobs/" + id + "/results/snapshots/0").status, 200);
  // Nothing left to cancel; the results stay until a dismissal frees them.
  auto again = d.post("/jobs/" + id + "/cancel", "");
  EXPECT_EQ(again.status, 409);
  EXPECT_EQ(problem_type(again), "/problems/job-finished");
  EXPECT_NE(again.body.find("DELETE"), std::string::npos) << again.body;
  EXPECT_EQ(d.get("/jobs/" + id).status, 200);

  ASSERT_EQ(d.del("/jobs/" + id).status, 200);
  EXPECT_EQ(d.get("/jobs/" + id).status, 410);
  EXPECT_EQ(d.terminate(), 0);
  fs::remove_all(root);
}

TEST(CancelDismiss, CancellingAQueuedJobFailsItBeforeItStarts) {
  auto root = make_temp_dir("cancel-queued");
  Daemon d(root);
  const auto running = submit(d, tiny_case(20.0));
  const auto queued = submit(d, tiny_case(20.0));  // one worker: it waits behind the first
  auto c = d.post("/jobs/" + queued + "/cancel", "");
  ASSERT_EQ(c.status, 200) << c.body;
  EXPECT_EQ(c.json()["status"], "failed");
  EXPECT_EQ(c.json()["message"], "cancelled by the client before it started");
  auto r = d.get("/jobs/" + queued + "/results");
  EXPECT_EQ(r.status, 404);  // its run never began: result-not-ready, not gone
  const auto log = d.get("/jobs/" + queued + "/events?format=ndjson").body;
  EXPECT_NE(log.find("\"event\":\"end\""), std::string::npos) << log;
  EXPECT_EQ(d.post("/jobs/" + running + "/cancel", "").status, 202);
  EXPECT_EQ(d.wait_done(running, 60)["status"], "failed");
  EXPECT_EQ(d.post("/jobs/0123456789abcdef0123456789abcdef/cancel", "").status, 404);
  EXPECT_EQ(d.get("/jobs/" + queued + "/cancel").status, 405);
  // the CLI does both: liqsph cancel keeps what a job computed, liqsph dismiss frees it
  const auto third = submit(d, tiny_case(20.0));
  const std::string cli = std::string("'") + LIQSPH_CLI + "' ";
  const std::string at = " --server http://127.0.0.1:" + std::to_string(d.port()) + " > /dev/null";
  EXPECT_EQ(std::system((cli + "cancel " + third + at).c_str()), 0);
  EXPECT_EQ(d.wait_done(third, 60)["status"], "failed");
  EXPECT_EQ(std::system((cli + "dismiss " + third + at).c_str()), 0);
  EXPECT_EQ(d.get("/jobs/" + third).status, 410);
  EXPECT_NE(std::system((cli + "cancel " + third + at + " 2>&1").c_str()), 0);  // gone: an error
  EXPECT_EQ(d.terminate(), 0);
  fs::remove_all(root);
}

}  // namespace
