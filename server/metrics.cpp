#include "server/metrics.hpp"

#include <sstream>

#include "server/event_hub.hpp"

namespace liqsphd {

void Metrics::observe_request(const std::string& route, int status, double seconds) {
  std::lock_guard lock(m_);
  ++requests_[{route, status}];
  auto& h = latency_[route];
  for (std::size_t i = 0; i < kBuckets.size(); ++i)
    if (seconds <= kBuckets[i]) ++h.counts[i];
  ++h.count;
  h.sum += seconds;
}

void Metrics::set_solver_rate(const std::string& job, double r) {
  std::lock_guard lock(m_);
  rates_[job] = r;
}

void Metrics::clear_solver_rate(const std::string& job) {
  std::lock_guard lock(m_);
  rates_.erase(job);
}

std::string Metrics::render() const {
  std::ostringstream o;
  std::lock_guard lock(m_);
  o << "# HELP liqsphd_http_requests_total HTTP requests answered, by route pattern and status.\n"
       "# TYPE liqsphd_http_requests_total counter\n";
  for (const auto& [k, n] : requests_)
    o << "liqsphd_http_requests_total{route=\"" << k.first << "\",code=\"" << k.second << "\"} " << n << "\n";
  o << "# HELP liqsphd_http_request_duration_seconds Time from a complete request to its answer.\n"
       "# TYPE liqsphd_http_request_duration_seconds histogram\n";
  for (const auto& [route, h] : latency_) {
    for (std::size_t i = 0; i < kBuckets.size(); ++i)
      o << "liqsphd_http_request_duration_seconds_bucket{route=\"" << route << "\",le=\"" << kBuckets[i] << "\"} "
        << h.counts[i] << "\n";
    o << "liqsphd_http_request_duration_seconds_bucket{route=\"" << route << "\",le=\"+Inf\"} " << h.count << "\n";
    o << "liqsphd_http_request_duration_seconds_sum{route=\"" << route << "\"} " << h.sum << "\n";
    o << "liqsphd_http_request_duration_seconds_count{route=\"" << route << "\"} " << h.count << "\n";
  }
  double total = 0;
  for (const auto& [_, r] : rates_) total += r;
  o << "# HELP liqsphd_particle_steps_per_second Solver throughput summed over running jobs.\n"
       "# TYPE liqsphd_particle_steps_per_second gauge\n"
       "liqsphd_particle_steps_per_second " << total << "\n";
  o << "# HELP liqsphd_open_streams Open SSE/NDJSON event streams.\n# TYPE liqsphd_open_streams gauge\n"
       "liqsphd_open_streams " << open_streams.load() << "\n";
  o << "# HELP liqsphd_open_connections Open HTTP connections.\n# TYPE liqsphd_open_connections gauge\n"
       "liqsphd_open_connections " << open_connections.load() << "\n";
  o << "# HELP liqsphd_reply_bytes_in_flight Bytes of reply bodies queued for slow readers.\n"
       "# TYPE liqsphd_reply_bytes_in_flight gauge\nliqsphd_reply_bytes_in_flight "
    << reply_bytes_in_flight.load() << "\n";
  o << "# HELP liqsphd_replies_refused_busy_total Replies refused (503) because reply bodies in flight were at "
       "max-reply-bytes-in-flight.\n# TYPE liqsphd_replies_refused_busy_total counter\nliqsphd_replies_refused_busy_total "
    << replies_refused_busy.load() << "\n";
  o << "# HELP liqsphd_stream_events_dropped_total Events shed from slow stream clients' queues.\n"
       "# TYPE liqsphd_stream_events_dropped_total counter\n"
       "liqsphd_stream_events_dropped_total " << Subscription::dropped_total() << "\n";
  return o.str();
}

}  // namespace liqsphd
