// JobStore: what an executor outside this daemon keeps with a job (issue 14): where the
// cluster runs it, what the cluster says of it, and how far the daemon has read its event
// log. Each call is one transaction, so that a daemon killed between two of them finds every
// job again in a state it can go on from.
#include "server/job_store.hpp"
#include "server/job_store_access.hpp"

namespace liqsphd {

std::vector<ExecJob> JobStore::running_jobs() {
  return read("list running jobs", [](Db& db) {
    Stmt q(db,
           "SELECT j.id, j.case_json, j.estimate_json, j.attempts, j.interruptions, j.exec_ref, j.exec_status, "
           "j.exec_message, j.log_offset, COALESCE(m.study_id, '') FROM jobs j "
           "LEFT JOIN study_members m ON m.job_id = j.id WHERE j.status = 'running' ORDER BY j.n");
    std::vector<ExecJob> out;
    while (q.step()) {
      ExecJob e;
      e.id = q.text(0);
      e.case_json = q.text(1);
      e.estimate_json = q.text(2);
      e.attempt = static_cast<int>(q.i64(3));
      e.interruptions = static_cast<int>(q.i64(4));
      e.exec_ref = q.text(5);
      e.exec_status = q.text(6);
      e.exec_message = q.text(7);
      e.log_offset = static_cast<std::uint64_t>(q.i64(8));
      e.study_id = q.text(9);
      out.push_back(std::move(e));
    }
    return out;
  });
}

void JobStore::set_exec(const std::vector<ExecUpdate>& jobs) {
  if (jobs.empty()) return;
  write("record executor state", [&](Db& db) {
    const double t = now();
    for (const auto& j : jobs) {
      Stmt(db, "UPDATE jobs SET exec_ref = ?, exec_status = ?, exec_message = ?, updated = ? "
               "WHERE id = ? AND status = 'running'")
          .bind(1, j.ref).bind(2, j.status).bind(3, j.message).bind(4, t).bind(5, j.id).run();
    }
  });
}

std::optional<std::vector<std::int64_t>> JobStore::ingest_events(const std::string& id, int attempt,
                                                                 const std::vector<TailedEvent>& events,
                                                                 std::uint64_t log_offset) {
  return write("log tailed events", [&](Db& db) -> std::optional<std::vector<std::int64_t>> {
    const double t = now();
    Stmt(db, "UPDATE jobs SET log_offset = ?, updated = ? WHERE id = ? AND status = 'running' AND attempts = ?")
        .bind(1, static_cast<std::int64_t>(log_offset)).bind(2, t).bind(3, id).bind(4, attempt).run();
    if (db.changes() == 0) return std::nullopt;
    std::vector<std::int64_t> seqs;
    seqs.reserve(events.size());
    for (const auto& e : events) {
      if (e.type == "progress" && e.percent >= 0)
        Stmt(db, "UPDATE jobs SET progress = ?, live_json = ? WHERE id = ?")
            .bind(1, e.percent).bind(2, e.data).bind(3, id).run();
      if (e.type == "header")
        Stmt(db, "UPDATE jobs SET header_json = ? WHERE id = ?")
            .bind(1, e.header_text.empty() ? e.data : e.header_text).bind(2, id).run();
      seqs.push_back(append_event_in_tx(db, id, attempt, e.type, e.data));
    }
    return seqs;
  });
}

JobStore::Requeued JobStore::interrupted(const std::string& id, const std::string& reason, int max_interruptions) {
  return write("re-queue interrupted job", [&](Db& db) -> Requeued {
    Stmt q(db, "SELECT attempts, interruptions FROM jobs WHERE id = ? AND status = 'running'");
    q.bind(1, id);
    if (!q.step()) return {};
    const int attempt = static_cast<int>(q.i64(0)), interruptions = static_cast<int>(q.i64(1));
    q.reset();
    return requeue_or_give_up_in_tx(db, id, attempt, interruptions + 1, reason, max_interruptions);
  });
}

}  // namespace liqsphd
