// The Slurm executor against a real Slurm (issue 14 §2): deploy/slurm-local.sh brings up a
// one-host cluster from Debian's packages (controller and one node, both cores). Every test
// skips, saying why, where that cannot start (no root, no packages).
//   - a study of 4 members runs through Slurm as one array, every member's HDF5 the same as
//     the local executor's, bit for bit;
//   - scancel from outside, a member killed with SIGKILL on the node and a daemon kill -9
//     while members run: every member ends successful, none run to completion twice, and
//     the event log of record holds each run's events once;
//   - a client's cancel keeps the results, closed, as a local cancel does; a job whose
//     liqsph the node lacks fails saying so;
//   - with recovery = resume, a run killed on the node goes on from its checkpoint;
//   - a job past its --time fails with Slurm's TIMEOUT, and the daemon keeps serving.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>

#include "daemon.hpp"
#include "shell.hpp"
#include "slurm_runs.hpp"

using namespace svctest;
using nlohmann::json;

namespace {

std::string g_skip;  // why there is no cluster ("" = there is one)

class SlurmCluster : public ::testing::Environment {
 public:
  void SetUp() override {
    const char* dir = std::getenv("LIQSPH_SLURM_DIR");
    const std::string conf = std::string(dir ? dir : "/var/tmp/liqsph-slurm") + "/slurm.conf";
    const auto r = run_shell("bash '" + std::string(LIQSPH_SOURCE_DIR) + "/deploy/slurm-local.sh' start 2>&1");
    if (r.exit_code != 0) {
      g_skip = "no local Slurm (deploy/slurm-local.sh start exited " + std::to_string(r.exit_code) + "): " + r.out;
      return;
    }
    ::setenv("SLURM_CONF", conf.c_str(), 1);
  }
  // The cluster is left running for the next test (start is a no-op then): restarting it
  // between tests is what a quick stop and start gets wrong (job ids reused). `bash
  // deploy/slurm-local.sh stop` ends it.
};
const auto* const g_env = ::testing::AddGlobalTestEnvironment(new SlurmCluster);

std::vector<std::string> slurm_flags(std::vector<std::string> more = {}) {
  std::vector<std::string> f{"--executor", "slurm", "--slurm-poll", "0.3", "--slurm-cpus-per-run", "1"};
  f.insert(f.end(), more.begin(), more.end());
  return f;
}

json wait_status(const Daemon& d, const std::string& id, const std::function<bool(const json&)>& done, double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  for (;;) {
    auto j = d.get("/jobs/" + id).json();
    if (done(j)) return j;
    if (std::chrono::steady_clock::now() > deadline) throw std::runtime_error("job " + id + ": waited too long: " + j.dump());
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
}

// The liqsph process running in a job's folder (on this one-host cluster, the node is here).
pid_t run_pid(const fs::path& job_dir) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator("/proc", ec)) {
    const auto name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::error_code ec2;
    if (fs::read_symlink(e.path() / "cwd", ec2) != job_dir || ec2) continue;
    if (read_text(e.path() / "comm").rfind("liqsph", 0) == 0) return std::stoi(name);
  }
  return -1;
}

json study_of_tiny_runs(double end_time, std::vector<double> ends) {
  json s{{"name", "slurm-members"}, {"base", tiny_case(end_time)}};
  s["axes"] = json::array({json{{"name", "end"}, {"pointer", "/numerics/end_time"}, {"values", ends}}});
  return s;
}

