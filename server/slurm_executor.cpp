#include "server/slurm_executor.hpp"

#include <unistd.h>

#include <cstdio>
#include <fstream>

#include "server/event_log_tailer.hpp"
#include "server/slurm_submission.hpp"
#include "server/slurm_tracked.hpp"

namespace liqsphd {



std::string SlurmExecutor::default_liqsph_binary() {
  std::error_code ec;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const auto dir = self.parent_path();
    // installed side by side, or in the build tree (build/server/liqsphd, build/clients/cli/liqsph)
    for (const auto& p : {dir / "liqsph", dir.parent_path() / "clients" / "cli" / "liqsph"})
      if (::access(p.c_str(), X_OK) == 0) return p.string();
  }
  return "liqsph";
}

SlurmExecutor::SlurmExecutor(const Config& config, JobStore& store, EventHub& hub, Metrics& metrics, DiskGuard& disk)
    : config_(config),
      store_(store),
      hub_(hub),
      metrics_(metrics),
      disk_(disk),
      slurm_(config.slurm.bin_dir, config.slurm.command_timeout_s),
      liqsph_bin_(config.slurm.liqsph.empty() ? default_liqsph_binary() : config.slurm.liqsph),
      jobs_root_((config.slurm.shared_dir.empty() ? config.data_dir : config.slurm.shared_dir) / "jobs") {
  // The nodes may mount it elsewhere, so this is no refusal; but a path not even here is
  // worth saying at once (a job that cannot start fails saying the same).
  if (liqsph_bin_.find('/') != std::string::npos && ::access(liqsph_bin_.c_str(), X_OK) != 0)
    std::fprintf(stderr, "liqsphd: warning: slurm-liqsph %s is not an executable file on this host; "
                         "the compute nodes must have it at that path\n", liqsph_bin_.c_str());
}

SlurmExecutor::~SlurmExecutor() { drain(); }

std::filesystem::path SlurmExecutor::job_dir(const std::string& id) const { return jobs_root_ / id; }

void SlurmExecutor::start() {
  thread_ = std::thread([this] { loop(); });
}

std::string SlurmExecutor::problem() const {
  std::lock_guard lock(m_);
  return last_problem_.empty() ? "" : "the Slurm controller does not answer (" + last_problem_ + "): jobs are neither "
                                      "submitted nor followed until it does";
}

void SlurmExecutor::wake() {
  {
    std::lock_guard lock(m_);
    pending_ = true;
  }
  cv_.notify_all();
}

bool SlurmExecutor::dismiss(const std::string& id) {
  {
    std::lock_guard lock(m_);
    if (!known_.count(id)) return false;
    asks_[id] = Ask::Dismiss;
  }
  wake();
  return true;
}

void SlurmExecutor::cancel(const std::string& id) {
  {
    std::lock_guard lock(m_);
    auto& a = asks_[id];
    if (a == Ask::None) a = Ask::Cancel;  // a dismissal says more
  }
  // kept until carried out: a daemon restarted before then carries it out (adopt_all)
  std::ofstream(job_dir(id) / kCancelMarker).put('\n');
  wake();
}

void SlurmExecutor::forget(const std::string& id) {
  metrics_.clear_solver_rate(id);
  std::lock_guard lock(m_);
  known_.erase(id);
  asks_.erase(id);
}

void SlurmExecutor::drain() {
  stopping_ = true;
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

std::size_t SlurmExecutor::running() const {
  std::lock_guard lock(m_);
  return known_.size();
}

SlurmExecutor::Ask SlurmExecutor::ask_for(const std::string& id) {
  std::lock_guard lock(m_);
  auto it = asks_.find(id);
  return it == asks_.end() ? Ask::None : it->second;
}

void SlurmExecutor::loop() {
  JobStore::Patience patience(config_.worker_db_patience_s);
  while (!stopping_) {
    try {
      pass();
    } catch (const std::exception& e) {
      std::fprintf(stderr, "liqsphd: slurm executor: %s\n", e.what());
    }
    std::unique_lock lock(m_);
    cv_.wait_for(lock, std::chrono::duration<double>(config_.slurm.poll_s),
                 [&] { return pending_ || stopping_.load(); });
    pending_ = false;
  }
}

void SlurmExecutor::pass() {
  std::string error;
  const auto queue = slurm_.squeue(error);
  if (!queue) {
    // The controller does not answer: no state can be decided, and nothing is submitted;
    // the runs go on meanwhile, and their logs still reach the streams.
    {
      std::lock_guard lock(m_);
      if (error != last_problem_) std::fprintf(stderr, "liqsphd: slurm executor: %s; retrying\n", error.c_str());
      last_problem_ = error;
    }
    for (auto& [id, t] : tracked_) {
      try {
        if (ask_for(id) != Ask::Dismiss) tail(*t);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "liqsphd: slurm executor: job %s: %s\n", id.c_str(), e.what());
      }
    }
    return;
  }
  {
    std::lock_guard lock(m_);
    if (!last_problem_.empty()) std::fprintf(stderr, "liqsphd: slurm executor: squeue answers again\n");
    last_problem_.clear();
  }
  if (!recovered_ && !adopt_all(*queue)) return;
  recovered_ = true;
  const auto by_comment = comment_index(*queue);
  for (auto it = tracked_.begin(); it != tracked_.end();) {
    bool over = false;
    try {
      over = follow(*it->second, *queue, by_comment);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "liqsphd: slurm executor: job %s: %s\n", it->first.c_str(), e.what());
    }
    if (over) {
      forget(it->first);
      it = tracked_.erase(it);
    } else {
      ++it;
    }
  }
  if (!stopping_) dispatch();
}

