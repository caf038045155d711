#include "server/slurm_submission.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

namespace liqsphd::slurm {

using nlohmann::json;

Resources resources_for(const std::string& estimate_json, const SlurmConfig& config) {
  Resources r;
  r.cpus = config.cpus_per_run;
  double time_s = config.default_time_s;
  double memory_mb = static_cast<double>(config.min_memory_mb);
  const auto e = json::parse(estimate_json.empty() ? "null" : estimate_json, nullptr, false);
  if (e.is_object()) {
    if (const auto w = e.value("wall_seconds", json::object()); w.is_object() && w.contains("high") && w["high"].is_number()) {
      // Estimated at the estimate's threads; fewer cpus here take longer (linear: an upper
      // bound, as a run never scales better than that).
      const double threads = std::max(1.0, w.value("threads", 1.0));
      const double high = w["high"].get<double>() * std::max(1.0, threads / r.cpus);
      time_s = std::max(config.min_time_s, high * config.time_factor + config.time_margin_s);
    }
    double state_bytes = 0;
    if (const auto m = e.value("memory", json::object()); m.is_object() && m.contains("state_bytes") && m["state_bytes"].is_number())
      state_bytes = m["state_bytes"].get<double>();
    else if (e.contains("fluid_particles") && e["fluid_particles"].is_number())
      // the rough cost of a scene too large to build at submission counts particles only:
      // 1 KiB each is above the ~350 B a particle the built estimate finds in 2D
      state_bytes = e["fluid_particles"].get<double>() * 1024.0;
    if (state_bytes > 0) memory_mb = std::max(memory_mb, state_bytes * config.memory_factor / 1048576.0 + 256.0);
  }
  if (config.max_time_s > 0) time_s = std::min(time_s, config.max_time_s);
  r.time_s = static_cast<long>(std::ceil(time_s));
  r.memory_mb = static_cast<long>(std::ceil(memory_mb));
  return r;
}

std::string slurm_time(long seconds) {
  seconds = std::max(1L, seconds);
  const long d = seconds / 86400, h = seconds / 3600 % 24, m = seconds / 60 % 60, s = seconds % 60;
  char buf[48];
  if (d > 0) std::snprintf(buf, sizeof buf, "%ld-%02ld:%02ld:%02ld", d, h, m, s);
  else std::snprintf(buf, sizeof buf, "%02ld:%02ld:%02ld", h, m, s);
  return buf;
}

std::string event_log_name(int attempt) { return "events-" + std::to_string(attempt) + ".ndjson"; }

std::string job_name(const std::string& id) { return "liqsph-" + id.substr(0, 8); }

std::string job_comment(const std::string& id, int attempt) {
  return "liqsph job " + id + " attempt " + std::to_string(attempt);
}

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string job_script(const SubmitJob& job, const Config& config, const std::string& liqsph_bin) {
  const bool resume = config.recovery == "resume";
  std::string s = "#!/bin/sh\n";
  s += "# liqsph job " + job.id + ", attempt " + std::to_string(job.attempt) +
       ": written by liqsphd for sbatch (issue 14). The daemon follows " + event_log_name(job.attempt) + ".\n";
  s += "cd " + shell_quote(job.dir.string()) + " || exit 1\n";
  // the run's own output in its folder (Slurm's notices go to the --output file)
  s += "exec >> run.log 2>&1\n";
  if (resume) {
    // recovery = resume: an attempt after an interruption goes on from the checkpoint
    s += "set --\n[ -f checkpoint.ckpt ] && set -- --resume\n";
  }
  s += "exec " + shell_quote(liqsph_bin) + " run case.json --out . --quiet --threads " +
       std::to_string(config.slurm.cpus_per_run) + " --events " + event_log_name(job.attempt);
  if (resume) {
    char every[32];
    std::snprintf(every, sizeof every, "%g", config.checkpoint_every_s);
    s += std::string(" --checkpoint checkpoint.ckpt --checkpoint-every ") + every + " \"$@\"";
  }
  return s + "\n";
}

void write_job_files(const SubmitJob& job, const Config& config, const std::string& liqsph_bin) {
  std::error_code ec;
  std::filesystem::create_directories(job.dir, ec);
  if (ec) throw std::runtime_error("cannot make the job folder " + job.dir.string() + ": " + ec.message());
  auto doc = json::parse(job.case_json);
  auto& numerics = doc["numerics"];
  const long steps = numerics.is_object() && numerics.contains("max_steps") && numerics["max_steps"].is_number_integer()
                         ? numerics["max_steps"].get<long>()
                         : config.limits.max_steps;
  numerics["max_steps"] = std::min(steps, config.limits.max_steps);
  auto write = [&](const char* name, const std::string& text) {
    std::ofstream out(job.dir / name, std::ios::trunc);
    out << text;
    out.close();
    if (!out) throw std::runtime_error("cannot write " + (job.dir / name).string());
  };
  write("case.json", doc.dump());
  write("job.sh", job_script(job, config, liqsph_bin));
  // a new attempt's log starts empty (an earlier one of the same number was never followed)
  std::filesystem::remove(job.dir / event_log_name(job.attempt), ec);
}

std::string array_script(const std::vector<std::filesystem::path>& member_scripts) {
  std::string s = "#!/bin/sh\n# a liqsph study's members as one Slurm array: task k runs member k's job.sh\n";
  s += "case \"$SLURM_ARRAY_TASK_ID\" in\n";
  for (std::size_t k = 0; k < member_scripts.size(); ++k)
    s += "  " + std::to_string(k) + ") exec /bin/sh " + shell_quote(member_scripts[k].string()) + " ;;\n";
  s += "esac\necho \"no member for array task $SLURM_ARRAY_TASK_ID\" >&2\nexit 1\n";
  return s;
}

std::vector<std::string> sbatch_args(const SlurmConfig& config, const Resources& r, const std::string& name,
                                     const std::string& comment, const std::string& output,
                                     const std::string& array) {
  std::vector<std::string> a{"--job-name=" + name,
                             "--comment=" + comment,
                             "--nodes=1",
                             "--ntasks=1",
                             "--cpus-per-task=" + std::to_string(r.cpus),
                             "--mem=" + std::to_string(r.memory_mb) + "M",
                             "--time=" + slurm_time(r.time_s),
                             // the daemon decides what an interrupted run becomes (recovery)
                             "--no-requeue",
                             "--output=" + output};
  if (!array.empty()) a.push_back("--array=" + array);
  if (!config.partition.empty()) a.push_back("--partition=" + config.partition);
  if (!config.account.empty()) a.push_back("--account=" + config.account);
  return a;
}

}  // namespace liqsphd::slurm
