// The daemon under faults (issue 8 section 1): a database lock held by another process, a
// full disk, a job that ran out of memory, a job that was running each time the daemon died.
// Each with a real daemon, a real SQLite and real limits: a second process holds the lock, a
// tmpfs of a few MiB is the full disk, setrlimit(RLIMIT_AS) is `prlimit --as`. Where tmpfs
// cannot be mounted (not root), the disk tests fall back to the daemon's free-space floor
// set above the real disk's free space, or are skipped with the reason.
#include <gtest/gtest.h>
#include <sys/mount.h>
#include <sys/statvfs.h>

#include <cstring>

#include "daemon.hpp"

using namespace svctest;
using nlohmann::json;

namespace {

// A size-limited tmpfs at `dir` for the life of the object.
class Tmpfs {
 public:
  Tmpfs(const fs::path& dir, std::size_t bytes) : dir_(dir) {
    fs::create_directories(dir);
    const std::string opts = "size=" + std::to_string(bytes);
    ok_ = ::mount("tmpfs", dir.c_str(), "tmpfs", 0, opts.c_str()) == 0;
    if (!ok_) why_ = std::strerror(errno);
  }
  ~Tmpfs() { unmount(); }
  void unmount() {
    if (ok_) ::umount2(dir_.c_str(), MNT_DETACH);
    ok_ = false;
  }
  bool ok() const { return ok_; }
  const std::string& why() const { return why_; }
  bool make_read_only() { return ::mount("tmpfs", dir_.c_str(), "tmpfs", MS_REMOUNT | MS_RDONLY, nullptr) == 0; }

