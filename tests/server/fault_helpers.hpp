#pragma once
// What the fault tests (faults_test.cpp, disk_full_test.cpp) share: a size-limited tmpfs, a
// second process holding the database's write lock, and the cases they run.
#include <gtest/gtest.h>
#include <sys/mount.h>
#include <sys/statvfs.h>

#include <cstring>

#include "daemon.hpp"

namespace svctest {

using nlohmann::json;


// A size-limited tmpfs at `dir` for the life of the object.
class Tmpfs {
 public:
  Tmpfs(const fs::path& dir, std::size_t bytes) : dir_(dir) {
    fs::create_directories(dir);
    const std::string opts = "size=" + std::to_string(bytes);
    ok_ = ::mount("tmpfs", dir.c_str(), "tmpfs", 0, opts.c_str()) == 0;
    if (!ok_) why_ = std::strerror(errno);
  }
  ~Tmpfs() { unmount(); }
  void unmount() {
    if (ok_) ::umount2(dir_.c_str(), MNT_DETACH);
    ok_ = false;
  }
  bool ok() const { return ok_; }
  const std::string& why() const { return why_; }
  bool make_read_only() { return ::mount("tmpfs", dir_.c_str(), "tmpfs", MS_REMOUNT | MS_RDONLY, nullptr) == 0; }

 private:
  fs::path dir_;
  bool ok_ = false;
  std::string why_;
};

inline std::uint64_t free_bytes(const fs::path& dir) {
  struct statvfs st {};
  ::statvfs(dir.c_str(), &st);
  return static_cast<std::uint64_t>(st.f_bavail) * st.f_frsize;
}

// Another process (Python's sqlite3, as an operator's shell or a backup tool would be)
// holding the database's write lock for `seconds`; the constructor returns once it holds it.
class LockHolder {
 public:
  LockHolder(const fs::path& db, double seconds) {
    marker_ = db.string() + ".held";
    fs::remove(marker_);
    pid_ = ::fork();
    if (pid_ == 0) {
      const std::string script =
          "import sqlite3, sys, time\n"
          "c = sqlite3.connect(sys.argv[1], isolation_level=None, timeout=30)\n"
          "c.execute('BEGIN IMMEDIATE')\n"
          "open(sys.argv[2], 'w').close()\n"
          "time.sleep(float(sys.argv[3]))\n"
          "c.execute('ROLLBACK')\n";
      ::execl(LIQSPH_PYTHON, LIQSPH_PYTHON, "-c", script.c_str(), db.c_str(), marker_.c_str(),
              std::to_string(seconds).c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    for (int i = 0; i < 1000 && !fs::exists(marker_); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    held_ = fs::exists(marker_);
  }
  ~LockHolder() { release(); }
  void release() {
    if (pid_ <= 0) return;
    int status = 0;
    ::waitpid(pid_, &status, 0);
    pid_ = -1;
  }
  bool held() const { return held_; }

 private:
  pid_t pid_ = -1;
  std::string marker_;
  bool held_ = false;
};

inline json long_case() {
  auto doc = tiny_case(0.6);  // 6000 steps: a few seconds on one thread
  doc["name"] = "tiny-long";
  doc["output"]["snapshot_times"] = json::array({0.0, 0.3, 0.6});
  return doc;
}

// A snapshot at every step with every field: about 60 KB each, 600 of them (~36 MB).
inline json big_output_case() {
  auto doc = tiny_case(0.06);
  doc["name"] = "tiny-big-output";
  json times = json::array();
  for (int i = 0; i <= 600; ++i) times.push_back(std::min(i * 1e-4, 0.06));
  doc["output"]["snapshot_times"] = times;
  doc["output"].erase("snapshot_fields");
  return doc;
}

inline void wait_running(const Daemon& d, const std::string& id, int min_progress) {
  for (int i = 0; i < 3000; ++i) {
    auto j = d.get("/jobs/" + id).json();
    if (j["status"] == "running" && j["progress"].get<int>() >= min_progress) return;
    ASSERT_NE(j["status"], "successful") << "finished before the fault could be applied";
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  FAIL() << "job never ran";
}

inline std::string submit(const Daemon& d, const json& doc) {
  auto r = d.post("/jobs", doc.dump());
  EXPECT_EQ(r.status, 201) << r.body;
  return r.json().value("jobID", "");
}

inline double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace svctest
