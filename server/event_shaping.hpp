#pragma once
// The daemon's form of a run's live events, whichever executor ran it: JobSink shapes the
// events of a run in this daemon, the Slurm executor those it tails from a run's NDJSON log
// (clients/cli/event_log.hpp writes the run's own form). What the daemon adds is what only it
// knows: links under /jobs/{id}, and its max-event-bytes, under which every event's data stays.
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace liqsphd {

// The header, whole unless its probe list (up to max-probes entries) takes it past max_bytes:
// then the list is left out and the event says where it is. `text` is header_json's dump.
std::string header_event_data(const std::string& job_id, const std::string& text, std::size_t max_bytes);

// A snapshot notice with the link to the snapshot's values. `snapshot` is snapshot_json's
// (its "index" names the snapshot).
std::string snapshot_event_data(const std::string& job_id, nlohmann::json snapshot);

// A sample too large for an event, as a reference to the result file, where its values are
// (GET /jobs/{id}/results/probes/{name} reads them from there).
std::string probe_reference(const std::string& job_id, const std::string& probe, double time);

// Gathers probe samples, each as its JSON text, into "probe" events ({"samples":[...]}) of
// at most max_bytes of data each; `emit` gets each event's data.
class ProbeEventBatcher {
 public:
  // {"samples":[]}: an event's bytes beside its samples'.
  static constexpr std::size_t kEnvelope = sizeof("{\"samples\":[]}") - 1;

  ProbeEventBatcher(std::size_t max_bytes, std::function<void(std::string)> emit)
      : max_bytes_(max_bytes), emit_(std::move(emit)) {}
  // One sample's text; the caller has made a too-large one a reference (fits() says).
  void add(const std::string& item);
  void flush();
  bool fits(std::size_t item_bytes) const { return item_bytes + kEnvelope <= max_bytes_; }

 private:
  std::size_t max_bytes_;
  std::function<void(std::string)> emit_;
  std::string batch_;
};

// A logged probe event ({"samples":[{"probe","time","values"}...]}, probe_samples_json's form)
// in the daemon's form: batches under max_bytes, a sample too large for one as a reference.
std::vector<std::string> probe_events_from_log(const std::string& job_id, const nlohmann::json& samples,
                                               std::size_t max_bytes);

}  // namespace liqsphd
