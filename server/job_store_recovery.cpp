// JobStore: jobs back to the queue. A drain or an expired lease re-queues a running job; a
// daemon restarted after a crash, or an executor whose run died on a cluster, re-queues it
// counting an interruption, and fails it as a poison job at max-interruptions.
#include <nlohmann/json.hpp>

#include "server/job_store.hpp"
#include "server/job_store_access.hpp"

namespace liqsphd {

bool JobStore::requeue(const std::string& id, const std::string& reason) {
  return write("re-queue job", [&](Db& db) {
    Stmt q(db, std::string("UPDATE jobs SET status = 'accepted', updated = ?, lease_owner = NULL, lease_expires = NULL, ") +
                   store_detail::kClearExec + " WHERE id = ? AND status = 'running' RETURNING attempts");
    q.bind(1, now()).bind(2, id);
    if (!q.step()) return false;
    const int attempt = static_cast<int>(q.i64(0));
    q.reset();
    add_history(db, id, "accepted", reason);
    append_event_in_tx(db, id, attempt, "status", R"({"status":"accepted","requeued":true})");
    return true;
  });
}

JobStore::Recovery JobStore::recover_interrupted(const std::string& reason, int max_interruptions,
                                                 const std::function<bool(const std::string&)>& stopped_cleanly) {
  return write("recover interrupted jobs", [&](Db& db) {
    Recovery out;
    std::vector<std::tuple<std::string, int, int>> rows;  // id, attempt, interruptions
    {
      Stmt q(db, "SELECT id, attempts, interruptions FROM jobs WHERE status = 'running'");
      while (q.step()) rows.emplace_back(q.text(0), static_cast<int>(q.i64(1)), static_cast<int>(q.i64(2)));
    }
    for (auto [id, attempt, interruptions] : rows) {
      const bool counted = !(stopped_cleanly && stopped_cleanly(id));
      if (requeue_or_give_up_in_tx(db, id, attempt, interruptions + (counted ? 1 : 0), reason, max_interruptions)
              .outcome == "accepted")
        ++out.requeued;
      else
        ++out.given_up;
    }
    return out;
  });
}

JobStore::Requeued JobStore::requeue_or_give_up_in_tx(Db& db, const std::string& id, int attempt, int interruptions,
                                        const std::string& reason, int max_interruptions) {
  const double t = now();
  if (interruptions >= max_interruptions) {
    const std::string msg = "not run again: it was interrupted " + std::to_string(interruptions) +
                            " time(s) while running (the daemon or its run stopped; poison-job limit "
                            "max-interruptions = " + std::to_string(max_interruptions) + "); last: " + reason +
                            "; resubmit it to try again";
    Stmt(db, "UPDATE jobs SET status = 'failed', message = ?, finished = ?, updated = ?, lease_owner = NULL, "
             "interruptions = ? WHERE id = ?")
        .bind(1, msg).bind(2, t).bind(3, t).bind(4, interruptions).bind(5, id).run();
    add_history(db, id, "failed", msg);
    const auto data = nlohmann::json{{"status", "failed"}, {"message", msg}}.dump();
    return {"failed", append_event_in_tx(db, id, attempt, "end", data), "end", data};
  }
  Stmt(db, std::string("UPDATE jobs SET status = 'accepted', updated = ?, lease_owner = NULL, lease_expires = NULL, ") +
               store_detail::kClearExec + ", interruptions = ?, message = ? WHERE id = ?")
      .bind(1, t).bind(2, interruptions).bind(3, "re-queued: " + reason).bind(4, id).run();
  add_history(db, id, "accepted", reason);
  const auto data = nlohmann::json{{"status", "accepted"}, {"requeued", true}, {"message", reason}}.dump();
  return {"accepted", append_event_in_tx(db, id, attempt, "status", data), "status", data};
}

int JobStore::requeue_all_running(const std::string& reason) {
  const auto ids = read("list running jobs", [](Db& db) {
    std::vector<std::string> out;
    Stmt q(db, "SELECT id FROM jobs WHERE status = 'running'");
    while (q.step()) out.push_back(q.text(0));
    return out;
  });
  int n = 0;
  for (const auto& id : ids) n += requeue(id, reason) ? 1 : 0;
  return n;
}

int JobStore::requeue_expired_leases(const std::string& reason) {
  const auto ids = read("list expired leases", [](Db& db) {
    std::vector<std::string> out;
    Stmt q(db, "SELECT id FROM jobs WHERE status = 'running' AND lease_expires < ?");
    q.bind(1, now());
    while (q.step()) out.push_back(q.text(0));
    return out;
  });
  int n = 0;
  for (const auto& id : ids) n += requeue(id, reason) ? 1 : 0;
  return n;
}

}  // namespace liqsphd
