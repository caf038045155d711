// JobStore: the event log (every event a run emitted, in order, per job) and the status
// history. Reads retry a held lock like writes (job_store_access.hpp).
#include "server/job_store.hpp"
#include "server/job_store_access.hpp"

namespace liqsphd {

std::int64_t JobStore::append_event_in_tx(Db& db, const std::string& id, int attempt, const std::string& type,
                                          const std::string& data) {
  Stmt q(db, "INSERT INTO events(job_id, seq, attempt, type, data, at) "
             "VALUES(?1, (SELECT COALESCE(MAX(seq), 0) + 1 FROM events WHERE job_id = ?1), ?2, ?3, ?4, ?5) "
             "RETURNING seq");
  q.bind(1, id).bind(2, attempt).bind(3, type).bind(4, data).bind(5, now());
  q.step();
  return q.i64(0);
}

std::int64_t JobStore::append_event(const std::string& id, int attempt, const std::string& type,
                                    const std::string& data) {
  return write("append event", [&](Db& db) { return append_event_in_tx(db, id, attempt, type, data); });
}

std::vector<Event> JobStore::events_after(const std::string& id, std::int64_t after, int limit,
                                         std::size_t max_bytes) {
  return read("read events", [&](Db& db) {
    Stmt q(db, "SELECT seq, type, data, attempt FROM events WHERE job_id = ? AND seq > ? ORDER BY seq LIMIT ?");
    q.bind(1, id).bind(2, after).bind(3, limit);
    std::vector<Event> out;
    std::size_t bytes = 0;
    while (q.step()) {
      Event e{q.i64(0), q.text(1), q.text(2), static_cast<int>(q.i64(3))};
      bytes += e.data.size();
      if (!out.empty() && bytes > max_bytes) break;
      out.push_back(std::move(e));
    }
    return out;
  });
}

std::vector<Event> JobStore::events_of(const std::string& id, int attempt, const std::string& type) {
  return read("read events", [&](Db& db) {
    Stmt q(db, "SELECT seq, type, data, attempt FROM events WHERE job_id = ? AND (attempt = ? OR ? < 0) "
               "AND type = ? ORDER BY seq");
    q.bind(1, id).bind(2, attempt).bind(3, attempt).bind(4, type);
    std::vector<Event> out;
    while (q.step()) out.push_back({q.i64(0), q.text(1), q.text(2), static_cast<int>(q.i64(3))});
    return out;
  });
}

std::vector<HistoryEntry> JobStore::history(const std::string& id) {
  return read("read history", [&](Db& db) {
    Stmt q(db, "SELECT at, status, message FROM history WHERE job_id = ? ORDER BY rowid");
    q.bind(1, id);
    std::vector<HistoryEntry> out;
    while (q.step()) out.push_back({q.f64(0), q.text(1), q.text(2)});
    return out;
  });
}

}  // namespace liqsphd
