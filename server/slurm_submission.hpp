#pragma once
// What the Slurm executor hands to sbatch (issue 14 §1): each job's folder gets its case and
// a job script for the attempt; the resources come from the cost estimate made at
// submission. Pure functions of the job and the config, apart from the files written, so
// that tests check the arguments without a cluster.
#include <filesystem>
#include <string>
#include <vector>

#include "server/config.hpp"

namespace liqsphd::slurm {

struct SubmitJob {
  std::string id;
  int attempt = 0;
  std::string case_json, estimate_json;
  std::filesystem::path dir;  // the job's folder on the shared file system
};

struct Resources {
  int cpus = 1;
  long memory_mb = 512;
  long time_s = 3600;
};
// --time from the estimate's high wall time (scaled from the estimate's threads to the run's
// cpus), x time-factor + time-margin, at least min-time; --mem from its state bytes x memory-factor
// + 256 MiB, at least min-memory-mb.
Resources resources_for(const std::string& estimate_json, const SlurmConfig& config);
// Slurm's [D-]HH:MM:SS.
std::string slurm_time(long seconds);

// The run's event log for one attempt, in its folder: each attempt writes its own, so that
// the daemon's offset into it means one thing.
std::string event_log_name(int attempt);
// The job's name in squeue, sacct and scancel --name (the first 8 hex digits of its id), and
// the comment that names it whole (the daemon finds a job it submitted but had not recorded
// by it, after a crash between the two).
std::string job_name(const std::string& id);
std::string job_comment(const std::string& id, int attempt);

// Writes case.json (the case with max-steps applied) and job.sh (exec liqsph run) in the
// job's folder. Throws std::runtime_error when the folder cannot be written.
void write_job_files(const SubmitJob& job, const Config& config, const std::string& liqsph_bin);
std::string job_script(const SubmitJob& job, const Config& config, const std::string& liqsph_bin);
// One array's script: task k runs the k-th member's job.sh.
std::string array_script(const std::vector<std::filesystem::path>& member_scripts);

// sbatch's arguments before the script's path. `array` "" = one job; else "0-3".
std::vector<std::string> sbatch_args(const SlurmConfig& config, const Resources& r, const std::string& name,
                                     const std::string& comment, const std::string& output,
                                     const std::string& array);

std::string shell_quote(const std::string& s);

}  // namespace liqsphd::slurm
