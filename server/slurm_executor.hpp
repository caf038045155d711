#pragma once
// SlurmExecutor (issue 14 §1): `executor = slurm`. Each claimed job is submitted with sbatch
// (one job, or one --array for the members of a study claimed together) to run `liqsph run`
// in its folder on the shared file system. One thread of this daemon follows them all:
//   - one squeue per poll for every liqsph job of this user; scontrol for one that has left
//     squeue's view;
//   - each run's NDJSON event log (clients/cli/event_log.hpp), tailed into the event log of
//     record and the live streams, with the offset stored in the same transaction;
//   - a client is shown 'accepted' with Slurm's reason while Slurm queues the job
//     ("PENDING (Resources)"), then 'running', then the outcome.
// Crash safety across the boundary: the Slurm job id is stored with the job, and the job's
// comment names it ("liqsph job <id> attempt <n>"), so a daemon killed with kill -9 finds
// every job again on restart without resubmitting it; a job that dies on the cluster (node
// failure, scancel from outside, a kill on the node) is re-queued (recovery = requeue) or
// resumed from its checkpoint (recovery = resume), up to max-interruptions; a result is
// published once Slurm says the run has exited, never from a log alone. A drain (SIGTERM)
// leaves the Slurm jobs running: the next daemon follows them on.
#include <atomic>
#include <condition_variable>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "server/config.hpp"
#include "server/disk_guard.hpp"
#include "server/event_hub.hpp"
#include "server/event_log_tailer.hpp"
#include "server/executor.hpp"
#include "server/job_store.hpp"
#include "server/metrics.hpp"
#include "server/slurm_cli.hpp"

namespace liqsphd {

class SlurmExecutor : public Executor {
 public:
  SlurmExecutor(const Config& config, JobStore& store, EventHub& hub, Metrics& metrics, DiskGuard& disk);
  ~SlurmExecutor() override;

  // Adopts the jobs the store has running: by their stored Slurm id, else by the comment
  // their submission carried; one that Slurm never got goes back to the queue. Pending while
  // squeue does not answer.
  bool recover_interrupted() override;
  void start() override;
  void wake() override;
  bool dismiss(const std::string& job_id) override;
  void cancel(const std::string& job_id) override;
  // Stops following; the Slurm jobs go on, and the next start-up adopts them.
  void drain() override;
  std::size_t running() const override;
  std::filesystem::path job_dir(const std::string& id) const override;
  const char* name() const override { return "slurm"; }
  std::string problem() const override;

  // The liqsph binary the job scripts run: slurm-liqsph, else the one beside liqsphd.
  static std::string default_liqsph_binary();

  struct Tracked;  // one job followed (server/slurm_tracked.hpp)

 private:
  enum class Ask { None, Cancel, Dismiss };
  // A client's cancel, kept in the job's folder until it is carried out, so that a daemon
  // restarted meanwhile still carries it out.
  static constexpr const char* kCancelMarker = "cancel-requested";

  void loop();
  void pass();
  // One job: its log tailed, its Slurm state read; true once it is over (forget it).
  // by_comment: Slurm's id of every liqsph job by its comment (array members by the
  // array's manifest), for a job whose sbatch answer was lost.
  bool follow(Tracked& t, const std::map<std::string, slurm::JobState>& queue,
              const std::map<std::string, std::string>& by_comment);
  void tail(Tracked& t);
  void ingest(Tracked& t, const std::vector<EventLogTailer::Line>& lines);
  bool rescan_end(Tracked& t);
  // false: not yet (a clean exit whose end line is not visible yet)
  bool conclude(Tracked& t, const slurm::JobState& s, bool gone);
  std::map<std::string, std::string> comment_index(const std::map<std::string, slurm::JobState>& queue) const;
  void forget(const std::string& id);
  void record_end(Tracked& t, const std::string& status, const std::string& message, const std::string& summary);
  // What a client is shown changes: stored, and told to the streams as a status event.
  void show(Tracked& t, const std::string& shown, const std::string& message);
  void publish_requeue(const std::string& id, const JobStore::Requeued& r);
  void dispatch();
  void submit(std::vector<ExecJob> jobs);
  void track(const ExecJob& job, const std::string& ref, const std::string& shown, const std::string& message);
  Ask ask_for(const std::string& id);
  bool adopt_all(const std::map<std::string, slurm::JobState>& queue);

  const Config& config_;
  JobStore& store_;
  EventHub& hub_;
  Metrics& metrics_;
  DiskGuard& disk_;
  slurm::Commands slurm_;
  std::string liqsph_bin_;
  std::filesystem::path jobs_root_;

  std::map<std::string, std::unique_ptr<Tracked>> tracked_;  // the loop thread's own
  bool recovered_ = false;                                    // the loop thread's (and start-up's)
  double submit_backoff_until_ = 0;
  std::string last_problem_;  // guarded by m_: the controller's last failure ("" = answers)

  mutable std::mutex m_;  // guards what HTTP threads reach: below
  std::condition_variable cv_;
  bool pending_ = false;
  std::atomic<bool> stopping_{false};
  std::set<std::string> known_;      // ids tracked (or being submitted)
  std::map<std::string, Ask> asks_;  // cancels and dismissals for the loop to carry out
  std::thread thread_;
};

}  // namespace liqsphd
