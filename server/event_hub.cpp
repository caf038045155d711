#include "server/event_hub.hpp"

#include <algorithm>

namespace liqsphd {

void Subscription::push(LiveEvent e) {
  std::function<void()> notify;
  {
    std::lock_guard lock(m_);
    q_.push_back(std::move(e));
    if (q_.size() > capacity_) {
      // Shed the oldest progress event that a later one supersedes.
      auto it = std::find_if(q_.begin(), q_.end() - 1, [](const LiveEvent& x) { return x.type == "progress"; });
      if (it != q_.end() - 1) {
        q_.erase(it);
        ++dropped_;
      }
    }
    if (q_.size() > capacity_) {
      dropped_ += q_.size();
      q_.clear();
      overflow_ = true;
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
  b.overflowed = overflow_;
  overflow_ = false;
  return b;
}

void Subscription::set_notify(std::function<void()> fn) {
  std::lock_guard lock(m_);
  notify_ = std::move(fn);
}

std::shared_ptr<Subscription> EventHub::subscribe(const std::string& job, std::size_t capacity) {
  auto s = std::make_shared<Subscription>(capacity);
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

void EventHub::publish(const std::string& job, const LiveEvent& e) {
  std::vector<std::shared_ptr<Subscription>> targets;
  {
    std::lock_guard lock(m_);
    auto it = subs_.find(job);
    if (it == subs_.end()) return;
    targets = it->second;
  }
  for (auto& s : targets) s->push(e);
}

std::size_t EventHub::subscribers() const {
  std::lock_guard lock(m_);
  std::size_t n = 0;
  for (const auto& [_, v] : subs_) n += v.size();
  return n;
}

}  // namespace liqsphd