TEST(SlurmExecutor, AStudyOfFourRunsAsOneArrayAndMatchesTheLocalExecutorBitForBit) {
  if (!g_skip.empty()) GTEST_SKIP() << g_skip;
  auto root = make_temp_dir("slurm-study");
  const json study = study_of_tiny_runs(0.3, {0.3, 0.35, 0.4, 0.45});
  std::map<std::string, std::vector<std::string>> members;  // executor -> member job ids
  std::map<std::string, fs::path> data;
  for (const std::string executor : {"local", "slurm"}) {
    fs::create_directories(root / executor);
    Daemon d(root / executor, executor == "slurm" ? slurm_flags() : std::vector<std::string>{});
    auto r = d.post("/studies", study.dump());
    ASSERT_EQ(r.status, 201) << r.body;
    const json created = r.json();
    for (const auto& m : created["members"]) members[executor].push_back(m["jobID"]);
    std::set<std::string> arrays;
    for (const auto& id : members[executor]) {
      const auto j = d.wait_done(id, 300);
      EXPECT_EQ(j["status"], "successful") << j.dump();
      if (executor == "slurm") {
        ASSERT_TRUE(j.contains("executor")) << j.dump();
        const std::string sid = j["executor"]["job_id"];
        EXPECT_NE(sid.find('_'), std::string::npos) << sid;  // an array task
        arrays.insert(sid.substr(0, sid.find('_')));
        EXPECT_EQ(j["executor"]["state"], "COMPLETED") << j.dump();
      }
    }
    if (executor == "slurm") {
      EXPECT_EQ(arrays.size(), 1u);  // the four claimed together went as one array
      // Slurm's own tools know it by a recognisable name
      const auto q = run_shell("squeue -h -t all --me -j " + (arrays.empty() ? "0" : *arrays.begin()) + " -o %j 2>&1");
      EXPECT_NE(q.out.find("liqsph-"), std::string::npos) << q.out;
    }
    data[executor] = d.data_dir();
    EXPECT_EQ(d.terminate(), 0);
  }
  for (std::size_t k = 0; k < 4; ++k) {
    const auto a = data["local"] / "jobs" / members["local"][k] / "results.h5";
    const auto b = data["slurm"] / "jobs" / members["slurm"][k] / "results.h5";
    EXPECT_EQ(compare_h5("'" + a.string() + "' '" + b.string() + "'"), 0) << "member " << k;
  }
  fs::remove_all(root);
}

