#pragma once
// EventHub: fans a job's events out to its live stream clients. Every event is already in
// the SQLite event log when it is published, so a client that falls behind loses nothing:
// its queue is bounded in events and in bytes, and once it overflows the subscription goes
// quiet (no copies, no wake-ups) until its stream has caught up from the log. The producer
// (a solver thread) only ever takes a short mutex: it never waits on a socket, and one
// event's data is shared by every subscriber, never copied per client.
#include <atomic>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace liqsphd {

struct LiveEvent {
  std::int64_t seq = 0;
  std::string type, data;  // data: JSON text
  // The run attempt that emitted it (as in the event log); -1: the publisher did not say,
  // and the hub fills in the job's current attempt (see EventHub::begin_attempt).
  int attempt = -1;
};

using SharedEvent = std::shared_ptr<const LiveEvent>;

class Subscription {
 public:
  Subscription(std::size_t max_events, std::size_t max_bytes) : max_events_(max_events), max_bytes_(max_bytes) {}
  void push(const SharedEvent& e);  // producer side
  struct Batch {
    std::vector<SharedEvent> events;
    bool missed = false;  // events were dropped here: read them back from the log
  };
  Batch take();  // consumer side
  // Stop queueing (the consumer reads the log instead): pushes only mark a miss, without
  // a wake-up. resume() queues again from now on and forgets what was queued or missed.
  void pause();
  void resume();
  // Called (outside the lock) after a push that queued an event or first marked a miss.
  void set_notify(std::function<void()> fn);
  static std::uint64_t dropped_total() { return dropped_.load(); }

 private:
  std::mutex m_;
  std::deque<SharedEvent> q_;
  std::size_t bytes_ = 0;
  bool missed_ = false, paused_ = false;
  std::size_t max_events_, max_bytes_;
  std::function<void()> notify_;
  static inline std::atomic<std::uint64_t> dropped_{0};
};

class EventHub {
 public:
  explicit EventHub(std::size_t max_event_bytes = 64 << 10) : max_event_bytes_(max_event_bytes) {}
  // The largest event data a publisher may log and publish (max-event-bytes).
  std::size_t max_event_bytes() const { return max_event_bytes_; }
  std::shared_ptr<Subscription> subscribe(const std::string& job, std::size_t max_events, std::size_t max_bytes);
  void unsubscribe(const std::string& job, const std::shared_ptr<Subscription>& s);
  // A worker starts attempt `attempt` of `job`: events published without one carry it.
  void begin_attempt(const std::string& job, int attempt);
  void publish(const std::string& job, const LiveEvent& e);
  std::size_t subscribers() const;

 private:
  mutable std::mutex m_;
  std::map<std::string, std::vector<std::shared_ptr<Subscription>>> subs_;
  std::map<std::string, int> attempts_;  // jobs being run; forgotten at their "end"
  std::size_t max_event_bytes_;
};

}  // namespace liqsphd
