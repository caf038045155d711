#include "server/event_hub.hpp"

#include <algorithm>

namespace liqsphd {

void Subscription::push(const SharedEvent& e) {
  std::function<void()> notify;
  {
    std::lock_guard lock(m_);
    if (paused_ || missed_) {
      // Already behind: the consumer reads this one from the log. Nothing to wake.
      ++dropped_;
      return;
    }
    q_.push_back(e);
    bytes_ += e->data.size();
    if (q_.size() > max_events_ || bytes_ > max_bytes_) {
      // Too far behind: drop the queue and go quiet; one wake-up tells the consumer.
      dropped_ += q_.size();
      q_.clear();
      bytes_ = 0;
      missed_ = true;
    }
    notify = notify_;
  }
  if (notify) notify();
}

Subscription::Batch Subscription::take() {
  std::lock_guard lock(m_);
  Batch b;
  b.events.assign(std::make_move_iterator(q_.begin()), std::make_move_iterator(q_.end()));
  q_.clear();
  bytes_ = 0;
  b.missed = missed_;
  return b;
}

void Subscription::pause() {
  std::lock_guard lock(m_);
  dropped_ += q_.size();
  q_.clear();
  bytes_ = 0;
  paused_ = true;
}

void Subscription::resume() {
  std::lock_guard lock(m_);
  q_.clear();
  bytes_ = 0;
  paused_ = missed_ = false;
}

void Subscription::set_notify(std::function<void()> fn) {
  std::lock_guard lock(m_);
  notify_ = std::move(fn);
}

std::shared_ptr<Subscription> EventHub::subscribe(const std::string& job, std::size_t max_events,
                                                  std::size_t max_bytes) {
  auto s = std::make_shared<Subscription>(max_events, max_bytes);
  std::lock_guard lock(m_);
  subs_[job].push_back(s);
  return s;
}

void EventHub::unsubscribe(const std::string& job, const std::shared_ptr<Subscription>& s) {
  std::lock_guard lock(m_);
  auto it = subs_.find(job);
  if (it == subs_.end()) return;
  auto& v = it->second;
  v.erase(std::remove(v.begin(), v.end(), s), v.end());
  if (v.empty()) subs_.erase(it);
}

void EventHub::begin_attempt(const std::string& job, int attempt) {
  std::lock_guard lock(m_);
  attempts_[job] = attempt;
}

void EventHub::publish(const std::string& job, const LiveEvent& e) {
  std::vector<std::shared_ptr<Subscription>> targets;
  int attempt = e.attempt;
  {
    std::lock_guard lock(m_);
    if (attempt < 0) {
      // Unknown when no run began in this process: the stream then looks it up in the log.
      if (auto a = attempts_.find(job); a != attempts_.end()) attempt = a->second;
    }
    if (e.type == "end") attempts_.erase(job);
    auto it = subs_.find(job);
    if (it == subs_.end()) return;
    targets = it->second;
  }
  // One copy for all subscribers, made only when there are any.
  auto shared = std::make_shared<LiveEvent>(e);
  shared->attempt = attempt;
  const SharedEvent ev = std::move(shared);
  for (auto& s : targets) s->push(ev);
}

std::size_t EventHub::subscribers() const {
  std::lock_guard lock(m_);
  std::size_t n = 0;
  for (const auto& [_, v] : subs_) n += v.size();
  return n;
}

}  // namespace liqsphd
