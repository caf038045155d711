#pragma once
// JobStore's private half, shared by its source files (job_store.cpp: jobs and their
// states; job_store_events.cpp: the event log and history): a pooled connection borrowed
// for one call, and the retry that every call goes through (JobStore::Patience).
#include <chrono>
#include <thread>
#include <type_traits>

#include "server/job_store.hpp"

namespace liqsphd {

namespace store_detail {
// The jobs table's columns as read_row() reads them, from column `first` of a statement.
extern const char* const kColumns;
// The status a client is shown: a job an executor has handed to a cluster that still queues
// it is 'accepted' (running in the queue of record: claimed, and not to be claimed again).
extern const char* const kShownStatus;
// SET clause that forgets the executor's record (a re-queued job is submitted afresh).
extern const char* const kClearExec;
JobRow read_row(const Stmt& s, int first = 0);
// 128 random bits as 32 hex digits: ids are not guessable (jobs and studies).
std::string new_job_id();
}  // namespace store_detail

// Borrowed connection, given back to the pool on scope exit.
class JobStore::Lease {
 public:
  explicit Lease(JobStore& s) : s_(s), db_(s.acquire()) {}
  ~Lease() { s_.release(std::move(db_)); }
  Db& operator*() { return *db_; }
  Db* operator->() { return db_.get(); }

 private:
  JobStore& s_;
  std::unique_ptr<Db> db_;
};

// Retries while the lock is held elsewhere: 20 ms doubling to 500 ms between tries (each try
// also waits SQLite's own busy_timeout), until this thread's patience is spent.
template <class Fn>
auto JobStore::with_retry(const char* what, Fn&& fn) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(Patience::current());
  auto pause = std::chrono::milliseconds(20);
  for (;;) {
    try {
      return fn();
    } catch (const DbError& e) {
      if (!e.busy() || std::chrono::steady_clock::now() + pause >= deadline) {
        DbError out = !e.busy() ? e
                                : DbError(std::string(what) + ": the database stayed locked by another connection "
                                                              "or process for " +
                                              std::to_string(static_cast<int>(Patience::current())) + " s (" +
                                              e.what() + ")",
                                          e.code());
        if (out.busy() || out.full()) {
          std::lock_guard lock(failure_mutex_);
          last_failure_ = {now(), out.what()};
        }
        throw out;
      }
      std::this_thread::sleep_for(pause);
      pause = std::min(pause * 2, std::chrono::milliseconds(500));
    }
  }
}

template <class Fn>
auto JobStore::write(const char* what, Fn&& fn) {
  return with_retry(what, [&] {
    Lease db(*this);
    WriteTx tx(*db);
    if constexpr (std::is_void_v<decltype(fn(*db))>) {
      fn(*db);
      tx.commit();
    } else {
      auto out = fn(*db);
      tx.commit();
      return out;
    }
  });
}

template <class Fn>
auto JobStore::read(const char* what, Fn&& fn) {
  return with_retry(what, [&] {
    Lease db(*this);
    return fn(*db);
  });
}

}  // namespace liqsphd
