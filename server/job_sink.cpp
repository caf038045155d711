#include "server/job_sink.hpp"

#include "api/status_json.hpp"

namespace liqsphd {

JobSink::JobSink(JobStore& store, EventHub& hub, std::string job_id, int attempt,
                 const std::filesystem::path& dir)
    : store_(store), hub_(hub), id_(std::move(job_id)), attempt_(attempt), writer_(dir) {}

std::int64_t JobSink::emit(const std::string& type, const std::string& data) {
  const auto seq = store_.append_event(id_, attempt_, type, data);
  hub_.publish(id_, {seq, type, data});
  return seq;
}

void JobSink::begin(const liqsph::RunHeader& header) {
  writer_.begin(header);
  header_ = header;
  const auto text = liqsph::api::dump(liqsph::api::header_json(header));
  store_.set_header(id_, text);
  emit("header", text);
}

void JobSink::resume(const liqsph::RunHeader& header, const liqsph::CheckpointReader& in) {
  writer_.resume(header, in);
  header_ = header;
  // Snapshot numbers go on from the checkpoint, as they do in the file.
  snapshots_ = writer_.snapshots_written();
  const auto text = liqsph::api::dump(liqsph::api::header_json(header));
  store_.set_header(id_, text);
  emit("header", text);
}

void JobSink::snapshot(const liqsph::SnapshotView& snap) {
  // The file first: a client that reacts to "snapshot" must find it there.
  writer_.snapshot(snap);
  auto j = liqsph::api::snapshot_json(snap, snapshots_);
  j["href"] = "/jobs/" + id_ + "/results/snapshots/" + std::to_string(snapshots_);
  ++snapshots_;
  emit("snapshot", liqsph::api::dump(j));
}

void JobSink::probe_samples(const std::vector<liqsph::ProbeSample>& samples) {
  writer_.probe_samples(samples);
  emit("probe", liqsph::api::dump(liqsph::api::probe_samples_json(header_, samples)));
}

void JobSink::finish(const liqsph::RunSummary& summary) { writer_.finish(summary); }

}  // namespace liqsphd
