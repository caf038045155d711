#include "server/job_store.hpp"
#include "server/job_store_access.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <random>
#include <thread>

#include <nlohmann/json.hpp>

namespace liqsphd {

namespace {

constexpr const char* kSchema = R"sql(
CREATE TABLE IF NOT EXISTS jobs(
  n INTEGER PRIMARY KEY AUTOINCREMENT,
  id TEXT NOT NULL UNIQUE,
  owner TEXT NOT NULL,
  status TEXT NOT NULL CHECK(status IN ('accepted','running','successful','failed','dismissed')),
  case_name TEXT NOT NULL,
  case_json TEXT NOT NULL,
  idempotency_key TEXT,
  created REAL NOT NULL, started REAL NOT NULL DEFAULT 0, finished REAL NOT NULL DEFAULT 0,
  updated REAL NOT NULL,
  progress INTEGER NOT NULL DEFAULT 0,
  live_json TEXT NOT NULL DEFAULT '', summary_json TEXT NOT NULL DEFAULT '',
  header_json TEXT NOT NULL DEFAULT '', message TEXT NOT NULL DEFAULT '',
  attempts INTEGER NOT NULL DEFAULT 0,
  interruptions INTEGER NOT NULL DEFAULT 0,
  estimate_json TEXT NOT NULL DEFAULT '',
  exec_ref TEXT NOT NULL DEFAULT '', exec_status TEXT NOT NULL DEFAULT '',
  exec_message TEXT NOT NULL DEFAULT '', log_offset INTEGER NOT NULL DEFAULT 0,
  lease_owner TEXT, lease_expires REAL,
  UNIQUE(owner, idempotency_key));
CREATE INDEX IF NOT EXISTS jobs_by_status ON jobs(status, n);
CREATE TABLE IF NOT EXISTS history(
  job_id TEXT NOT NULL REFERENCES jobs(id), at REAL NOT NULL, status TEXT NOT NULL,
  message TEXT NOT NULL);
CREATE INDEX IF NOT EXISTS history_by_job ON history(job_id);
CREATE TABLE IF NOT EXISTS studies(
  n INTEGER PRIMARY KEY AUTOINCREMENT,
  id TEXT NOT NULL UNIQUE,
  owner TEXT NOT NULL,
  name TEXT NOT NULL,
  study_json TEXT NOT NULL,
  created REAL NOT NULL,
  dismissed INTEGER NOT NULL DEFAULT 0);
CREATE TABLE IF NOT EXISTS study_members(
  study_id TEXT NOT NULL REFERENCES studies(id), member INTEGER NOT NULL,
  job_id TEXT NOT NULL UNIQUE REFERENCES jobs(id), axis_values_json TEXT NOT NULL,
  PRIMARY KEY(study_id, member)) WITHOUT ROWID;
CREATE TABLE IF NOT EXISTS events(
  job_id TEXT NOT NULL REFERENCES jobs(id), seq INTEGER NOT NULL, attempt INTEGER NOT NULL,
  type TEXT NOT NULL, data TEXT NOT NULL, at REAL NOT NULL,
  PRIMARY KEY(job_id, seq)) WITHOUT ROWID;
)sql";

}  // namespace

namespace store_detail {

const char* const kShownStatus =
    "(CASE WHEN status = 'running' AND exec_status = 'accepted' THEN 'accepted' ELSE status END)";
const char* const kClearExec = "exec_ref = '', exec_status = '', exec_message = '', log_offset = 0";

const char* const kColumns =
    "id, n, owner, status, case_name, case_json, created, started, finished, updated, progress, "
    "live_json, summary_json, header_json, message, attempts, interruptions, estimate_json, "
    "exec_ref, exec_status, exec_message, log_offset";

JobRow read_row(const Stmt& s, int first) {
  const int o = first;
  JobRow r;
  r.id = s.text(o + 0);
  r.n = s.i64(o + 1);
  r.owner = s.text(o + 2);
  r.status = s.text(o + 3);
  r.case_name = s.text(o + 4);
  r.case_json = s.text(o + 5);
  r.created = s.f64(o + 6);
  r.started = s.f64(o + 7);
  r.finished = s.f64(o + 8);
  r.updated = s.f64(o + 9);
  r.progress = static_cast<int>(s.i64(o + 10));
  r.live_json = s.text(o + 11);
  r.summary_json = s.text(o + 12);
  r.header_json = s.text(o + 13);
  r.message = s.text(o + 14);
  r.attempts = static_cast<int>(s.i64(o + 15));
  r.interruptions = static_cast<int>(s.i64(o + 16));
  r.estimate_json = s.text(o + 17);
  r.exec_ref = s.text(o + 18);
  r.exec_status = s.text(o + 19);
  r.exec_message = s.text(o + 20);
  r.log_offset = static_cast<std::uint64_t>(s.i64(o + 21));
  return r;
}
// 128 random bits: ids are not guessable, so knowing one job's id says nothing of another's.
std::string new_job_id() {
  static thread_local std::mt19937_64 rng{std::random_device{}()};
  static const char* hex = "0123456789abcdef";
  std::string id;
  for (int k = 0; k < 2; ++k) {
    auto v = rng();
    for (int i = 0; i < 16; ++i, v >>= 4) id += hex[v & 15];
  }
  return id;
}

}  // namespace store_detail

