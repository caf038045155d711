// The Slurm executor's parts that need no cluster (issue 14 §1): Slurm's output as the
// executor reads it (captured from Slurm 22.05 on Debian 12), the resources and scripts it
// submits, the daemon's form of logged events, the subprocess runner, and the store's
// executor record (shown status, exactly-once ingestion, the poison-job limit).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "server/event_shaping.hpp"
#include "server/job_store.hpp"
#include "server/slurm_cli.hpp"
#include "server/slurm_submission.hpp"
#include "server/subprocess.hpp"

namespace fs = std::filesystem;
using nlohmann::json;
using namespace liqsphd;

namespace {

struct TempDir {
  fs::path path = fs::temp_directory_path() / ("liqsph-slurm-parts-" + std::to_string(::getpid()));
  TempDir() { fs::create_directories(path); }
  ~TempDir() { fs::remove_all(path); }
};

TEST(SlurmParse, SqueueLinesGiveStateReasonNodeAndTheWholeComment) {
  // squeue -h -r -t all --me -o '%i|%T|%r|%N|%j|%k', as Slurm 22.05 printed it
  const std::string out =
      "9|COMPLETED|None|liqsph-n1|liqsph-a7223d54|liqsph job a7223d54ebf741a93f180c6f3d479c48 attempt 1\n"
      "10|PENDING|Resources||s3.sh|(null)\n"
      "11_0|RUNNING|None|liqsph-n2|liqsph-arr|liqsph array y-1\n"
      "11_1|PENDING|Priority||liqsph-arr|a comment | with a bar\n";
  const auto jobs = slurm::parse_squeue(out);
  ASSERT_EQ(jobs.size(), 4u);
  EXPECT_EQ(jobs.at("9").state, "COMPLETED");
  EXPECT_EQ(jobs.at("9").comment, "liqsph job a7223d54ebf741a93f180c6f3d479c48 attempt 1");
  EXPECT_EQ(jobs.at("10").reason, "Resources");
  EXPECT_EQ(jobs.at("10").comment, "");
  EXPECT_EQ(jobs.at("11_0").node, "liqsph-n2");
  EXPECT_EQ(jobs.at("11_1").comment, "a comment | with a bar");
  EXPECT_EQ(slurm::describe(jobs.at("10")), "PENDING (Resources)");
  EXPECT_EQ(slurm::describe(jobs.at("11_0")), "RUNNING on liqsph-n2");
  EXPECT_TRUE(slurm::is_queued("PENDING"));
  EXPECT_FALSE(slurm::is_queued("RUNNING"));
  EXPECT_TRUE(slurm::is_active("COMPLETING"));
  EXPECT_FALSE(slurm::is_active("TIMEOUT"));
}

TEST(SlurmParse, ScontrolFindsTheJobOrArrayTaskAndItsExitSignal) {
  const std::string single =
      "JobId=12 JobName=liqsph-3f2a91c0 UserId=root(0) JobState=FAILED Reason=NonZeroExitCode "
      "Dependency=(null) Requeue=0 Restarts=0 BatchFlag=1 Reboot=0 ExitCode=0:9 NodeList=liqsph-n1 "
      "Comment=liqsph job 3f2a attempt 1\n";
  auto s = slurm::parse_scontrol(single, "12");
  ASSERT_TRUE(s);
  EXPECT_EQ(s->state, "FAILED");
  EXPECT_EQ(s->exit_code, 0);
  EXPECT_EQ(s->signal, 9);
  EXPECT_EQ(slurm::describe(*s), "FAILED (exit 0, signal 9, on liqsph-n1)");
  const std::string array =
      "JobId=14 ArrayJobId=11 ArrayTaskId=0 JobName=liqsph-arr JobState=TIMEOUT Reason=TimeLimit ExitCode=0:15 "
      "NodeList=liqsph-n1\n"
      "JobId=11 ArrayJobId=11 ArrayTaskId=1 JobName=liqsph-arr JobState=RUNNING Reason=None ExitCode=0:0 "
      "NodeList=liqsph-n2\n";
  s = slurm::parse_scontrol(array, "11_0");
  ASSERT_TRUE(s);
  EXPECT_EQ(s->state, "TIMEOUT");
  EXPECT_EQ(slurm::describe(*s), "TIMEOUT (TimeLimit)");
  s = slurm::parse_scontrol(array, "11_1");
  ASSERT_TRUE(s);
  EXPECT_EQ(s->state, "RUNNING");
  EXPECT_FALSE(slurm::parse_scontrol(array, "11_2"));
  EXPECT_EQ(slurm::parse_sbatch_id("1234\n"), "1234");
  EXPECT_EQ(slurm::parse_sbatch_id("1234;cluster-a\n"), "1234");
  EXPECT_EQ(slurm::parse_sbatch_id("Submitted batch job 1234\n"), "");
}

TEST(SlurmSubmission, ResourcesComeFromTheEstimate) {
  SlurmConfig c;
  c.cpus_per_run = 2;
  // no estimate: the default time, the minimum memory
  auto r = slurm::resources_for("", c);
  EXPECT_EQ(r.cpus, 2);
  EXPECT_EQ(r.time_s, 3600);
  EXPECT_EQ(r.memory_mb, 512);
  // 100 s high at 4 threads on 2 cpus: 200 s x 3 + 60 s; 1 GiB of state x 3 + 256 MiB
  const json e{{"wall_seconds", {{"predicted", 50}, {"high", 100}, {"threads", 4}}},
               {"memory", {{"state_bytes", 1073741824.0}}}};
  r = slurm::resources_for(e.dump(), c);
  EXPECT_EQ(r.time_s, 660);
  EXPECT_EQ(r.memory_mb, 3 * 1024 + 256);
  // a short run gets min-time
  const json quick{{"wall_seconds", {{"high", 1}, {"threads", 1}}}};
  EXPECT_EQ(slurm::resources_for(quick.dump(), c).time_s, 300);
  // a scene too large to build at submission: its rough cost counts particles only
  const json rough{{"fluid_particles", 1e6}, {"wall_seconds", {{"high", 4000}, {"threads", 2}}}};
  r = slurm::resources_for(rough.dump(), c);
  EXPECT_EQ(r.time_s, 12060);
  EXPECT_EQ(r.memory_mb, static_cast<long>(std::ceil(1e6 * 1024 * 3 / 1048576.0 + 256)));
  c.max_time_s = 120;  // the partition's limit, say
  EXPECT_EQ(slurm::resources_for(e.dump(), c).time_s, 120);
  EXPECT_EQ(slurm::slurm_time(660), "00:11:00");
  EXPECT_EQ(slurm::slurm_time(90061), "1-01:01:01");
}

TEST(SlurmSubmission, TheJobScriptRunsLiqsphOnItsFolderWithTheEventLog) {
  Config c;
  c.slurm.cpus_per_run = 3;
  c.limits.max_steps = 1000;
  TempDir tmp;
  const slurm::SubmitJob job{"0123456789abcdef0123456789abcdef", 2, R"({"name":"x","numerics":{"max_steps":5000}})",
                             "", tmp.path / "it's here"};
  slurm::write_job_files(job, c, "/opt/liqsph/bin/liqsph");
  const auto script = [&] {
    std::ifstream in(job.dir / "job.sh");
    return std::string(std::istreambuf_iterator<char>(in), {});
  }();
  EXPECT_NE(script.find("cd '" + (tmp.path / "it'\\''s here").string() + "' || exit 1"), std::string::npos) << script;
  EXPECT_NE(script.find("exec '/opt/liqsph/bin/liqsph' run case.json --out . --quiet --threads 3 --events "
                        "events-2.ndjson"),
            std::string::npos)
      << script;
  EXPECT_EQ(script.find("--resume"), std::string::npos);
  std::ifstream in(job.dir / "case.json");
  EXPECT_EQ(json::parse(in)["numerics"]["max_steps"], 1000);  // the server's max-steps applies
  c.recovery = "resume";
  const auto resuming = slurm::job_script(job, c, "liqsph");
  EXPECT_NE(resuming.find("[ -f checkpoint.ckpt ] && set -- --resume"), std::string::npos);
  EXPECT_NE(resuming.find("--checkpoint checkpoint.ckpt --checkpoint-every 60 \"$@\""), std::string::npos);

  const auto args = slurm::sbatch_args(c.slurm, {3, 700, 660}, slurm::job_name(job.id),
                                       slurm::job_comment(job.id, 2), "out-%j", "0-3");
  for (const char* want : {"--job-name=liqsph-01234567", "--comment=liqsph job 0123456789abcdef0123456789abcdef attempt 2",
                           "--cpus-per-task=3", "--mem=700M", "--time=00:11:00", "--no-requeue", "--array=0-3"})
    EXPECT_NE(std::find(args.begin(), args.end(), want), args.end()) << want;
  const auto array = slurm::array_script({"/a/job.sh", "/b/job.sh"});
  EXPECT_NE(array.find("1) exec /bin/sh '/b/job.sh' ;;"), std::string::npos) << array;
}

TEST(EventShaping, LoggedProbesAreBatchedUnderMaxEventBytesAndHugeOnesReferenced) {
  json samples{{"samples", json::array()}};
  for (int k = 0; k < 40; ++k) samples["samples"].push_back({{"probe", "front"}, {"time", 0.01 * k}, {"values", {{"front_x", 0.1 * k}}}});
  json big = json::array();
  for (int k = 0; k < 400; ++k) big.push_back(1.5);
  samples["samples"].push_back({{"probe", "line"}, {"time", 0.5}, {"values", {{"p", big}}}});
  const auto events = probe_events_from_log("job1", samples, 1024);
  ASSERT_GT(events.size(), 1u);
  std::size_t items = 0;
  for (const auto& e : events) {
    EXPECT_LE(e.size(), 1024u);
    const auto j = json::parse(e);
    items += j["samples"].size();
  }
  EXPECT_EQ(items, 41u);  // none lost
  const auto last = json::parse(events.back())["samples"].back();
  EXPECT_EQ(last["in_results_file"], true);
  EXPECT_EQ(last["href"], "/jobs/job1/results/probes/line");
  EXPECT_EQ(json::parse(snapshot_event_data("job1", {{"index", 3}, {"time", 0.1}}))["href"],
            "/jobs/job1/results/snapshots/3");
}

TEST(Subprocess, OutputExitCodesAndTimeouts) {
  auto r = run_command({"sh", "-c", "echo out; echo err >&2; exit 3"}, 10);
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_EQ(r.out, "out\n");
  EXPECT_EQ(r.err, "err\n");
  EXPECT_EQ(r.why("sh"), "sh failed (exit 3): err");
  r = run_command({"sleep", "10"}, 0.2);
  EXPECT_TRUE(r.timed_out);
  EXPECT_FALSE(r.ok());
  r = run_command({"/no/such/tool"}, 1);
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.why("/no/such/tool").find("could not run"), std::string::npos);
}

