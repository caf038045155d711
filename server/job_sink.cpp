#include "server/job_sink.hpp"

#include "api/status_json.hpp"
#include "server/event_shaping.hpp"

namespace liqsphd {

JobSink::JobSink(JobStore& store, EventHub& hub, std::string job_id, int attempt,
                 const std::filesystem::path& dir)
    // The sidecar names results.h5 by file name: clients download both files (the job
    // folder's absolute path means nothing to them); liqsph fetch repoints their copy.
    : store_(store), hub_(hub), id_(std::move(job_id)), attempt_(attempt),
      writer_(dir, "results", liqsph::io::XdmfReference::Relative),
      max_event_bytes_(hub.max_event_bytes()) {
  // The worker publishes progress and end events without an attempt: the hub fills it in.
  hub_.begin_attempt(id_, attempt_);
}

std::int64_t JobSink::emit(const std::string& type, const std::string& data) {
  const auto seq = store_.append_event(id_, attempt_, type, data);
  hub_.publish(id_, {seq, type, data, attempt_});
  return seq;
}

void JobSink::begin(const liqsph::RunHeader& header) {
  writer_.begin(header);
  header_ = header;
  const auto text = liqsph::api::dump(liqsph::api::header_json(header));
  store_.set_header(id_, text);
  emit("header", header_event_data(id_, text, max_event_bytes_));
}

void JobSink::resume(const liqsph::RunHeader& header, const liqsph::CheckpointReader& in) {
  writer_.resume(header, in);
  header_ = header;
  // Snapshot numbers go on from the checkpoint, as they do in the file.
  snapshots_ = writer_.snapshots_written();
  const auto text = liqsph::api::dump(liqsph::api::header_json(header));
  store_.set_header(id_, text);
  emit("header", header_event_data(id_, text, max_event_bytes_));
}

void JobSink::snapshot(const liqsph::SnapshotView& snap) {
  // The file first: a client that reacts to "snapshot" must find it there.
  writer_.snapshot(snap);
  emit("snapshot", snapshot_event_data(id_, liqsph::api::snapshot_json(snap, snapshots_++)));
}

void JobSink::probe_samples(const std::vector<liqsph::ProbeSample>& samples) {
  // The file first: the values a reference stands for go there (the writer buffers probe
  // rows and flushes them at snapshots, checkpoints and the end; until then a running job's
  // GET .../probes/{name} gives null for such a sample, a finished one's gives them all).
  writer_.probe_samples(samples);
  ProbeEventBatcher batcher(max_event_bytes_, [this](std::string data) { emit("probe", data); });
  for (const auto& s : samples) {
    if (s.probe >= header_.probes.size()) continue;
    const auto& name = header_.probes[s.probe].name;
    std::string text;
    // Every number takes at least two characters: a sample sure to be too large is not
    // even turned into JSON (a million-point line would take some 100 MB to).
    if (!batcher.fits(2 * s.values.size())) {
      text = probe_reference(id_, name, s.time);
    } else {
      const auto one = liqsph::api::probe_samples_json(header_, {s});
      const auto& items = one["samples"];
      if (items.empty()) continue;
      text = liqsph::api::dump(items[0]);
      if (!batcher.fits(text.size())) text = probe_reference(id_, name, s.time);
    }
    batcher.add(text);
  }
  batcher.flush();
}

void JobSink::finish(const liqsph::RunSummary& summary) { writer_.finish(summary); }

}  // namespace liqsphd