using store_detail::kColumns;
using store_detail::new_job_id;
using store_detail::read_row;

namespace {
thread_local double t_patience = JobStore::kDefaultPatience;
}

JobStore::Patience::Patience(double seconds) : previous_(t_patience) { t_patience = seconds; }
JobStore::Patience::~Patience() { t_patience = previous_; }
double JobStore::Patience::current() { return t_patience; }

double JobStore::now() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

JobStore::JobStore(std::string db_path) : path_(std::move(db_path)) {
  write("migrate", [&](Db& db) { migrate(db); });
  struct stat st {};
  if (::stat(path_.c_str(), &st) == 0) dev_ = st.st_dev, ino_ = st.st_ino;
}

std::string JobStore::file_problem() const {
  struct stat st {};
  if (::stat(path_.c_str(), &st) != 0)
    return "the database file " + path_ + " was removed while the daemon ran; restore it and restart the daemon";
  if (st.st_dev != dev_ || st.st_ino != ino_)
    return "the database file " + path_ + " was replaced while the daemon ran; restart the daemon to use it";
  return "";
}

JobStore::WriteFailure JobStore::last_write_failure() const {
  std::lock_guard lock(failure_mutex_);
  return last_failure_;
}

std::unique_ptr<Db> JobStore::acquire() {
  {
    std::lock_guard lock(pool_mutex_);
    if (!pool_.empty()) {
      auto db = std::move(pool_.back());
      pool_.pop_back();
      return db;
    }
  }
  return std::make_unique<Db>(path_);
}

void JobStore::release(std::unique_ptr<Db> db) {
  std::lock_guard lock(pool_mutex_);
  if (db && pool_.size() < 16) pool_.push_back(std::move(db));
}

void JobStore::migrate(Db& db) {
  db.exec(kSchema);
  // Databases made before a column was added get it (a no-op once present): the poison-job
  // count, the cost estimate, the executor's record (issue 14).
  std::vector<std::string> present;
  {
    Stmt cols(db, "PRAGMA table_info(jobs)");
    while (cols.step()) present.push_back(cols.text(1));
  }
  const std::pair<const char*, const char*> added[] = {
      {"interruptions", "INTEGER NOT NULL DEFAULT 0"}, {"estimate_json", "TEXT NOT NULL DEFAULT ''"},
      {"exec_ref", "TEXT NOT NULL DEFAULT ''"},        {"exec_status", "TEXT NOT NULL DEFAULT ''"},
      {"exec_message", "TEXT NOT NULL DEFAULT ''"},    {"log_offset", "INTEGER NOT NULL DEFAULT 0"}};
  for (const auto& [name, type] : added)
    if (std::find(present.begin(), present.end(), name) == present.end())
      db.exec((std::string("ALTER TABLE jobs ADD COLUMN ") + name + " " + type).c_str());
}

std::string JobStore::quick_check() {
  return read("quick_check", [](Db& db) {
    Stmt q(db, "PRAGMA quick_check(5)");
    std::string out;
    while (q.step()) out += (out.empty() ? "" : "; ") + q.text(0);
    return out;
  });
}

void JobStore::add_history(Db& db, const std::string& id, const std::string& status,
                           const std::string& message) {
  Stmt(db, "INSERT INTO history(job_id, at, status, message) VALUES(?,?,?,?)")
      .bind(1, id).bind(2, now()).bind(3, status).bind(4, message).run();
}

