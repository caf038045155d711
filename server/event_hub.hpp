#pragma once
// EventHub: fans a job's events out to its live stream clients. Every event is already in
// the SQLite event log when it is published, so a client that falls behind loses nothing:
// its bounded queue first sheds intermediate progress events (a newer one supersedes them)
// and, if it is still full, flags an overflow and the client re-reads the log. The producer
// (a solver thread) only ever takes a short mutex: it never waits on a socket.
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
};

class Subscription {
 public:
  explicit Subscription(std::size_t capacity) : capacity_(capacity) {}
  void push(LiveEvent e);  // producer side
  struct Batch {
    std::vector<LiveEvent> events;
    bool overflowed = false;  // events were lost here: replay from the log
  };
  Batch take();  // consumer side
  // Called (outside the lock) after each push; the consumer posts itself a wake-up.
  void set_notify(std::function<void()> fn);
  static std::uint64_t dropped_total() { return dropped_.load(); }

 private:
  std::mutex m_;
  std::deque<LiveEvent> q_;
  bool overflow_ = false;
  std::size_t capacity_;
  std::function<void()> notify_;
  static inline std::atomic<std::uint64_t> dropped_{0};
};

class EventHub {
 public:
  std::shared_ptr<Subscription> subscribe(const std::string& job, std::size_t capacity);
  void unsubscribe(const std::string& job, const std::shared_ptr<Subscription>& s);
  void publish(const std::string& job, const LiveEvent& e);
  std::size_t subscribers() const;

 private:
  mutable std::mutex m_;
  std::map<std::string, std::vector<std::shared_ptr<Subscription>>> subs_;
};

}  // namespace liqsphd
