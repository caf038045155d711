#pragma once
// A thin RAII layer over the SQLite C API: one connection, prepared statements with
// positional binds, and a write transaction that always opens with BEGIN IMMEDIATE (in WAL
// mode a deferred read-then-write transaction can fail with SQLITE_BUSY whatever the
// busy_timeout, because its read snapshot may already be stale).
#include <sqlite3.h>

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

namespace liqsphd {

// Carries SQLite's primary result code, so callers can tell a transient condition (another
// connection or process holds the write lock) from a full disk or a damaged file.
class DbError : public std::runtime_error {
 public:
  explicit DbError(const std::string& what, int code = SQLITE_ERROR) : std::runtime_error(what), code_(code & 0xff) {}
  int code() const { return code_; }
  bool busy() const { return code_ == SQLITE_BUSY || code_ == SQLITE_LOCKED; }
  // SQLITE_FULL is SQLite's word for ENOSPC; a quota (EDQUOT) or file-size limit (EFBIG)
  // comes back as an I/O error on write, which is the same thing to an operator.
  bool full() const { return code_ == SQLITE_FULL; }
  bool corrupt() const { return code_ == SQLITE_CORRUPT || code_ == SQLITE_NOTADB; }

 private:
  int code_;
};

class Db;

class Stmt {
 public:
  Stmt(Db& db, std::string_view sql);
  ~Stmt();
  Stmt(const Stmt&) = delete;
  Stmt& operator=(const Stmt&) = delete;

  // Binds are 1-based, like SQLite's; they return *this to chain.
  Stmt& bind(int i, std::int64_t v);
  Stmt& bind(int i, int v) { return bind(i, static_cast<std::int64_t>(v)); }
  Stmt& bind(int i, double v);
  Stmt& bind(int i, std::string_view v);
  Stmt& bind(int i, const char* v) { return bind(i, std::string_view(v)); }
  Stmt& bind(int i, const std::string& v) { return bind(i, std::string_view(v)); }
  Stmt& bind_null(int i);
  Stmt& bind(int i, const std::optional<std::string>& v) { return v ? bind(i, *v) : bind_null(i); }

  bool step();  // true while a row is available
  void run();   // steps to completion (statements without rows)
  void reset();

  std::int64_t i64(int col) const;
  double f64(int col) const;
  std::string text(int col) const;
  bool is_null(int col) const;

 private:
  Db& db_;
  sqlite3_stmt* s_ = nullptr;
};

class Db {
 public:
  // Opens (creating) the file and applies the per-connection settings: WAL,
  // synchronous=NORMAL (durable across a process crash; a power loss may lose the last
  // commits), busy_timeout, foreign_keys=ON.
  // busy_timeout is SQLite's own wait for a lock, per statement; JobStore retries on top of
  // it with backoff, so keep it short enough for the retry loop to log and give up in time.
  explicit Db(const std::string& path, int busy_timeout_ms = 1000);
  ~Db();
  Db(const Db&) = delete;
  Db& operator=(const Db&) = delete;

  void exec(const char* sql);
  sqlite3* raw() { return db_; }
  [[noreturn]] void fail(const char* what);
  std::int64_t changes() const { return sqlite3_changes64(db_); }

 private:
  sqlite3* db_ = nullptr;
};

// BEGIN IMMEDIATE on construction; ROLLBACK unless commit() was called.
class WriteTx {
 public:
  explicit WriteTx(Db& db);
  ~WriteTx();
  void commit();

 private:
  Db& db_;
  bool done_ = false;
};

}  // namespace liqsphd