std::string JobStore::insert_job_in_tx(Db& db, const NewJob& job) {
  const std::string id = new_job_id();
  const double t = now();
  Stmt(db, "INSERT INTO jobs(id, owner, status, case_name, case_json, idempotency_key, created, updated, estimate_json) "
           "VALUES(?,?,'accepted',?,?,?,?,?,?)")
      .bind(1, id).bind(2, job.owner).bind(3, job.case_name).bind(4, job.case_json)
      .bind(5, job.idempotency_key).bind(6, t).bind(7, t).bind(8, job.estimate_json).run();
  add_history(db, id, "accepted", "");
  append_event_in_tx(db, id, 0, "status", R"({"status":"accepted"})");
  return id;
}

std::pair<JobRow, bool> JobStore::create(const NewJob& job) {
  return write("create job", [&](Db& db) -> std::pair<JobRow, bool> {
    if (job.idempotency_key) {
      Stmt q(db, std::string("SELECT ") + kColumns + " FROM jobs WHERE owner = ? AND idempotency_key = ?");
      q.bind(1, job.owner).bind(2, *job.idempotency_key);
      if (q.step()) return {read_row(q), false};
    }
    const std::string id = insert_job_in_tx(db, job);
    Stmt q(db, std::string("SELECT ") + kColumns + " FROM jobs WHERE id = ?");
    q.bind(1, id);
    q.step();
    return {read_row(q), true};
  });
}

std::optional<JobRow> JobStore::get(const std::string& id) {
  return read("get job", [&](Db& db) -> std::optional<JobRow> {
    Stmt q(db, std::string("SELECT ") + kColumns + " FROM jobs WHERE id = ?");
    q.bind(1, id);
    if (!q.step()) return std::nullopt;
    return read_row(q);
  });
}

std::vector<JobRow> JobStore::list(const std::string& owner, const std::vector<std::string>& statuses,
                                   std::optional<std::int64_t> before, int limit) {
  std::string sql = std::string("SELECT ") + kColumns + " FROM jobs WHERE n < ?";
  if (!owner.empty()) sql += " AND owner = ?";
  if (!statuses.empty()) {
    sql += std::string(" AND ") + store_detail::kShownStatus + " IN (";
    for (std::size_t i = 0; i < statuses.size(); ++i) sql += i ? ",?" : "?";
    sql += ")";
  }
  sql += " ORDER BY n DESC LIMIT ?";
  return read("list jobs", [&](Db& db) {
    Stmt q(db, sql);
    int k = 1;
    q.bind(k++, before.value_or(INT64_MAX));
    if (!owner.empty()) q.bind(k++, owner);
    for (const auto& s : statuses) q.bind(k++, s);
    q.bind(k, limit);
    std::vector<JobRow> rows;
    while (q.step()) rows.push_back(read_row(q));
    return rows;
  });
}

std::optional<Claim> JobStore::claim(const std::string& worker, double lease_s, const std::string& shown,
                                     const std::string& message) {
  return write("claim job", [&](Db& db) -> std::optional<Claim> {
    const double t = now();
    Stmt q(db,
           "UPDATE jobs SET status = 'running', started = ?1, updated = ?1, progress = 0, live_json = '', message = '', "
           "attempts = attempts + 1, lease_owner = ?2, lease_expires = ?3, exec_status = ?4, exec_message = ?5 "
           "WHERE n = (SELECT n FROM jobs WHERE status = 'accepted' ORDER BY n LIMIT 1) "
           "RETURNING id, case_json, attempts");
    q.bind(1, t).bind(2, worker).bind(3, t + lease_s).bind(4, shown).bind(5, message);
    if (!q.step()) return std::nullopt;
    Claim c{q.text(0), q.text(1), static_cast<int>(q.i64(2))};
    q.reset();
    add_history(db, c.id, "running", "claimed by " + worker);
    nlohmann::json status{{"status", shown.empty() ? "running" : shown}, {"attempt", c.attempt}};
    if (!message.empty()) status["message"] = message;
    append_event_in_tx(db, c.id, c.attempt, "status", status.dump());
    return c;
  });
}

std::optional<std::int64_t> JobStore::record_progress(const std::string& id, int attempt, int percent,
                                                      const std::string& live_json, double lease_s) {
  return write("record progress", [&](Db& db) -> std::optional<std::int64_t> {
    const double t = now();
    Stmt(db, "UPDATE jobs SET progress = ?, live_json = ?, updated = ?, lease_expires = ? "
             "WHERE id = ? AND status = 'running'")
        .bind(1, percent).bind(2, live_json).bind(3, t).bind(4, t + lease_s).bind(5, id).run();
    if (db.changes() == 0) return std::nullopt;
    return append_event_in_tx(db, id, attempt, "progress", live_json);
  });
}

