#pragma once
// A run's own event log (issue 14 §1): `liqsph run --events FILE` appends one JSON object a
// line (NDJSON) for each thing a client of liqsphd would follow live, so that a run started
// elsewhere (a Slurm job on a compute node) can be followed by tailing its folder on a
// shared file system:
//   {"seq": 1, "type": "header", "at": UNIX_S, "data": {...}}
// with the types and data of the daemon's events (api/status_json.hpp): "header",
// "progress", "probe" ({samples: [...]}), "snapshot" and, last, "end"
// ({status: successful | failed | suspended, message, summary}, as the daemon's "end",
// with "suspended" for a run stopped at a checkpoint that --resume goes on from). seq counts
// from 1 within each run that appends to the file.
//
// Lines are written whole, and the file is flushed by wall time (every `flush_period_s`,
// and at once for the header and the end), not per event: a fast run samples its probes
// thousands of times a second, and a shared file system charges for each write. A reader
// may find the last line incomplete while the run writes: it reads complete lines only and
// comes back for the rest.
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "core/results.hpp"
#include "core/sim/run.hpp"

namespace liqsph::cli {

// Forwards every output to `inner` (the result file) first, then logs it: an event never
// announces what the file does not yet hold.
class EventLogSink : public ResultSink {
 public:
  // Throws std::runtime_error when the file cannot be opened for appending.
  EventLogSink(ResultSink& inner, const std::filesystem::path& file, double flush_period_s = 1.0);
  ~EventLogSink() override;

  void begin(const RunHeader& header) override;
  void resume(const RunHeader& header, const CheckpointReader& in) override;
  void snapshot(const SnapshotView& snap) override;
  void probe_samples(const std::vector<ProbeSample>& samples) override;
  void finish(const RunSummary& summary) override;
  void checkpoint(CheckpointWriter& out) override;

  void progress(const Progress& p);
  // The last event, flushed: how the run ended (`summary` null where it ended by an error).
  void end(const std::string& status, const std::string& message, const RunSummary* summary);

  std::int64_t events() const { return seq_; }

 private:
  void append(const char* type, const nlohmann::json& data, bool flush_now);
  void flush();

  ResultSink& inner_;
  std::ofstream out_;
  std::filesystem::path path_;
  double period_s_;
  std::chrono::steady_clock::time_point last_flush_;
  std::string pending_;
  std::int64_t seq_ = 0;
  std::size_t snapshots_ = 0;
  RunHeader header_;
};

// The status an outcome ends a run with, as the daemon spells it.
const char* end_status(RunOutcome outcome);

}  // namespace liqsph::cli