 private:
  fs::path dir_;
  bool ok_ = false;
  std::string why_;
};

std::uint64_t free_bytes(const fs::path& dir) {
  struct statvfs st {};
  ::statvfs(dir.c_str(), &st);
  return static_cast<std::uint64_t>(st.f_bavail) * st.f_frsize;
}

// Another process (Python's sqlite3, as an operator's shell or a backup tool would be)
// holding the database's write lock for `seconds`; the constructor returns once it holds it.
class LockHolder {
 public:
  LockHolder(const fs::path& db, double seconds) {
    marker_ = db.string() + ".held";
    fs::remove(marker_);
    pid_ = ::fork();
    if (pid_ == 0) {
      const std::string script =
          "import sqlite3, sys, time\n"
          "c = sqlite3.connect(sys.argv[1], isolation_level=None, timeout=30)\n"
          "c.execute('BEGIN IMMEDIATE')\n"
          "open(sys.argv[2], 'w').close()\n"
          "time.sleep(float(sys.argv[3]))\n"
          "c.execute('ROLLBACK')\n";
      ::execl(LIQSPH_PYTHON, LIQSPH_PYTHON, "-c", script.c_str(), db.c_str(), marker_.c_str(),
              std::to_string(seconds).c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    for (int i = 0; i < 1000 && !fs::exists(marker_); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    held_ = fs::exists(marker_);
  }
  ~LockHolder() { release(); }
  void release() {
    if (pid_ <= 0) return;
    int status = 0;
    ::waitpid(pid_, &status, 0);
    pid_ = -1;
  }
  bool held() const { return held_; }

 private:
  pid_t pid_ = -1;
  std::string marker_;
  bool held_ = false;
};

json long_case() {
  auto doc = tiny_case(0.6);  // 6000 steps: a few seconds on one thread
  doc["name"] = "tiny-long";
  doc["output"]["snapshot_times"] = json::array({0.0, 0.3, 0.6});
  return doc;
}

// A snapshot at every step with every field: about 60 KB each, 600 of them (~36 MB).
json big_output_case() {
  auto doc = tiny_case(0.06);
  doc["name"] = "tiny-big-output";
  json times = json::array();
  for (int i = 0; i <= 600; ++i) times.push_back(std::min(i * 1e-4, 0.06));
  doc["output"]["snapshot_times"] = times;
  doc["output"].erase("snapshot_fields");
  return doc;
}

void wait_running(const Daemon& d, const std::string& id, int min_progress) {
  for (int i = 0; i < 3000; ++i) {
    auto j = d.get("/jobs/" + id).json();
    if (j["status"] == "running" && j["progress"].get<int>() >= min_progress) return;
    ASSERT_NE(j["status"], "successful") << "finished before the fault could be applied";
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  FAIL() << "job never ran";
}

std::string submit(const Daemon& d, const json& doc) {
  auto r = d.post("/jobs", doc.dump());
  EXPECT_EQ(r.status, 201) << r.body;
  return r.json().value("jobID", "");
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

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

TEST(Faults, DiskFullFailsTheJobAndTheDaemonGoesOn) {
  auto root = make_temp_dir("enospc");
  Tmpfs disk(root / "var", 16 << 20);
  if (!disk.ok()) GTEST_SKIP() << "cannot mount a tmpfs here (" << disk.why() << "): the floor tests cover the rest";
  Daemon d(root, {"--min-free-bytes", "0"});  // no floor: the run really meets ENOSPC
  const auto a = submit(d, tiny_case(0.02));
  ASSERT_EQ(d.wait_done(a)["status"], "successful");
  const auto h5 = d.get("/jobs/" + a + "/results/results.h5").body;
  const auto b = submit(d, big_output_case());
  auto done = d.wait_done(b, 120);
  EXPECT_EQ(done["status"], "failed");
  EXPECT_NE(done.dump().find("disk full"), std::string::npos) << done.dump();
  EXPECT_TRUE(d.alive()) << d.log();
  EXPECT_FALSE(fs::exists(d.data_dir() / "jobs" / b)) << "its partial results free the space";
  // Reads of what was stored before are intact, and work goes on.
  EXPECT_EQ(d.get("/jobs/" + a + "/results/results.h5").body, h5);
  const auto c = submit(d, tiny_case(0.02));
  EXPECT_EQ(d.wait_done(c)["status"], "successful");
  // Not re-queued on restart either: a failed job stays failed.
  EXPECT_EQ(d.terminate(), 0);
  d.start();
  EXPECT_EQ(d.get("/jobs/" + b).json()["status"], "failed");
  EXPECT_EQ(d.get("/jobs/" + b).json()["attempts"], 1);
  EXPECT_EQ(d.terminate(), 0);
  disk.unmount();
  fs::remove_all(root);
}

TEST(Faults, FreeSpaceFloorStopsTheJobBeforeTheDiskFills) {
  auto root = make_temp_dir("floor");
  Tmpfs disk(root / "var", 40 << 20);
  if (!disk.ok()) GTEST_SKIP() << "cannot mount a tmpfs here (" << disk.why() << ")";
  Daemon d(root, {"--min-free-bytes", std::to_string(24 << 20)});
  const auto b = submit(d, big_output_case());
  auto done = d.wait_done(b, 120);
  EXPECT_EQ(done["status"], "failed");
  EXPECT_NE(done.dump().find("min-free-bytes"), std::string::npos) << done.dump();
  EXPECT_EQ(done["attempts"], 1);
  EXPECT_TRUE(d.alive());
  // The space came back with its results: the next job runs.
  EXPECT_GE(free_bytes(d.data_dir()), std::uint64_t{24} << 20);
  const auto c = submit(d, tiny_case(0.02));
  EXPECT_EQ(d.wait_done(c)["status"], "successful");
  EXPECT_EQ(d.terminate(), 0);
  disk.unmount();
  fs::remove_all(root);
}

TEST(Faults, StartUpOnAFullDiskServesReadsAndSaysWhyItRefusesWork) {
  auto root = make_temp_dir("fullstart");
  Tmpfs disk(root / "var", 32 << 20);
  const std::uint64_t floor = 8 << 20;
  std::vector<std::string> flags{"--min-free-bytes", std::to_string(floor)};
  std::string a;
  {
    Daemon d(root, flags);
    a = submit(d, tiny_case(0.02));
    ASSERT_EQ(d.wait_done(a)["status"], "successful");
    EXPECT_EQ(d.terminate(), 0);
  }
  const auto filler = root / "var" / "filler";
  if (disk.ok()) {
    // Fill it to the last byte: even SQLite's -shm file has no room.
    EXPECT_TRUE(fs::exists(root / "var" / "liqsphd.reserve"));
    std::ofstream out(filler, std::ios::binary);
    const std::string block(64 << 10, 'f');
    while (out.write(block.data(), block.size())) {
    }
    EXPECT_LT(free_bytes(root / "var"), std::uint64_t{64} << 10);
  } else {
    // Fallback without tmpfs: a floor above what the real disk has free.
    flags = {"--min-free-bytes", std::to_string(free_bytes(root) + (std::uint64_t{1} << 40))};
  }
  Daemon d(root, flags);
  EXPECT_TRUE(d.alive());
  auto h = d.get("/health");
  EXPECT_EQ(h.status, 200);
  auto hj = h.json();
  EXPECT_EQ(hj["status"], "degraded");
  EXPECT_EQ(hj["accepting_jobs"], false);
  ASSERT_FALSE(hj["reasons"].empty());
  EXPECT_NE(hj["reasons"][0].get<std::string>().find("min-free-bytes"), std::string::npos) << hj.dump();
  EXPECT_EQ(d.get("/jobs/" + a).json()["status"], "successful");
  auto r = d.post("/jobs", tiny_case(0.02).dump());
  EXPECT_EQ(r.status, 507) << r.body;
  EXPECT_EQ(r.json()["type"], "/problems/insufficient-storage");
  EXPECT_NE(r.json()["detail"].get<std::string>().find("min-free-bytes"), std::string::npos);
  EXPECT_EQ(d.get("/jobs").json()["jobs"].size(), 1u);
  if (disk.ok()) {
    fs::remove(filler);
    EXPECT_EQ(d.get("/health").json()["accepting_jobs"], true);
    const auto c = submit(d, tiny_case(0.02));
    EXPECT_EQ(d.wait_done(c)["status"], "successful");
  }
  EXPECT_EQ(d.terminate(), 0);
  disk.unmount();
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
