#pragma once
// Runs a command (no shell: the arguments go to execvp as they are, so nothing in them is
// interpreted) and collects its output, for the Slurm executor's sbatch, squeue, scontrol
// and scancel. A command that outlives `timeout_s` is killed (SIGKILL) and reported so: a
// controller that does not answer must not hold the executor's thread for ever.
#include <string>
#include <vector>

namespace liqsphd {

struct CommandResult {
  int exit_code = -1;  // -1: it could not be started, was killed, or timed out
  bool timed_out = false;
  int signal = 0;  // the signal that ended it, if one did
  std::string out, err;
  bool ok() const { return exit_code == 0; }
  // "sbatch: error: ..." or "exit 1" or "timed out after 30 s": for messages
  std::string why(const std::string& command) const;
};

CommandResult run_command(const std::vector<std::string>& argv, double timeout_s);

}  // namespace liqsphd
