// SlurmExecutor, handing claimed jobs to Slurm: each job's folder gets its files, and one
// sbatch submits a single job, or the members of one study claimed together as an array.
#include <algorithm>
#include <set>
#include <cstdio>
#include <fstream>

#include <nlohmann/json.hpp>

#include "server/slurm_executor.hpp"
#include "server/slurm_submission.hpp"

namespace liqsphd {

namespace {

// Transient: the controller did not answer. Anything else sbatch says is about the request
// (a partition or account that does not exist, a limit the job passes), and says it to
// every job alike: those fail with Slurm's words rather than loop.
bool transient(const std::string& why) {
  for (const char* s : {"did not answer", "Socket timed out", "Unable to contact", "Zero Bytes were transmitted",
                        "try again", "Resource temporarily unavailable", "could not run"})
    if (why.find(s) != std::string::npos) return true;
  return false;
}

constexpr double kSubmitBackoffS = 30;

}  // namespace

void SlurmExecutor::dispatch() {
  if (JobStore::now() < submit_backoff_until_) return;
  if (!store_.file_problem().empty() || !disk_.refusal().empty()) return;  // as the local workers
  std::vector<std::string> claimed;
  // A claimed job not followed by the end of this call (a database error midway) goes back
  // to the queue: none is left claimed with nobody to submit it.
  auto give_back = [&] {
    for (const auto& id : claimed) {
      if (tracked_.count(id)) continue;
      try {
        store_.requeue(id, "the Slurm executor could not submit it; re-queued");
      } catch (const std::exception& e) {
        std::fprintf(stderr, "liqsphd: job %s: cannot re-queue (%s); the next start-up does\n", id.c_str(), e.what());
      }
      forget(id);
    }
  };
  try {
    for (auto free = config_.slurm.max_submitted - static_cast<int>(tracked_.size()); free > 0; --free) {
      // shown as accepted from its claim on: Slurm has yet to run it
      auto c = store_.claim("slurm", config_.lease_s, "accepted", "submitting to Slurm");
      if (!c) break;
      std::lock_guard lock(m_);
      known_.insert(c->id);
      claimed.push_back(c->id);
    }
    if (claimed.empty()) return;
    // Grouped by study, in claim order: a study's members claimed together go as one array.
    std::vector<std::vector<ExecJob>> groups;
    std::map<std::string, std::size_t> group_of_study;
    std::set<std::string> seen;
    for (auto& job : store_.running_jobs()) {
      if (std::find(claimed.begin(), claimed.end(), job.id) == claimed.end()) continue;
      seen.insert(job.id);
      if (ask_for(job.id) != Ask::None) {
        // cancelled (or dismissed) between its claim and here: Slurm never sees it
        if (store_.finish(job.id, "failed", "cancelled by the client before it started", "")) {
          const std::string data = R"({"status":"failed","message":"cancelled by the client before it started"})";
          hub_.publish(job.id, {store_.append_event(job.id, job.attempt, "end", data), "end", data, job.attempt});
        }
        forget(job.id);
        continue;
      }
      if (!job.study_id.empty()) {
        auto [it, fresh] = group_of_study.emplace(job.study_id, groups.size());
        if (fresh) groups.emplace_back();
        groups[it->second].push_back(std::move(job));
      } else {
        groups.push_back({std::move(job)});
      }
    }
    for (const auto& id : claimed)
      if (!seen.count(id)) forget(id);  // dismissed since its claim
    for (auto& g : groups) {
      try {
        submit(std::move(g));
      } catch (const std::exception& e) {
        std::fprintf(stderr, "liqsphd: slurm executor: a submission failed: %s\n", e.what());
      }
    }
  } catch (...) {
    give_back();
    throw;
  }
  give_back();
}

void SlurmExecutor::submit(std::vector<ExecJob> jobs) {
  auto fail = [&](const ExecJob& job, const std::string& message) {
    if (store_.finish(job.id, "failed", message, "")) {
      const auto data = nlohmann::json{{"status", "failed"}, {"message", message}}.dump();
      hub_.publish(job.id, {store_.append_event(job.id, job.attempt, "end", data), "end", data, job.attempt});
    }
    forget(job.id);
  };
  std::vector<ExecJob> ready;
  std::vector<std::filesystem::path> scripts;
  slurm::Resources r;
  for (auto& job : jobs) {
    const slurm::SubmitJob s{job.id, job.attempt, job.case_json, job.estimate_json, job_dir(job.id)};
    try {
      slurm::write_job_files(s, config_, liqsph_bin_);
    } catch (const std::exception& e) {
      fail(job, std::string("cannot prepare the Slurm job: ") + e.what());
      continue;
    }
    // an array asks for what its largest member needs
    const auto need = slurm::resources_for(job.estimate_json, config_.slurm);
    r.cpus = need.cpus;
    r.memory_mb = ready.empty() ? need.memory_mb : std::max(r.memory_mb, need.memory_mb);
    r.time_s = ready.empty() ? need.time_s : std::max(r.time_s, need.time_s);
    scripts.push_back(s.dir / "job.sh");
    ready.push_back(std::move(job));
  }
  if (ready.empty()) return;
  std::string name, comment, output, array;
  std::filesystem::path script;
  if (ready.size() == 1) {
    name = slurm::job_name(ready[0].id);
    comment = slurm::job_comment(ready[0].id, ready[0].attempt);
    output = (job_dir(ready[0].id) / "slurm-%j.out").string();
    script = scripts[0];
  } else {
    // The manifest names each task's job, so that a daemon that lost the array's id (sbatch
    // timed out, or the daemon died before recording it) finds its members by the array's
    // comment (comment_index).
    const std::string token = ready[0].id + "-" + std::to_string(ready[0].attempt);
    const auto arrays = jobs_root_.parent_path() / "arrays";
    std::error_code ec;
    std::filesystem::create_directories(arrays, ec);
    std::ofstream(arrays / (token + ".sh")) << slurm::array_script(scripts);
    {
      std::ofstream members(arrays / (token + ".members"));
      for (std::size_t k = 0; k < ready.size(); ++k) members << k << ' ' << ready[k].id << ' ' << ready[k].attempt << '\n';
    }
    name = slurm::job_name(ready[0].study_id);
    comment = "liqsph array " + token;
    output = (arrays / "slurm-%A_%a.out").string();
    array = "0-" + std::to_string(ready.size() - 1);
    script = arrays / (token + ".sh");
  }
  auto args = slurm::sbatch_args(config_.slurm, r, name, comment, output, array);
  args.push_back(script.string());
  std::string error;
  const auto id = slurm_.sbatch(args, error);
  if (!id && !transient(error)) {
    std::fprintf(stderr, "liqsphd: Slurm refused %zu job(s): %s\n", ready.size(), error.c_str());
    for (const auto& job : ready) fail(job, "Slurm refused the job: " + error);
    return;
  }
  if (!id) {
    // No answer is not no job: Slurm may have taken it. Each is followed without an id and
    // found by its comment, or re-queued after a few polls (follow).
    std::fprintf(stderr, "liqsphd: %s; looking for the job(s) in squeue, next submission in %g s\n", error.c_str(),
                 kSubmitBackoffS);
    submit_backoff_until_ = JobStore::now() + kSubmitBackoffS;
    for (auto& job : ready) track(job, "", "accepted", "submitting to Slurm");
    return;
  }
  // Followed first, recorded next: a record that fails is written again by the first change
  // follow() shows, and a restart finds the job by its comment meanwhile.
  std::vector<JobStore::ExecUpdate> updates;
  for (std::size_t k = 0; k < ready.size(); ++k) {
    const std::string ref = array.empty() ? *id : *id + "_" + std::to_string(k);
    updates.push_back({ready[k].id, "slurm:" + ref, "accepted", "PENDING (submitted)"});
    ready[k].exec_ref = updates[k].ref;
    track(ready[k], ref, "accepted", "PENDING (submitted)");
  }
  store_.set_exec(updates);
}

}  // namespace liqsphd