std::map<std::string, std::string> SlurmExecutor::comment_index(
    const std::map<std::string, slurm::JobState>& queue) const {
  // Array members, by the manifest each array's submission wrote: "task job-id attempt".
  std::map<std::string, std::string> by_comment;  // comment -> Slurm id
  for (const auto& [id, s] : queue) {
    if (s.comment.starts_with("liqsph job ")) by_comment[s.comment] = id;
    if (!s.comment.starts_with("liqsph array ")) continue;
    const auto manifest = jobs_root_.parent_path() / "arrays" / (s.comment.substr(13) + ".members");
    std::ifstream in(manifest);
    std::string task, job;
    int attempt = 0;
    while (in >> task >> job >> attempt) {
      const auto base = id.substr(0, id.find('_'));
      if (queue.count(base + "_" + task)) by_comment[slurm::job_comment(job, attempt)] = base + "_" + task;
    }
  }
  return by_comment;
}

bool SlurmExecutor::recover_interrupted() {
  if (recovered_) return true;
  std::string error;
  const auto queue = slurm_.squeue(error);
  if (!queue) {
    std::fprintf(stderr, "liqsphd: cannot find the Slurm jobs of running jobs yet (%s); no job is claimed until then\n",
                 error.c_str());
    return false;
  }
  try {
    recovered_ = adopt_all(*queue);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "liqsphd: cannot recover running jobs yet (%s)\n", e.what());
  }
  return recovered_;
}

bool SlurmExecutor::adopt_all(const std::map<std::string, slurm::JobState>& queue) {
  const auto by_comment = comment_index(queue);
  int adopted = 0, requeued = 0;
  for (const auto& job : store_.running_jobs()) {
    if (tracked_.count(job.id)) continue;
    std::string ref = job.exec_ref.starts_with("slurm:") ? job.exec_ref.substr(6) : "";
    if (ref.empty()) {
      if (auto it = by_comment.find(slurm::job_comment(job.id, job.attempt)); it != by_comment.end()) ref = it->second;
    }
    if (ref.empty()) {
      // Claimed, but Slurm never got it (the daemon died before sbatch), or it ran under
      // another executor: it goes back to the queue, to be submitted afresh.
      store_.requeue(job.id, "daemon restarted; not found in Slurm: re-queued");
      ++requeued;
      continue;
    }
    track(job, ref, job.exec_status.empty() ? "running" : job.exec_status, job.exec_message);
    std::error_code ec;
    if (std::filesystem::exists(job_dir(job.id) / kCancelMarker, ec)) {
      std::lock_guard lock(m_);
      asks_.emplace(job.id, Ask::Cancel);  // asked before the restart, not yet carried out
    }
    ++adopted;
  }
  if (adopted > 0) std::fprintf(stderr, "liqsphd: following %d Slurm job(s) submitted before the restart\n", adopted);
  if (requeued > 0) std::fprintf(stderr, "liqsphd: re-queued %d job(s) Slurm does not have\n", requeued);
  return true;
}

void SlurmExecutor::track(const ExecJob& job, const std::string& ref, const std::string& shown,
                          const std::string& message) {
  auto t = std::make_unique<Tracked>();
  t->job = job;
  t->ref = ref;
  t->shown = shown;
  t->message = message;
  t->tailer_path = job_dir(job.id) / slurm::event_log_name(job.attempt);
  t->tailer = std::make_unique<EventLogTailer>(t->tailer_path, job.log_offset);
  t->committed_offset = job.log_offset;
  hub_.begin_attempt(job.id, job.attempt);
  {
    std::lock_guard lock(m_);
    known_.insert(job.id);
  }
  tracked_[job.id] = std::move(t);
}

}  // namespace liqsphd
