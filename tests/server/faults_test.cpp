// The daemon under faults (issue 8 section 1): a database lock held by another process, a
// job that ran out of memory, a job that was running each time the daemon died, a database
// file removed under the daemon, hostile schedule values. A real daemon, a real SQLite and
// real limits: a second process holds the lock, setrlimit(RLIMIT_AS) is `prlimit --as`.
// The full-disk faults are in disk_full_test.cpp.
#include "fault_helpers.hpp"

using namespace svctest;
using nlohmann::json;

namespace {

TEST(Faults, HeldLockFailsOneRequestNotTheDaemon) {
  auto root = make_temp_dir("lock");
  Daemon d(root, {"--db-patience", "1"});
  const auto a = submit(d, tiny_case(0.02));
  ASSERT_EQ(d.wait_done(a)["status"], "successful");
  {
    LockHolder lock(d.data_dir() / "liqsphd.sqlite", 6);
    ASSERT_TRUE(lock.held());
    const auto t0 = std::chrono::steady_clock::now();
    auto r = d.post("/jobs", tiny_case(0.02).dump());
    EXPECT_EQ(r.status, 503) << r.body;
    EXPECT_EQ(r.json()["type"], "/problems/database-busy");
    EXPECT_FALSE(r.header("retry-after").empty());
    EXPECT_LT(seconds_since(t0), 5.0);  // gave up after its patience, not SQLite's forever
    EXPECT_EQ(d.del("/jobs/" + a).status, 503);
    // Reads go on: WAL readers do not wait for the writer.
    EXPECT_EQ(d.get("/jobs/" + a).json()["status"], "successful");
    // Health says that writes fail, and why, while reads are served.
    auto h = d.get("/health");
    EXPECT_EQ(h.status, 200);
    EXPECT_EQ(h.json()["database"]["state"], "writes-failing") << h.body;
    EXPECT_EQ(h.json()["accepting_jobs"], false);
    EXPECT_NE(h.json()["reasons"].dump().find("locked"), std::string::npos) << h.body;
    EXPECT_TRUE(d.alive());
  }
  // Lock released: the refused requests stored nothing, and writes work again.
  EXPECT_EQ(d.get("/jobs").json()["jobs"].size(), 1u);
  const auto b = submit(d, tiny_case(0.02));
  EXPECT_EQ(d.wait_done(b)["status"], "successful");
  EXPECT_EQ(d.get("/jobs/" + a).json()["status"], "successful");
  EXPECT_EQ(d.terminate(), 0);
  fs::remove_all(root);
}

TEST(Faults, RunningJobRidesOutAShortLock) {
  auto root = make_temp_dir("lockride");
  Daemon d(root);  // workers wait up to worker-db-patience (120 s) for the lock
  const auto a = submit(d, long_case());
  wait_running(d, a, 5);
  {
    LockHolder lock(d.data_dir() / "liqsphd.sqlite", 3);
    ASSERT_TRUE(lock.held());
  }
  auto done = d.wait_done(a);
  EXPECT_EQ(done["status"], "successful") << done.dump();
  EXPECT_EQ(done["summary"]["steps"], 6000);
  EXPECT_EQ(d.terminate(), 0);
  fs::remove_all(root);
}

TEST(Faults, LockLongerThanWorkerPatienceFailsTheJobCleanly) {
  auto root = make_temp_dir("lockfail");
  Daemon d(root, {"--worker-db-patience", "1"});
  const auto a = submit(d, long_case());
  wait_running(d, a, 5);
  {
    LockHolder lock(d.data_dir() / "liqsphd.sqlite", 5);
    ASSERT_TRUE(lock.held());
  }
  auto done = d.wait_done(a, 60);
  EXPECT_EQ(done["status"], "failed");
  EXPECT_NE(done.dump().find("locked"), std::string::npos) << done.dump();
  EXPECT_TRUE(d.alive());
  const auto b = submit(d, tiny_case(0.02));
  EXPECT_EQ(d.wait_done(b)["status"], "successful");
  EXPECT_EQ(d.terminate(), 0);
  fs::remove_all(root);
}

TEST(Faults, DrainWhileTheLockIsHeldIsNotCountedAsACrash) {
  // With max-interruptions 1 a single counted stop would fail the job at the next start.
  auto root = make_temp_dir("lockdrain");
  Daemon d(root, {"--worker-db-patience", "1", "--max-interruptions", "1"});
  const auto a = submit(d, long_case());
  wait_running(d, a, 5);
  {
    LockHolder lock(d.data_dir() / "liqsphd.sqlite", 5);
    ASSERT_TRUE(lock.held());
    EXPECT_EQ(d.terminate(), 0);  // the drain cannot record the re-queue: it leaves a marker
  }
  const auto log = d.log();
  EXPECT_TRUE(log.find("cannot re-queue") != std::string::npos ||
              log.find("cannot record its outcome") != std::string::npos)
      << "the lock did not meet the drain:\n" << log;
  d.start();
  auto done = d.wait_done(a);
  EXPECT_EQ(done["status"], "successful") << done.dump();
  EXPECT_EQ(done["summary"]["steps"], 6000);
  EXPECT_EQ(d.terminate(), 0);
  fs::remove_all(root);
}

TEST(Faults, DatabaseRemovedUnderARunningDaemonIsReportedAndRefusesWork) {
  auto root = make_temp_dir("dbgone");
  Daemon d(root);
  const auto a = submit(d, tiny_case(0.02));
  ASSERT_EQ(d.wait_done(a)["status"], "successful");
  const auto db = d.data_dir() / "liqsphd.sqlite", aside = root / "aside.sqlite";
  fs::rename(db, aside);
  auto h = d.get("/health");
  EXPECT_EQ(h.status, 503);
  EXPECT_EQ(h.json()["database"]["state"], "missing") << h.body;
  auto r = d.post("/jobs", tiny_case(0.02).dump());
  EXPECT_EQ(r.status, 503) << r.body;
  EXPECT_EQ(r.json()["type"], "/problems/database-missing");
  EXPECT_TRUE(d.alive());
  // Put back (the same file): the daemon takes work again, nothing was half-stored.
  fs::rename(aside, db);
  EXPECT_EQ(d.get("/health").json()["status"], "ok");
  EXPECT_EQ(d.get("/jobs").json()["jobs"].size(), 1u);
  const auto b = submit(d, tiny_case(0.02));
  EXPECT_EQ(d.wait_done(b)["status"], "successful");
  EXPECT_EQ(d.terminate(), 0);
  fs::remove_all(root);
}

TEST(Faults, PoisonJobIsNotRunAgainAfterItsInterruptions) {
  auto root = make_temp_dir("poison");
  Daemon d(root, {"--max-interruptions", "2"});
  const auto a = submit(d, long_case());
  wait_running(d, a, 5);
  const auto b = submit(d, tiny_case(0.02));
  d.kill9();  // 1st: re-queued, runs again
  d.start();
  wait_running(d, a, 5);
  d.kill9();  // 2nd: the limit
  d.start();
  auto ja = d.get("/jobs/" + a).json();
  EXPECT_EQ(ja["status"], "failed") << ja.dump();
  EXPECT_NE(ja.dump().find("max-interruptions"), std::string::npos) << ja.dump();
  EXPECT_EQ(ja["attempts"], 2);
  // The job behind it runs; the poison job is not picked up again.
  EXPECT_EQ(d.wait_done(b)["status"], "successful");
  EXPECT_EQ(d.get("/jobs/" + a).json()["attempts"], 2);
  EXPECT_NE(d.log().find("not run again automatically"), std::string::npos);
  EXPECT_EQ(d.terminate(), 0);
  fs::remove_all(root);
}

TEST(Faults, OutOfMemoryFailsTheJobNotTheDaemon) {
  auto root = make_temp_dir("oom");
  // 1.5 GiB of address space: plenty for the daemon (threads, SQLite, HDF5), not for a
  // case of several million particles.
  Daemon d(root, {"--max-particles", "100000000"}, rlim_t{3} << 29);
  auto doc = tiny_case(0.01);
  doc["name"] = "too-big-for-memory";
  doc["spacing"] = 0.0004;
  doc["numerics"]["max_particles"] = 100000000;
  doc["domain"] = {{"min", {-0.05, -0.1}}, {"max", {1.5, 1.5}}};
  doc["bodies"][0]["box"] = {{"min", {0, 0}}, {"max", {1.2, 1.2}}};  // 9e6 particles
  doc["output"]["snapshot_times"] = json::array();
  auto r = d.post("/jobs", doc.dump());
  ASSERT_EQ(r.status, 201) << r.body;
  const std::string big = r.json()["jobID"];
  auto done = d.wait_done(big, 120);
  EXPECT_EQ(done["status"], "failed");
  EXPECT_NE(done.dump().find("out of memory"), std::string::npos) << done.dump();
  EXPECT_TRUE(d.alive()) << d.log();
  const auto c = submit(d, tiny_case(0.02));
  EXPECT_EQ(d.wait_done(c)["status"], "successful");
  EXPECT_EQ(d.terminate(), 0);
  fs::remove_all(root);
}

TEST(Faults, ProbeIntervalFarBelowTheStepDoesNotWedgeTheWorker) {
  // Found by the hostile re-test: 1e-20 (or 5e-324) made the probe schedule loop forever,
  // and neither DELETE nor SIGTERM could stop it. Below the step it means every step.
  auto root = make_temp_dir("tinyinterval");
  Daemon d(root);
  for (double interval : {1e-20, 5e-324}) {
    auto doc = tiny_case(0.02);
    doc["output"]["probe_interval"] = interval;
    const auto id = submit(d, doc);
    auto done = d.wait_done(id, 60);
    EXPECT_EQ(done["status"], "successful") << interval << ": " << done.dump();
    EXPECT_EQ(done["summary"]["steps"], 200);
  }
  EXPECT_EQ(d.terminate(), 0);
  fs::remove_all(root);
}

TEST(Faults, HugeLineProbeUnderAnAddressSpaceLimitIsRefusedAtTheDoor) {
  // The attack as reported: 2e6 line-probe samples in a 2 KB request, daemon under
  // `prlimit --as` 3 GiB. It used to abort the daemon with std::bad_alloc.
  auto root = make_temp_dir("asprobe");
  Daemon d(root, {}, rlim_t{3} << 30);
  auto doc = tiny_case(0.02);
  doc["probes"].push_back({{"name", "huge"}, {"type", "line"}, {"from", {0.0, 0.01}}, {"to", {0.4, 0.01}},
                           {"samples", 2000000}});
  auto r = d.post("/jobs", doc.dump());
  EXPECT_TRUE(r.status == 422) << r.body;
  EXPECT_NE(r.body.find("/probes/2/samples"), std::string::npos) << r.body;
  EXPECT_TRUE(d.alive());
  EXPECT_EQ(d.get("/jobs").json()["jobs"].size(), 0u);
  const auto ok = submit(d, tiny_case(0.02));
  EXPECT_EQ(d.wait_done(ok)["status"], "successful");
  EXPECT_EQ(d.terminate(), 0);
  fs::remove_all(root);
}

}  // namespace
