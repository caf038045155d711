#include "clients/cli/event_log.hpp"

#include <stdexcept>

#include "api/status_json.hpp"
#include "core/sim/checkpoint.hpp"

namespace liqsph::cli {

namespace {
constexpr const char* kSnapshotsKey = "sink.event_log.snapshots";
}

EventLogSink::EventLogSink(ResultSink& inner, const std::filesystem::path& file, double flush_period_s)
    : inner_(inner), path_(file), period_s_(flush_period_s), last_flush_(std::chrono::steady_clock::now()) {
  if (file.has_parent_path()) {
    std::error_code ec;
    std::filesystem::create_directories(file.parent_path(), ec);
  }
  out_.open(file, std::ios::out | std::ios::app);
  if (!out_) throw std::runtime_error("cannot open the event log " + file.string() + " for appending");
}

EventLogSink::~EventLogSink() {
  try {
    flush();
  } catch (...) {
  }
}

void EventLogSink::append(const char* type, const nlohmann::json& data, bool flush_now) {
  const double at =
      std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  nlohmann::json line{{"seq", ++seq_}, {"type", type}, {"at", at}, {"data", data}};
  pending_ += api::dump(line);
  pending_ += '\n';
  const auto now = std::chrono::steady_clock::now();
  if (flush_now || std::chrono::duration<double>(now - last_flush_).count() >= period_s_) flush();
}

void EventLogSink::flush() {
  last_flush_ = std::chrono::steady_clock::now();
  if (pending_.empty()) return;
  out_.write(pending_.data(), static_cast<std::streamsize>(pending_.size()));
  out_.flush();
  pending_.clear();
  if (!out_) throw std::runtime_error("cannot write the event log " + path_.string());
}

void EventLogSink::begin(const RunHeader& header) {
  inner_.begin(header);
  header_ = header;
  append("header", api::header_json(header), true);
}

void EventLogSink::resume(const RunHeader& header, const CheckpointReader& in) {
  inner_.resume(header, in);
  header_ = header;
  // Snapshot numbers go on from the checkpoint, as they do in the result file.
  if (in.has(kSnapshotsKey)) snapshots_ = static_cast<std::size_t>(in.get_i64(kSnapshotsKey));
  append("header", api::header_json(header), true);
}

void EventLogSink::snapshot(const SnapshotView& snap) {
  inner_.snapshot(snap);
  append("snapshot", api::snapshot_json(snap, snapshots_++), false);
}

void EventLogSink::probe_samples(const std::vector<ProbeSample>& samples) {
  inner_.probe_samples(samples);
  if (!samples.empty()) append("probe", api::probe_samples_json(header_, samples), false);
}

void EventLogSink::finish(const RunSummary& summary) { inner_.finish(summary); }

// A checkpoint makes the result file durable; the log up to it is flushed with it, so a run
// resumed from the checkpoint appends after every event the checkpoint covers.
void EventLogSink::checkpoint(CheckpointWriter& out) {
  inner_.checkpoint(out);
  out.put(kSnapshotsKey, static_cast<std::int64_t>(snapshots_));
  flush();
}

void EventLogSink::progress(const Progress& p) { append("progress", api::progress_json(p), false); }

void EventLogSink::end(const std::string& status, const std::string& message, const RunSummary* summary) {
  nlohmann::json data{{"status", status}, {"message", message}};
  if (summary) data["summary"] = api::summary_json(*summary);
  append("end", data, true);
}

const char* end_status(RunOutcome outcome) {
  switch (outcome) {
    case RunOutcome::Completed: return "successful";
    case RunOutcome::Unstable: return "failed";
    case RunOutcome::Cancelled: return "failed";  // as the daemon records a cancelled run
    case RunOutcome::Suspended: return "suspended";  // not an end: the run goes on with --resume
  }
  return "failed";
}

}  // namespace liqsph::cli
