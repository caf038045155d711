#pragma once
// JobStore: the durable job queue in SQLite. Jobs, their case, status history and every
// event a run emitted live here, so a restart (even after kill -9) loses nothing that was
// accepted, and a stream client can replay what it missed from the event log.
//
// Every write is one BEGIN IMMEDIATE transaction; workers claim with a single
// UPDATE ... WHERE n = (SELECT ... LIMIT 1) RETURNING, so two workers never get the same
// job. A claimed job carries a lease (owner + expiry) that progress heartbeats extend.
//
// Faults: a write that finds the lock held (a backup, an operator's sqlite3) is retried with
// backoff for the calling thread's patience (JobStore::Patience), then throws DbError with
// busy() set; a full disk throws DbError with full() set. Callers fail the one request or
// job; nothing here lets an exception take the daemon down.
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "server/sqlite.hpp"

namespace liqsphd {

struct JobRow {
  std::string id;
  std::int64_t n = 0;  // creation order: the keyset cursor of GET /jobs
  std::string owner, status, case_name, case_json;
  double created = 0, started = 0, finished = 0, updated = 0;  // unix seconds, 0 = not yet
  int progress = 0;                                             // 0..100
  std::string live_json, summary_json, header_json, message;    // JSON texts ("" = none)
  int attempts = 0;
  int interruptions = 0;  // times the daemon died while running it (poison-job count)
  std::string estimate_json;  // the cost estimate made at submission ("" = none)
  // Where an executor outside this daemon runs it (issue 14: "slurm:1234" or "slurm:1234_5"),
  // what a client is shown meanwhile ("accepted" while the cluster queues it, else "running")
  // and the cluster's own words ("PENDING (Resources)"). Empty for the local executor.
  std::string exec_ref, exec_status, exec_message;
  std::uint64_t log_offset = 0;  // how far the daemon has read the run's event log
};

struct NewJob {
  std::string owner, case_name, case_json;
  std::optional<std::string> idempotency_key;
  std::string estimate_json;
};

struct Claim {
  std::string id, case_json;
  int attempt = 0;
};

struct Event {
  std::int64_t seq = 0;
  std::string type, data;  // data: JSON text
  int attempt = 0;
};

// A study (issue 10): its members are ordinary jobs, created with it in one transaction.
struct NewStudy {
  std::string owner, name, study_json;
  struct Member {
    int member = 0;  // index in the study's expansion
    std::string case_name, case_json, axis_values_json, estimate_json;
  };
  std::vector<Member> members;  // in the order to run them (cheapest first)
};
struct StudyRow {
  std::string id, owner, name, study_json;
  double created = 0;
  bool dismissed = false;
};
struct StudyMemberRow {
  int member = 0;
  std::string axis_values_json;
  JobRow job;
};

// A running job as an executor outside this daemon tracks it (job_store_executor.cpp).
struct ExecJob {
  std::string id, case_json, estimate_json;
  int attempt = 0, interruptions = 0;
  std::string exec_ref, exec_status, exec_message;
  std::uint64_t log_offset = 0;
  std::string study_id;  // "" = not a study member
};
// One event read from a run's log, as the daemon stores it; a progress event's percent and a
// header's full text go to the job's row as well.
struct TailedEvent {
  std::string type, data;
  int percent = -1;         // progress: 0..100
  std::string header_text;  // header: the whole header (data may leave the probe list out)
};

struct HistoryEntry {
  double at = 0;
  std::string status, message;
};

class JobStore {
 public:
  explicit JobStore(std::string db_path);

  // How long this thread's database calls wait out a lock held elsewhere before giving up.
  // HTTP threads keep the default (a client gets 503 and retries; a thread held for long
  // would stall every other client); workers set a long one for their whole life, so a job
  // rides out a backup rather than failing.
  class Patience {
   public:
    explicit Patience(double seconds);
    ~Patience();
    static double current();

   private:
    double previous_;
  };
  static constexpr double kDefaultPatience = 5;

  // PRAGMA quick_check: "ok", or what SQLite found wrong (first lines).
  std::string quick_check();

  // "" while the file this store opened is still the one at its path; otherwise what
  // happened (removed, or replaced by another file): writes would go to a file nobody sees.
  std::string file_problem() const;
  // The last write that gave up (lock held elsewhere past the patience, or a full disk):
  // when (unix seconds, 0 = never) and why, for /health.
  struct WriteFailure {
    double at = 0;
    std::string what;
  };
  WriteFailure last_write_failure() const;

  // Inserts an accepted job (and its first event). With an idempotency key already used by
  // the same owner, returns that first job and false instead.
  std::pair<JobRow, bool> create(const NewJob& job);
  std::optional<JobRow> get(const std::string& id);
  // Newest first; `before` is the cursor (a row's n), `owner` empty = everyone's.
  std::vector<JobRow> list(const std::string& owner, const std::vector<std::string>& statuses,
                           std::optional<std::int64_t> before, int limit);

