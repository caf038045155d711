#pragma once
// Follows a run's NDJSON event log (clients/cli/event_log.hpp) as the run appends to it, for
// an executor whose runs write elsewhere (issue 14 §1: a Slurm job on a compute node, its
// folder on a shared file system): each poll returns the complete lines written since the
// last, and leaves a line still being written for the next. offset() is where the next poll
// reads: an executor stores it with the job, so a daemon restarted after kill -9 goes on
// from there without publishing an event twice.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace liqsphd {

class EventLogTailer {
 public:
  struct Line {
    std::int64_t seq = 0;  // the run's own count, from 1
    std::string type;      // header, progress, probe, snapshot, end
    std::string data;      // the event's JSON text, as the daemon stores it
    double at = 0;         // unix seconds when the run wrote it
  };

  explicit EventLogTailer(std::filesystem::path file, std::uint64_t offset = 0);

  // The complete lines past offset(), reading at most max_bytes (a whole line beyond that
  // waits for the next poll, unless it alone is longer: then it is read whole). A missing
  // file is no line yet. A line that is not an event object is skipped and counted.
  std::vector<Line> poll(std::size_t max_bytes = std::size_t{1} << 20);

  std::uint64_t offset() const { return offset_; }
  std::size_t malformed() const { return malformed_; }
  // The file is now shorter than what was read: it was replaced or truncated, and what it
  // held before cannot be told from what it holds now. The tailer reads nothing more.
  bool shrank() const { return shrank_; }
  // The last "end" line read is a final one: nothing follows it. An end with status
  // "suspended" is not (a run resumed from its checkpoint appends after it).
  bool ended() const { return ended_; }

 private:
  std::filesystem::path file_;
  std::uint64_t offset_;
  std::size_t malformed_ = 0;
  bool shrank_ = false, ended_ = false;
};

}  // namespace liqsphd