TEST(SlurmExecutor, ScancelAKilledRunAndADaemonKillDashNineLoseNothingAndRunNothingTwice) {
  if (!g_skip.empty()) GTEST_SKIP() << g_skip;
  auto root = make_temp_dir("slurm-crash");
  // about 10 s of wall time each on one core; two run at once on the two-core node
  auto d = std::make_unique<Daemon>(root, slurm_flags());
  auto r = d->post("/studies", study_of_tiny_runs(6.0, {6.0, 6.1, 6.2, 6.3}).dump());
  ASSERT_EQ(r.status, 201) << r.body;
  const json created = r.json();
  std::vector<std::string> jobs;
  for (const auto& m : created["members"]) jobs.push_back(m["jobID"]);
  // the first two run; the others wait for cores, shown as accepted with Slurm's reason
  auto running = [](const json& j) { return j["status"] == "running" && j.value("progress", 0) > 5; };
  const json a = wait_status(*d, jobs[0], running, 120);
  wait_status(*d, jobs[1], running, 120);
  const json queued = d->get("/jobs/" + jobs[3]).json();
  EXPECT_EQ(queued["status"], "accepted") << queued.dump();
  EXPECT_NE(queued["message"].get<std::string>().find("PENDING"), std::string::npos) << queued.dump();

  // scancel from outside, and a kill -9 of the other run on its node
  const std::string a_slurm = a["executor"]["job_id"];
  const auto cancelled = run_shell("scancel " + a_slurm + " 2>&1");
  EXPECT_EQ(cancelled.exit_code, 0) << cancelled.out;
  const pid_t b_pid = run_pid(d->data_dir() / "jobs" / jobs[1]);
  ASSERT_GT(b_pid, 0);
  ::kill(b_pid, SIGKILL);
  // both go back to the queue and run again
  for (const auto& id : {jobs[0], jobs[1]}) {
    try {
      wait_status(*d, id, [](const json& j) { return j.value("attempts", 0) >= 2; }, 60);
    } catch (const std::exception& e) {
      FAIL() << "Slurm job " << a_slurm << " cancelled, pid " << b_pid << " killed: " << e.what() << "\n"
             << d->log() << run_shell("squeue -h -r -t all --me -o '%i|%T|%r|%j|%k' 2>&1").out;
    }
  }
  // the daemon dies while members run; the new one finds them in Slurm
  wait_status(*d, jobs[2], running, 120);
  d->kill9();
  d = std::make_unique<Daemon>(root, slurm_flags());
  for (const auto& id : jobs) {
    const auto j = d->wait_done(id, 300);
    EXPECT_EQ(j["status"], "successful") << j.dump();
  }
  EXPECT_NE(d->log().find("following"), std::string::npos) << d->log();
  for (std::size_t k = 0; k < jobs.size(); ++k) {
    const auto dir = d->data_dir() / "jobs" / jobs[k];
    EXPECT_EQ(completed_runs(dir), 1) << "member " << k;  // none ran to completion twice
    const auto j = d->get("/jobs/" + jobs[k]).json();
    EXPECT_EQ(j["attempts"], k < 2 ? 2 : 1) << j.dump();
    // the log of record holds the last attempt's events once each: its snapshots (at 0 and
    // 6 s, and at the end where that is later) and one end
    const auto events = d->get("/jobs/" + jobs[k] + "/events?format=ndjson");
    int snapshots = 0, ends = 0;
    std::set<std::int64_t> seqs;
    std::istringstream in(events.body);
    for (std::string line; std::getline(in, line);) {
      const auto e = json::parse(line, nullptr, false);
      if (!e.is_object()) continue;
      EXPECT_TRUE(seqs.insert(e.value("id", std::int64_t{0})).second) << line;
      if (e.value("attempt", 0) == j["attempts"].get<int>() && e.value("event", "") == "snapshot") ++snapshots;
      if (e.value("event", "") == "end") ++ends;
    }
    EXPECT_EQ(snapshots, k == 0 ? 2 : 3) << "member " << k << ": " << events.body.substr(0, 2000);
    EXPECT_EQ(ends, 1) << "member " << k;
  }
  EXPECT_EQ(d->terminate(), 0);
  fs::remove_all(root);
}

TEST(SlurmExecutor, ACancelKeepsTheResultsAsALocalOneDoesAndAJobThatCannotStartSaysWhy) {
  if (!g_skip.empty()) GTEST_SKIP() << g_skip;
  auto root = make_temp_dir("slurm-cancel");
  fs::create_directories(root / "a");
  fs::create_directories(root / "b");
  {
    Daemon d(root / "a", slurm_flags());
    auto r = d.post("/jobs", tiny_case(6.0).dump());
    ASSERT_EQ(r.status, 201) << r.body;
    const std::string id = r.json()["jobID"];
    wait_status(d, id, [](const json& j) { return j.value("progress", 0) > 10; }, 120);
    EXPECT_EQ(d.post("/jobs/" + id + "/cancel", "").status, 202);
    const json j = d.wait_done(id, 120);
    EXPECT_EQ(j["status"], "failed");
    EXPECT_EQ(j["message"].get<std::string>().rfind("cancelled by the client at t = ", 0), 0u) << j.dump();
    EXPECT_EQ(j["summary"]["outcome"], "cancelled") << j.dump();
    EXPECT_EQ(d.get("/jobs/" + id + "/results/results.h5").status, 200);
    EXPECT_EQ(d.get("/jobs/" + id + "/results/snapshots/0").status, 200);
    // the stream heard it start: a status event running, with its node
    const auto events = d.get("/jobs/" + id + "/events?format=ndjson").body;
    EXPECT_NE(events.find(R"("status":"running")"), std::string::npos) << events.substr(0, 3000);
    EXPECT_EQ(d.terminate(), 0);
  }
  {
    // a liqsph that the node does not have: failed at once, saying why, not re-queued
    Daemon d(root / "b", slurm_flags({"--slurm-liqsph", "/no/such/liqsph"}));
    EXPECT_NE(d.log().find("not an executable file"), std::string::npos) << d.log();
    auto r = d.post("/jobs", tiny_case(0.05).dump());
    ASSERT_EQ(r.status, 201) << r.body;
    const json j = d.wait_done(r.json()["jobID"], 120);
    EXPECT_EQ(j["status"], "failed");
    EXPECT_EQ(j["attempts"], 1);
    EXPECT_NE(j["message"].get<std::string>().find("did not start on its node"), std::string::npos) << j.dump();
    EXPECT_NE(j["message"].get<std::string>().find("/no/such/liqsph"), std::string::npos) << j.dump();
    EXPECT_EQ(d.terminate(), 0);
  }
  fs::remove_all(root);
}