TEST(StoreExecutorRecord, ShownStatusIngestionOnceAndThePoisonLimit) {
  TempDir tmp;
  JobStore store((tmp.path / "db.sqlite").string());
  const auto [a, fresh] = store.create({"alice", "tiny", "{}", std::nullopt, ""});
  ASSERT_TRUE(fresh);
  auto claim = store.claim("slurm", 60);
  ASSERT_TRUE(claim);
  store.set_exec({{a.id, "slurm:77", "accepted", "PENDING (Resources)"}});
  // queued by the cluster: a client sees accepted, and the list and the counts agree
  EXPECT_EQ(store.get(a.id)->exec_message, "PENDING (Resources)");
  EXPECT_EQ(store.list("", {"accepted"}, std::nullopt, 10).size(), 1u);
  EXPECT_EQ(store.list("", {"running"}, std::nullopt, 10).size(), 0u);
  EXPECT_EQ(store.count_by_status()["accepted"], 1);
  EXPECT_EQ(store.claim("slurm", 60), std::nullopt);  // never claimed twice
  const auto running = store.running_jobs();
  ASSERT_EQ(running.size(), 1u);
  EXPECT_EQ(running[0].exec_ref, "slurm:77");

  std::vector<TailedEvent> events{{"header", R"({"probe_count":0})", -1, R"({"probes":[]})"},
                                  {"progress", R"({"progress":40})", 40, ""}};
  const auto seqs = store.ingest_events(a.id, claim->attempt, events, 123);
  ASSERT_TRUE(seqs);
  EXPECT_EQ(seqs->size(), 2u);
  auto row = store.get(a.id);
  EXPECT_EQ(row->log_offset, 123u);
  EXPECT_EQ(row->progress, 40);
  EXPECT_EQ(row->header_json, R"({"probes":[]})");
  // a stale attempt logs nothing
  EXPECT_FALSE(store.ingest_events(a.id, claim->attempt + 1, events, 999));
  EXPECT_EQ(store.get(a.id)->log_offset, 123u);

  // interrupted on the cluster: re-queued with its record cleared, then failed at the limit
  EXPECT_EQ(store.interrupted(a.id, "NODE_FAIL", 2).outcome, "accepted");
  row = store.get(a.id);
  EXPECT_EQ(row->status, "accepted");
  EXPECT_EQ(row->exec_ref, "");
  EXPECT_EQ(row->log_offset, 0u);
  EXPECT_EQ(row->message, "re-queued: NODE_FAIL");  // why it waits again
  ASSERT_TRUE(store.claim("slurm", 60));
  EXPECT_EQ(store.get(a.id)->message, "");
  EXPECT_EQ(store.interrupted(a.id, "NODE_FAIL", 2).outcome, "failed");
  row = store.get(a.id);
  EXPECT_EQ(row->status, "failed");
  EXPECT_NE(row->message.find("max-interruptions = 2"), std::string::npos) << row->message;
  EXPECT_NE(row->message.find("NODE_FAIL"), std::string::npos) << row->message;
  EXPECT_EQ(store.interrupted(a.id, "again", 2).outcome, "");
}

}  // namespace
