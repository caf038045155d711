// SlurmExecutor, handing claimed jobs to Slurm: each job's folder gets its files, and one
// sbatch submits a single job, or the members of one study claimed together as an array.
#include <algorithm>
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
  for (auto& job : store_.running_jobs()) {
    if (std::find(claimed.begin(), claimed.end(), job.id) == claimed.end()) continue;
    if (ask_for(job.id) != Ask::None) {
      // cancelled (or dismissed) between its claim and here: Slurm never sees it
      if (store_.finish(job.id, "failed", "cancelled by the client before it started", "")) {
        const std::string data = R"({"status":"failed","message":"cancelled by the client before it started"})";
        hub_.publish(job.id, {store_.append_event(job.id, job.attempt, "end", data), "end", data, job.attempt});
      }
      std::lock_guard lock(m_);
      known_.erase(job.id);
      asks_.erase(job.id);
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
  for (auto& g : groups) submit(std::move(g));
}

void SlurmExecutor::submit(std::vector<ExecJob> jobs) {
  auto forget = [this](const std::string& id) {
    std::lock_guard lock(m_);
    known_.erase(id);
  };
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
    // The manifest names each task's job, so that a daemon that died before recording the
    // array's id finds its members again by the array's comment (adopt_all).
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
  if (!id) {
    if (transient(error)) {
      std::fprintf(stderr, "liqsphd: %s; re-queued %zu job(s), next submission in %g s\n", error.c_str(),
                   ready.size(), kSubmitBackoffS);
      submit_backoff_until_ = JobStore::now() + kSubmitBackoffS;
      for (const auto& job : ready) {
        store_.requeue(job.id, "Slurm did not take it (" + error + "); re-queued");
        forget(job.id);
      }
    } else {
      std::fprintf(stderr, "liqsphd: Slurm refused %zu job(s): %s\n", ready.size(), error.c_str());
      for (const auto& job : ready) fail(job, "Slurm refused the job: " + error);
    }
    return;
  }
  std::vector<JobStore::ExecUpdate> updates;
  for (std::size_t k = 0; k < ready.size(); ++k) {
    const std::string ref = array.empty() ? *id : *id + "_" + std::to_string(k);
    updates.push_back({ready[k].id, "slurm:" + ref, "accepted", "PENDING (submitted)"});
  }
  store_.set_exec(updates);
  for (std::size_t k = 0; k < ready.size(); ++k) {
    ready[k].exec_ref = updates[k].ref;
    track(ready[k], updates[k].ref.substr(6), "accepted", "PENDING (submitted)");
  }
}

}  // namespace liqsphd