void JobStore::set_header(const std::string& id, const std::string& header_json) {
  write("store run header", [&](Db& db) {
    Stmt(db, "UPDATE jobs SET header_json = ?, updated = ? WHERE id = ?")
        .bind(1, header_json).bind(2, now()).bind(3, id).run();
  });
}

bool JobStore::finish(const std::string& id, const std::string& status, const std::string& message,
                      const std::string& summary_json) {
  return write("finish job", [&](Db& db) {
    const double t = now();
    Stmt u(db, "UPDATE jobs SET status = ?, message = ?, summary_json = ?, finished = ?, updated = ?, "
               "progress = CASE WHEN ? = 'successful' THEN 100 ELSE progress END, lease_owner = NULL "
               "WHERE id = ? AND status = 'running'");
    u.bind(1, status).bind(2, message).bind(3, summary_json).bind(4, t).bind(5, t).bind(6, status).bind(7, id).run();
    const bool changed = db.changes() > 0;
    if (changed) add_history(db, id, status, message);
    return changed;
  });
}

std::optional<JobStore::Dismissal> JobStore::dismiss(const std::string& id) {
  return write("dismiss job", [&](Db& db) -> std::optional<Dismissal> {
    Stmt q(db, "SELECT status, attempts FROM jobs WHERE id = ?");
    q.bind(1, id);
    if (!q.step()) return std::nullopt;
    const std::string before = q.text(0);
    const int attempt = static_cast<int>(q.i64(1));
    q.reset();
    if (before == "dismissed") return Dismissal{before, 0};
    const double t = now();
    // A job that had finished keeps the time it finished: a study's event stream numbers its
    // members by that order, and dismissing the study must not renumber them.
    static const char* const kDismiss =
        "UPDATE jobs SET status = 'dismissed', updated = ?, finished = CASE WHEN finished > 0 THEN finished ELSE ? "
        "END, lease_owner = NULL, message = 'dismissed by the client' WHERE id = ?";
    Stmt(db, kDismiss).bind(1, t).bind(2, t).bind(3, id).run();
    add_history(db, id, "dismissed", "was " + before);
    const auto seq = append_event_in_tx(db, id, attempt, "end", R"({"status":"dismissed"})");
    return Dismissal{before, seq};
  });
}

std::optional<JobStore::Cancellation> JobStore::cancel_queued(const std::string& id, const std::string& message) {
  return write("cancel job", [&](Db& db) -> std::optional<Cancellation> {
    Stmt q(db, "SELECT status, attempts FROM jobs WHERE id = ?");
    q.bind(1, id);
    if (!q.step()) return std::nullopt;
    Cancellation out{q.text(0), 0, ""};
    const int attempt = static_cast<int>(q.i64(1));
    q.reset();
    if (out.before != "accepted") return out;
    const double t = now();
    Stmt(db, "UPDATE jobs SET status = 'failed', updated = ?, finished = ?, lease_owner = NULL, message = ? "
             "WHERE id = ?")
        .bind(1, t).bind(2, t).bind(3, message).bind(4, id).run();
    add_history(db, id, "failed", message);
    out.end_data = nlohmann::json{{"status", "failed"}, {"message", message}, {"cancelled", true}}.dump();
    out.end_seq = append_event_in_tx(db, id, attempt, "end", out.end_data);
    return out;
  });
}

std::map<std::string, std::int64_t> JobStore::count_by_status() {
  return read("count jobs", [](Db& db) {
    std::map<std::string, std::int64_t> out;
    for (const char* s : {"accepted", "running", "successful", "failed", "dismissed"}) out[s] = 0;
    Stmt q(db, std::string("SELECT ") + store_detail::kShownStatus + ", COUNT(*) FROM jobs GROUP BY 1");
    while (q.step()) out[q.text(0)] = q.i64(1);
    return out;
  });
}

std::int64_t JobStore::job_count() {
  return read("count jobs", [](Db& db) {
    Stmt q(db, "SELECT COUNT(*) FROM jobs");
    q.step();
    return q.i64(0);
  });
}

}  // namespace liqsphd
