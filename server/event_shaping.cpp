#include "server/event_shaping.hpp"

#include "api/status_json.hpp"

namespace liqsphd {

using nlohmann::json;

std::string header_event_data(const std::string& job_id, const std::string& text, std::size_t max_bytes) {
  if (text.size() <= max_bytes) return text;
  auto j = json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return "{}";
  j["probe_count"] = j.contains("probes") ? j["probes"].size() : 0;
  j.erase("probes");
  j["probes_href"] = "/jobs/" + job_id + "/results/probes";
  return liqsph::api::dump(j);
}

std::string snapshot_event_data(const std::string& job_id, json snapshot) {
  const auto index = snapshot.value("index", std::size_t{0});
  snapshot["href"] = "/jobs/" + job_id + "/results/snapshots/" + std::to_string(index);
  return liqsph::api::dump(snapshot);
}

std::string probe_reference(const std::string& job_id, const std::string& probe, double time) {
  return liqsph::api::dump(json{{"probe", probe},
                                {"time", time},
                                {"in_results_file", true},
                                {"href", "/jobs/" + job_id + "/results/probes/" + probe}});
}

void ProbeEventBatcher::add(const std::string& item) {
  if (!batch_.empty() && batch_.size() + 1 + item.size() + kEnvelope > max_bytes_) flush();
  if (!batch_.empty()) batch_ += ',';
  batch_ += item;
}

void ProbeEventBatcher::flush() {
  if (batch_.empty()) return;
  emit_("{\"samples\":[" + batch_ + "]}");
  batch_.clear();
}

std::vector<std::string> probe_events_from_log(const std::string& job_id, const json& samples,
                                               std::size_t max_bytes) {
  std::vector<std::string> out;
  ProbeEventBatcher batcher(max_bytes, [&](std::string data) { out.push_back(std::move(data)); });
  if (!samples.is_object() || !samples.contains("samples") || !samples["samples"].is_array()) return out;
  for (const auto& item : samples["samples"]) {
    std::string text = liqsph::api::dump(item);
    if (!batcher.fits(text.size()))
      text = probe_reference(job_id, item.value("probe", ""), item.contains("time") && item["time"].is_number()
                                                                  ? item["time"].get<double>()
                                                                  : 0.0);
    batcher.add(text);
  }
  batcher.flush();
  return out;
}

}  // namespace liqsphd
