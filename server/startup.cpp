#include "server/startup.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace liqsphd {

namespace fs = std::filesystem;

namespace {

std::string cause(int err, const fs::path& what) {
  if (err == EROFS) return what.string() + " is on a read-only file system";
  if (err == EACCES || err == EPERM) return "no permission to write " + what.string();
  if (err == ENOSPC || err == EDQUOT) return "no space left for " + what.string();
  return what.string() + ": " + std::strerror(err);
}

std::size_t job_folders(const fs::path& jobs) {
  std::size_t n = 0;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(jobs, ec))
    if (e.is_directory()) ++n;
  return n;
}

constexpr const char* kLostDatabase =
    "; refusing to start, since an empty queue would orphan them. Restore liqsphd.sqlite from a backup, or move "
    "jobs/ aside to start afresh";

}  // namespace

void prepare_data_dir(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir / "jobs", ec);
  if (ec) throw StartupError("cannot use the data folder: " + cause(ec.value(), dir), 4);
  struct statvfs st {};
  if (::statvfs(dir.c_str(), &st) == 0 && (st.f_flag & ST_RDONLY))
    throw StartupError("cannot use the data folder: " + cause(EROFS, dir), 4);
  if (::access(dir.c_str(), W_OK) != 0) throw StartupError("cannot use the data folder: " + cause(errno, dir), 4);

  // One daemon per data folder: two would both "recover" each other's running jobs.
  const auto lock = dir / "liqsphd.lock";
  const int fd = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw StartupError("cannot create the lock file: " + cause(errno, lock), 4);
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    ::close(fd);
    if (err == EWOULDBLOCK) throw StartupError(dir.string() + " is in use by another liqsphd", 3);
    throw StartupError("cannot lock " + lock.string() + ": " + std::strerror(err), 4);
  }
  // fd stays open (and locked) for the life of the process.

  const auto db = dir / "liqsphd.sqlite";
  const auto folders = job_folders(dir / "jobs");
  const bool empty_db = !fs::exists(db, ec) || fs::file_size(db, ec) == 0;
  if (empty_db && folders > 0)
    throw StartupError(std::to_string(folders) + " job folder(s) exist under " + (dir / "jobs").string() +
                           " but the database " + db.string() + " is " +
                           (fs::exists(db, ec) ? "empty (zero bytes)" : "missing") + kLostDatabase,
                       4);
}

std::size_t check_database(JobStore& store, const fs::path& dir) {
  const auto integrity = store.quick_check();
  if (integrity != "ok")
    throw StartupError("the database " + (dir / "liqsphd.sqlite").string() +
                           " is damaged (PRAGMA quick_check: " + integrity.substr(0, 300) +
                           "); restore it from a backup, or move it and jobs/ aside to start afresh",
                       4);
  const auto folders = job_folders(dir / "jobs");
  if (folders > 0 && store.job_count() == 0)
    throw StartupError(std::to_string(folders) + " job folder(s) exist under " + (dir / "jobs").string() +
                           " but the database holds no job" + kLostDatabase,
                       4);
  std::size_t orphans = 0;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir / "jobs", ec))
    if (e.is_directory() && !store.get(e.path().filename().string())) ++orphans;
  return orphans;
}

}  // namespace liqsphd
