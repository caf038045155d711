#pragma once
// WorkerPool: `workers` threads, each claiming one accepted job at a time from the store
// and running it with run_case on `threads_per_worker` OpenMP threads (so workers x
// threads never exceeds the configured cores). A job is stopped only through run_case's
// progress callback: dismissal (DELETE) and drain (SIGTERM: the job goes back to accepted)
// both set a flag that the next progress report reads.
//
// No fault leaves a worker thread as an exception: a job that throws (bad input that got
// past validation, std::bad_alloc, a full disk, a database locked for longer than the
// worker's patience) fails with the reason, and the worker takes the next one. While the
// data folder is below its free-space floor (DiskGuard) workers claim nothing.
#include <atomic>
#include <condition_variable>
#include <filesystem>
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
#include "server/executor.hpp"
#include "server/job_store.hpp"
#include "server/metrics.hpp"

namespace liqsphd {

// The local executor: `workers` threads of this daemon claim jobs from the store and run
// them with `threads-per-worker` OpenMP threads each (server/executor.hpp says what each
// call promises).
class WorkerPool : public Executor {
 public:
  WorkerPool(const Config& config, JobStore& store, EventHub& hub, Metrics& metrics, DiskGuard& disk);
  ~WorkerPool() override;

  // Jobs left 'running' go back to the queue, or fail as poison jobs
  // (JobStore::recover_interrupted); the workers retry a write the database cannot take now.
  bool recover_interrupted() override;
  void start() override;
  void wake() override;
  bool dismiss(const std::string& job_id) override;
  void cancel(const std::string& job_id) override;
  void drain() override;
  std::size_t running() const override;

  std::filesystem::path job_dir(const std::string& id) const override;
  const char* name() const override { return "local"; }

 private:
  enum Stop : int { kRun = 0, kDismiss = 1, kRequeue = 2, kDiskLow = 3, kCancel = 4 };
  struct Control {
    std::atomic<int> stop{kRun};
  };
  void loop(int index);
  void run_job(const Claim& claim);
  // The store's half of a job's end, retried briefly: a failing write must not lose the
  // outcome, nor take the worker down.
  void record_outcome(const Claim& claim, const std::string& status, const std::string& message,
                      const std::string& summary_text);
  void note_refusal(const std::string& why);

  const Config& config_;
  JobStore& store_;
  EventHub& hub_;
  Metrics& metrics_;
  DiskGuard& disk_;
  std::mutex recover_m_;
  bool recover_pending_ = true;
  std::string refusal_logged_;  // guarded by m_
  std::vector<std::thread> threads_;
  std::atomic<bool> stopping_{false};
  mutable std::mutex m_;
  std::condition_variable cv_;
  bool pending_ = false;
  std::map<std::string, std::shared_ptr<Control>> running_;
  // Cancels that arrived between a job's claim and its worker's start (guarded by m_).
  std::set<std::string> cancel_pending_;
};

}  // namespace liqsphd
