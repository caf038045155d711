// The Slurm executor's crash windows, made to happen on purpose with stand-ins for Slurm's
// tools (tests/server/fake_slurm/: sbatch runs the job script at once, squeue and scontrol
// report what a state file says, and the test holds a job RUNNING after its run has
// ended). No root and no cluster needed, so these run everywhere:
//   - a daemon stopped after it read a run's end line, but before Slurm said the run had
//     exited, finds that end again on restart: successful once, not re-run;
//   - an sbatch whose answer comes too late (killed at slurm-command-timeout) had submitted
//     the job: the daemon finds it by its comment and runs it once, not twice.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>

#include "daemon.hpp"
#include "slurm_runs.hpp"

using namespace svctest;
using nlohmann::json;

namespace {

struct FakeSlurm {
  fs::path dir;
  explicit FakeSlurm(const fs::path& root) : dir(root / "fake-slurm") {
    fs::create_directories(dir / "jobs");
    ::setenv("FAKE_SLURM_DIR", dir.c_str(), 1);
  }
  std::vector<std::string> flags(std::vector<std::string> more = {}) const {
    std::vector<std::string> f{"--executor", "slurm", "--slurm-poll", "0.2", "--slurm-bin-dir",
                               std::string(LIQSPH_SOURCE_DIR) + "/tests/server/fake_slurm"};
    f.insert(f.end(), more.begin(), more.end());
    return f;
  }
  void touch(const char* name, const std::string& text = "") const { std::ofstream(dir / name) << text; }
};

bool file_has(const fs::path& p, const std::string& text) { return read_text(p).find(text) != std::string::npos; }

TEST(FakeSlurm, AnEndLineReadBeforeARestartIsFoundAgainAndTheRunIsNotRepeated) {
  auto root = make_temp_dir("fake-slurm-end");
  FakeSlurm slurm(root);
  slurm.touch("hold");  // the job stays RUNNING after its run ends, until released
  auto d = std::make_unique<Daemon>(root, slurm.flags());
  auto r = d->post("/jobs", tiny_case(0.05).dump());
  ASSERT_EQ(r.status, 201) << r.body;
  const std::string id = r.json()["jobID"];
  const auto log = d->data_dir() / "jobs" / id / "events-1.ndjson";
  for (int i = 0; i < 600 && !file_has(log, R"("type":"end")"); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_TRUE(file_has(log, R"("type":"end")")) << d->log();
  // the daemon reads the whole log (its offset now past the end line), then stops
  for (int i = 0; i < 100; ++i) {
    if (d->get("/jobs/" + id).json().value("progress", 0) == 100) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  EXPECT_EQ(d->get("/jobs/" + id).json()["status"], "running");  // Slurm has not said it exited
  EXPECT_EQ(d->terminate(), 0);
  d = std::make_unique<Daemon>(root, slurm.flags());
  fs::remove(slurm.dir / "hold");
  const json j = d->wait_done(id, 60);
  EXPECT_EQ(j["status"], "successful") << j.dump();
  EXPECT_EQ(j["attempts"], 1) << j.dump();
  EXPECT_EQ(completed_runs(d->data_dir() / "jobs" / id), 1);
  EXPECT_EQ(d->terminate(), 0);
  fs::remove_all(root);
}

TEST(FakeSlurm, AnSbatchAnswerTooLateIsFoundByItsCommentAndRunOnce) {
  auto root = make_temp_dir("fake-slurm-late");
  FakeSlurm slurm(root);
  slurm.touch("sbatch_sleep", "3");  // past the daemon's patience of 1 s
  Daemon d(root, slurm.flags({"--slurm-command-timeout", "1"}));
  auto r = d.post("/jobs", tiny_case(0.05).dump());
  ASSERT_EQ(r.status, 201) << r.body;
  const std::string id = r.json()["jobID"];
  const json j = d.wait_done(id, 60);
  EXPECT_EQ(j["status"], "successful") << j.dump() << d.log();
  EXPECT_EQ(j["attempts"], 1) << j.dump();
  EXPECT_EQ(j["executor"]["job_id"], "101") << j.dump();  // the one sbatch took
  EXPECT_EQ(completed_runs(d.data_dir() / "jobs" / id), 1);
  EXPECT_NE(d.log().find("did not answer"), std::string::npos) << d.log();
  EXPECT_EQ(d.terminate(), 0);
  fs::remove_all(root);
}

}  // namespace
