#include "server/workers.hpp"

#include <omp.h>

#include <algorithm>
#include <cstdio>

#include "api/case_parser.hpp"
#include "api/status_json.hpp"
#include "core/sim/checkpoint.hpp"
#include "core/sim/run.hpp"
#include "server/job_sink.hpp"

namespace liqsphd {

WorkerPool::WorkerPool(const Config& config, JobStore& store, EventHub& hub, Metrics& metrics)
    : config_(config), store_(store), hub_(hub), metrics_(metrics) {}

WorkerPool::~WorkerPool() { drain(); }

void WorkerPool::start() {
  for (int i = 0; i < config_.workers; ++i) threads_.emplace_back([this, i] { loop(i); });
}

void WorkerPool::wake() {
  {
    std::lock_guard lock(m_);
    pending_ = true;
  }
  cv_.notify_all();
}

bool WorkerPool::cancel(const std::string& id) {
  std::lock_guard lock(m_);
  auto it = running_.find(id);
  if (it == running_.end()) return false;
  it->second->stop = kDismiss;
  return true;
}

void WorkerPool::drain() {
  {
    std::lock_guard lock(m_);
    stopping_ = true;
    for (auto& [_, c] : running_) {
      int expected = kRun;
      c->stop.compare_exchange_strong(expected, kRequeue);
    }
  }
  cv_.notify_all();
  for (auto& t : threads_)
    if (t.joinable()) t.join();
  threads_.clear();
}

std::size_t WorkerPool::running() const {
  std::lock_guard lock(m_);
  return running_.size();
}

std::filesystem::path WorkerPool::job_dir(const std::string& id) const { return config_.data_dir / "jobs" / id; }

void WorkerPool::loop(int index) {
  const std::string name = "worker-" + std::to_string(index);
  // OpenMP's thread count is per calling thread: each worker sets its own share.
  omp_set_num_threads(config_.threads_per_worker);
  while (!stopping_) {
    std::optional<Claim> claim;
    try {
      claim = store_.claim(name, config_.lease_s);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "liqsphd: %s: claim failed: %s\n", name.c_str(), e.what());
    }
    if (claim) {
      run_job(*claim);
      continue;
    }
    // Nothing queued: sleep until a submission (or a periodic re-check, which also picks
    // up jobs re-queued by an expired lease).
    std::unique_lock lock(m_);
    cv_.wait_for(lock, std::chrono::seconds(1), [&] { return pending_ || stopping_.load(); });
    pending_ = false;
  }
}

void WorkerPool::run_job(const Claim& claim) {
  auto control = std::make_shared<Control>();
  {
    std::lock_guard lock(m_);
    // A drain that began between the claim and here must still see this job.
    if (stopping_) control->stop = kRequeue;
    running_[claim.id] = control;
  }
  const auto dir = job_dir(claim.id);
  const bool resume_mode = config_.recovery == "resume";
  const auto checkpoint = dir / "checkpoint.ckpt";
  bool suspended = false;
  std::string status = "failed", message;
  std::string summary_text;
  try {
    auto spec = liqsph::api::parse_case(claim.case_json);
    spec.threads = config_.threads_per_worker;
    spec.max_steps = std::min(spec.max_steps, config_.limits.max_steps);
    auto sink = std::make_unique<JobSink>(store_, hub_, claim.id, claim.attempt, dir);
    auto progress = [&](const liqsph::Progress& p) {
      const auto live = liqsph::api::dump(liqsph::api::progress_json(p));
      const auto seq = store_.record_progress(claim.id, claim.attempt, liqsph::api::progress_percent(p), live,
                                              config_.lease_s);
      if (!seq) {
        int expected = kRun;
        control->stop.compare_exchange_strong(expected, kDismiss);
        return false;
      }
      hub_.publish(claim.id, {*seq, "progress", live});
      metrics_.set_solver_rate(claim.id, p.particle_steps_per_second);
      // With checkpoints a drain suspends the run (suspend_requested) instead of cancelling it.
      return control->stop.load() == kRun || (resume_mode && control->stop.load() == kRequeue);
    };
    liqsph::RunControl rc;
    // DELETE (kDismiss), a drain without checkpoints, a low disk: run_case stops within one
    // solver step or one snapshot write, set-up and outputs included (core/sim/cancel.hpp),
    // where the progress callback above runs only between steps.
    rc.cancel_requested = [&control, resume_mode] {
      const int s = control->stop.load(std::memory_order_relaxed);
      return s != kRun && !(resume_mode && s == kRequeue);
    };
    if (resume_mode) {
      rc.checkpoint_path = checkpoint;
      rc.checkpoint_every_s = config_.checkpoint_every_s;
      rc.suspend_requested = [&control] { return control->stop.load(std::memory_order_relaxed) == kRequeue; };
      std::error_code ec;
      if (std::filesystem::exists(checkpoint, ec)) rc.resume_from = checkpoint;
    }
    if (control->stop == kRun) {
      liqsph::RunSummary summary;
      try {
        summary = liqsph::run_case(spec, *sink, progress, config_.progress_period_s, rc);
      } catch (const liqsph::CheckpointError& e) {
        // An unusable checkpoint: start over from t = 0 rather than fail the job.
        std::fprintf(stderr, "liqsphd: job %s: checkpoint unusable (%s); starting afresh\n", claim.id.c_str(), e.what());
        std::filesystem::remove(checkpoint);
        rc.resume_from.clear();
        sink = std::make_unique<JobSink>(store_, hub_, claim.id, claim.attempt, dir);
        summary = liqsph::run_case(spec, *sink, progress, config_.progress_period_s, rc);
      }
      suspended = summary.outcome == liqsph::RunOutcome::Suspended;
      summary_text = liqsph::api::dump(liqsph::api::summary_json(summary));
      if (summary.outcome == liqsph::RunOutcome::Completed) {
        status = "successful";
      } else if (summary.outcome == liqsph::RunOutcome::Unstable) {
        message = "unstable: " + summary.reason;
      } else {
        message = summary.reason;
      }
    }
  } catch (const liqsph::api::ValidationError& e) {
    message = std::string("invalid case: ") + e.what();
  } catch (const std::exception& e) {
    message = e.what();
  }
  metrics_.clear_solver_rate(claim.id);
  const int stop = control->stop.load();
  if (stop == kRequeue || suspended) {
    store_.requeue(claim.id, suspended ? "daemon shutting down; checkpointed" : "daemon shutting down");
  } else if (stop == kDismiss) {
    // Already dismissed in the store (that wrote the "end" event); drop its files.
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
  } else if (std::error_code ec; store_.finish(claim.id, status, message, summary_text)) {
    std::filesystem::remove(checkpoint, ec);  // run_case leaves it; a finished job needs none
    nlohmann::json end{{"status", status}, {"message", message}};
    if (!summary_text.empty()) end["summary"] = nlohmann::json::parse(summary_text);
    const auto data = liqsph::api::dump(end);
    const auto seq = store_.append_event(claim.id, claim.attempt, "end", data);
    hub_.publish(claim.id, {seq, "end", data});
  }
  std::lock_guard lock(m_);
  running_.erase(claim.id);
}

}  // namespace liqsphd
