#pragma once
// Slurm's command-line tools as the Slurm executor uses them (issue 14): sbatch to submit,
// one squeue for every liqsph job per poll, scontrol for one job's end, scancel. The parsers
// are apart from the commands, so that tests hold them to Slurm's real output without a
// cluster. Slurm 22.05's formats (Debian 12); every field read is one Slurm documents.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "server/subprocess.hpp"

namespace liqsphd::slurm {

// One job (or array task) as Slurm reports it.
struct JobState {
  std::string id;      // "1234", or "1234_5" for an array task
  std::string state;   // PENDING, RUNNING, COMPLETED, TIMEOUT, ... (squeue %T, scontrol JobState)
  std::string reason;  // "Resources", "None", "NonZeroExitCode", ...
  std::string node;    // where it runs or ran ("" while pending)
  std::string name, comment;
  int exit_code = 0, signal = 0;  // scontrol's ExitCode=code:signal
};

// squeue -h -r -t all -o '%i|%T|%r|%N|%j|%k' (kSqueueFormat): one job or task per line.
extern const char* const kSqueueFormat;
std::map<std::string, JobState> parse_squeue(const std::string& out);
// scontrol -o show job ID: one line of Key=Value pairs per job (an array job's tasks are
// several lines; the one whose JobId or ArrayJobId_ArrayTaskId matches `id` is taken).
std::optional<JobState> parse_scontrol(const std::string& out, const std::string& id);
// sbatch --parsable: "1234" or "1234;cluster".
std::string parse_sbatch_id(const std::string& out);

// Still to run, or running: the job is Slurm's. Past these it has ended.
bool is_queued(const std::string& state);  // PENDING, REQUEUED, ... : shown as accepted
bool is_active(const std::string& state);  // RUNNING, COMPLETING, CONFIGURING, SUSPENDED, ...
// "PENDING (Resources)", "RUNNING on liqsph-n1", "TIMEOUT", "FAILED (exit 0, signal 9)".
std::string describe(const JobState& s);

class Commands {
 public:
  // bin_dir "" = find them on PATH; timeout: how long one command may take.
  Commands(std::string bin_dir, double timeout_s) : bin_dir_(std::move(bin_dir)), timeout_s_(timeout_s) {}

  // The job id, or the reason it was refused in `error`.
  std::optional<std::string> sbatch(const std::vector<std::string>& args, std::string& error) const;
  // This user's jobs, finished ones included while the controller keeps them (MinJobAge).
  // nullopt when squeue failed (the controller does not answer): `error` says why.
  std::optional<std::map<std::string, JobState>> squeue(std::string& error) const;
  std::optional<JobState> show_job(const std::string& id) const;
  // scancel [--batch] [--signal=SIG] ID; false with `error` when refused. `batch_only`: the
  // signal goes to the job's batch process alone (liqsph, which the job script execs).
  bool scancel(const std::string& id, const std::string& signal, std::string& error, bool batch_only = false) const;

 private:
  std::string tool(const char* name) const { return bin_dir_.empty() ? name : bin_dir_ + "/" + name; }
  std::string bin_dir_;
  double timeout_s_;
};

}  // namespace liqsphd::slurm
