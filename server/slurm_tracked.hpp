#pragma once
// SlurmExecutor's record of one job it follows (server/slurm_executor.cpp, slurm_follow.cpp).
#include <memory>
#include <string>

#include "server/event_log_tailer.hpp"
#include "server/slurm_executor.hpp"

namespace liqsphd {

struct SlurmExecutor::Tracked {
  ExecJob job;
  std::string ref;             // Slurm's id: "1234" or "1234_5"
  std::string shown, message;  // what the store shows a client now
  std::unique_ptr<EventLogTailer> tailer;
  std::filesystem::path tailer_path;
  std::uint64_t committed_offset = 0;  // what the store holds: a failed pass reads on from here
  double sim_time = -1;        // the last progress report's simulated time
  bool end_seen = false;       // a final "end" line was read
  std::string end_status, end_message, end_summary;
  bool scancel_sent = false;
  bool cancel_signalled = false;  // SIGUSR1 sent for a client's cancel (liqsph closes its results)
  double cancel_signalled_at = 0;
  bool log_seen = false;          // the run wrote to its log: it started on its node
  int unseen_polls = 0;        // polls in which neither squeue nor scontrol knew it
};

}  // namespace liqsphd