  // `shown`: what a client sees of the claimed job until its executor says more ("" =
  // running; an executor that hands it to a cluster: "accepted", with `message`).
  std::optional<Claim> claim(const std::string& worker, double lease_s, const std::string& shown = "",
                             const std::string& message = "");
  // Heartbeat + progress: extends the lease, stores the live status and logs the event
  // (returns its seq). nullopt when the job is no longer running (dismissed): stop it.
  std::optional<std::int64_t> record_progress(const std::string& id, int attempt, int percent,
                               const std::string& live_json, double lease_s);
  void set_header(const std::string& id, const std::string& header_json);
  // running -> status (successful | failed); false when the job is no longer running
  // (dismissed meanwhile): then nothing changes.
  bool finish(const std::string& id, const std::string& status, const std::string& message,
              const std::string& summary_json);
  // accepted|running|successful|failed -> dismissed, logging an "end" event. Returns the
  // status before and that event's seq (0 when it was already dismissed: nothing changes),
  // or nullopt for an unknown id.
  struct Dismissal {
    std::string before;
    std::int64_t end_seq = 0;
  };
  std::optional<Dismissal> dismiss(const std::string& id);
  // accepted -> failed (`message`), logging an "end" event, for a cancel before the run
  // began. Any other status is left as it is (a running job is the worker's to stop).
  // Returns the status before, and for a cancelled queued job the end event's seq and data;
  // nullopt for an unknown id.
  struct Cancellation {
    std::string before;
    std::int64_t end_seq = 0;
    std::string end_data;
  };
  std::optional<Cancellation> cancel_queued(const std::string& id, const std::string& message);
  // running -> accepted (drain, crash recovery, lease expiry).
  bool requeue(const std::string& id, const std::string& reason);
  // Start-up after a crash: every job still 'running' was running when the daemon died. It
  // is re-queued, unless that has now happened `max_interruptions` times: such a job may be
  // what brings the daemon down (a poison job), so it fails and is never run again
  // automatically (resubmitting it is the user's call).
  struct Recovery {
    int requeued = 0, given_up = 0;
  };
  // stopped_cleanly(id): the daemon stopped this job on purpose (a drain) but could not
  // record it; such a stop re-queues it without counting an interruption.
  Recovery recover_interrupted(const std::string& reason, int max_interruptions,
                               const std::function<bool(const std::string&)>& stopped_cleanly = {});
  int requeue_all_running(const std::string& reason);
  int requeue_expired_leases(const std::string& reason);

  std::int64_t append_event(const std::string& id, int attempt, const std::string& type,
                            const std::string& data);
  // At most `limit` events and, past the first, at most `max_bytes` of data in all: a
  // stream reads the log in batches its client can take.
  std::vector<Event> events_after(const std::string& id, std::int64_t after, int limit,
                                  std::size_t max_bytes = SIZE_MAX);
  // attempt < 0: every attempt's.
  std::vector<Event> events_of(const std::string& id, int attempt, const std::string& type);
  std::vector<HistoryEntry> history(const std::string& id);

  // Studies (job_store_studies.cpp). create_study inserts the study and every member job
  // (each accepted, with its first event) in one transaction: a crash leaves all or none.
  StudyRow create_study(const NewStudy& study);
  std::optional<StudyRow> get_study(const std::string& id);
  // Newest first, at most `limit`; owner "" means every owner's. Dismissed ones only when asked.
  std::vector<StudyRow> list_studies(const std::string& owner, bool with_dismissed, int limit);
  // In member order.
  std::vector<StudyMemberRow> study_members(const std::string& id);
  void mark_study_dismissed(const std::string& id);

  // Executors outside this daemon (job_store_executor.cpp). Every running job, with its
  // executor's record, in claim order.
  std::vector<ExecJob> running_jobs();
  // Sets a running job's executor record (all of `jobs` in one transaction: the members of
  // one Slurm array are recorded together or not at all); a job no longer running is left.
  struct ExecUpdate {
    std::string id, ref, status, message;
  };
  void set_exec(const std::vector<ExecUpdate>& jobs);
  // Logs events read from a running job's event log and stores how far it was read, in one
  // transaction, so that a daemon restarted after kill -9 logs none twice. Returns their
  // seqs; nullopt when the job is no longer running (dismissed): nothing is logged.
  std::optional<std::vector<std::int64_t>> ingest_events(const std::string& id, int attempt,
                                                         const std::vector<TailedEvent>& events,
                                                         std::uint64_t log_offset);
  // A running job that died outside the daemon (a node failure, a kill): re-queued, counting
  // an interruption, or failed once it reaches max_interruptions (the poison-job limit).
  // Returns the outcome ("accepted", "failed", or "" when it was no longer running) and the
  // event it logged, for the live streams.
  struct Requeued {
    std::string outcome;
    std::int64_t seq = 0;
    std::string type, data;
  };
  Requeued interrupted(const std::string& id, const std::string& reason, int max_interruptions);

  std::map<std::string, std::int64_t> count_by_status();
  // The summary_json of the newest `limit` completed jobs (job_store_costs.cpp).
  std::vector<std::string> finished_summaries(int limit);
  std::int64_t job_count();

  static double now();  // unix seconds

 private:
  class Lease;
  std::unique_ptr<Db> acquire();
  void release(std::unique_ptr<Db> db);
  // fn(Db&) inside one write transaction (read: no transaction), retried while busy.
  template <class Fn>
  auto write(const char* what, Fn&& fn);
  template <class Fn>
  auto read(const char* what, Fn&& fn);
  template <class Fn>
  auto with_retry(const char* what, Fn&& fn);
  void migrate(Db& db);
  std::int64_t append_event_in_tx(Db& db, const std::string& id, int attempt, const std::string& type,
                                  const std::string& data);
  // running -> accepted with `interruptions` stored (the reason its message until it runs
  // again), or -> failed once it reaches the limit.
  Requeued requeue_or_give_up_in_tx(Db& db, const std::string& id, int attempt, int interruptions,
                                const std::string& reason, int max_interruptions);
  void add_history(Db& db, const std::string& id, const std::string& status, const std::string& message);
  std::string insert_job_in_tx(Db& db, const NewJob& job);

  std::string path_;
  unsigned long long dev_ = 0, ino_ = 0;  // of the file as opened
  mutable std::mutex failure_mutex_;
  WriteFailure last_failure_;
  std::mutex pool_mutex_;
  std::vector<std::unique_ptr<Db>> pool_;  // one connection per concurrent user, reused
};

}  // namespace liqsphd
