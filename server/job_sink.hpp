#pragma once
// JobSink: the ResultSink a worker hands to run_case. It forwards everything to the HDF5
// writer (the result file) and records what a client may follow live — the header, probe
// samples and snapshot-ready notices — as events in the store, then publishes them.
// No event's data exceeds the hub's max-event-bytes (server/event_shaping.hpp: a probe
// batch is split over several events, a sample too large for one becomes a reference).
#include <string>

#include "core/io/hdf5_writer.hpp"
#include "core/results.hpp"
#include "server/event_hub.hpp"
#include "server/job_store.hpp"

namespace liqsphd {

class JobSink : public liqsph::ResultSink {
 public:
  JobSink(JobStore& store, EventHub& hub, std::string job_id, int attempt, const std::filesystem::path& dir);

  void begin(const liqsph::RunHeader& header) override;
  void snapshot(const liqsph::SnapshotView& snap) override;
  void probe_samples(const std::vector<liqsph::ProbeSample>& samples) override;
  void finish(const liqsph::RunSummary& summary) override;
  void checkpoint(liqsph::CheckpointWriter& out) override { writer_.checkpoint(out); }
  void resume(const liqsph::RunHeader& header, const liqsph::CheckpointReader& in) override;

  // Log + publish one event; returns its seq.
  std::int64_t emit(const std::string& type, const std::string& data);

 private:
  JobStore& store_;
  EventHub& hub_;
  std::string id_;
  int attempt_;
  liqsph::io::Hdf5ResultWriter writer_;
  liqsph::RunHeader header_;
  std::size_t max_event_bytes_;
  std::size_t snapshots_ = 0;
};

}  // namespace liqsphd
