#pragma once
// Counters for GET /metrics (Prometheus text format 0.0.4): requests and their latency by
// route, stream clients, and the solvers' throughput. Queue depth and jobs by status are
// read from the store when scraped, so they are never stale.
#include <array>
#include <atomic>
#include <map>
#include <mutex>
#include <string>

namespace liqsphd {

class Metrics {
 public:
  static constexpr std::array<double, 12> kBuckets{0.0005, 0.001, 0.0025, 0.005, 0.01, 0.025,
                                                   0.05,   0.1,   0.25,   0.5,   1.0,  2.5};
  // `route` is the route's pattern ("/jobs/{id}"), never the raw path: bounded label values.
  void observe_request(const std::string& route, int status, double seconds);
  void set_solver_rate(const std::string& job, double particle_steps_per_second);
  void clear_solver_rate(const std::string& job);

  std::atomic<long> open_streams{0};
  std::atomic<long> open_connections{0};
  // Bytes of string reply bodies queued for writing and not yet written, all connections
  // together (bounded by max-reply-bytes-in-flight), and the replies refused for it (503).
  std::atomic<std::size_t> reply_bytes_in_flight{0};
  std::atomic<long> replies_refused_busy{0};

  // The text of every metric this object holds (the store's gauges are added by the caller).
  std::string render() const;

 private:
  struct Histogram {
    std::array<long, kBuckets.size()> counts{};
    long count = 0;
    double sum = 0;
  };
  mutable std::mutex m_;
  std::map<std::pair<std::string, int>, long> requests_;
  std::map<std::string, Histogram> latency_;
  std::map<std::string, double> rates_;
};

}  // namespace liqsphd