TEST(SlurmExecutor, WithRecoveryResumeARunKilledOnTheNodeGoesOnFromItsCheckpoint) {
  if (!g_skip.empty()) GTEST_SKIP() << g_skip;
  auto root = make_temp_dir("slurm-resume");
  Daemon d(root, slurm_flags({"--recovery", "resume", "--checkpoint-every", "1"}));
  auto r = d.post("/jobs", tiny_case(6.0).dump());
  ASSERT_EQ(r.status, 201) << r.body;
  const std::string id = r.json()["jobID"];
  const auto dir = d.data_dir() / "jobs" / id;
  wait_status(d, id, [&](const json& j) { return j.value("progress", 0) > 30 && fs::exists(dir / "checkpoint.ckpt"); },
              120);
  const pid_t pid = run_pid(dir);
  ASSERT_GT(pid, 0);
  ::kill(pid, SIGKILL);
  const json j = d.wait_done(id, 300);
  EXPECT_EQ(j["status"], "successful") << j.dump();
  EXPECT_EQ(j["attempts"], 2);
  EXPECT_EQ(j["summary"]["resumed"], true) << j.dump();
  EXPECT_GT(j["summary"]["resumed_from_time"].get<double>(), 1.0) << j.dump();
  EXPECT_EQ(completed_runs(dir), 1);
  EXPECT_FALSE(fs::exists(dir / "checkpoint.ckpt"));  // a finished job needs none
  EXPECT_EQ(d.terminate(), 0);
  fs::remove_all(root);
}

TEST(SlurmExecutor, ARunPastItsTimeLimitFailsWithTimeoutAndTheDaemonKeepsServing) {
  if (!g_skip.empty()) GTEST_SKIP() << g_skip;
  auto root = make_temp_dir("slurm-timeout");
  // --time capped at one minute (slurm-max-time, as a partition's MaxTime would): the run
  // needs some five
  Daemon d(root, slurm_flags({"--slurm-max-time", "60"}));
  auto r = d.post("/jobs", tiny_case(180).dump());
  ASSERT_EQ(r.status, 201) << r.body;
  const std::string id = r.json()["jobID"];
  auto quick = d.post("/jobs", tiny_case(0.1).dump());
  ASSERT_EQ(quick.status, 201);
  EXPECT_EQ(d.wait_done(quick.json()["jobID"], 120)["status"], "successful");
  const json j = d.wait_done(id, 240);
  EXPECT_EQ(j["status"], "failed");
  EXPECT_NE(j["message"].get<std::string>().find("TIMEOUT"), std::string::npos) << j.dump();
  EXPECT_EQ(d.get("/health").status, 200);
  auto after = d.post("/jobs", tiny_case(0.1).dump());
  ASSERT_EQ(after.status, 201);
  EXPECT_EQ(d.wait_done(after.json()["jobID"], 120)["status"], "successful");
  EXPECT_EQ(d.terminate(), 0);
  fs::remove_all(root);
}

}  // namespace
