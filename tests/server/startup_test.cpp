// Honest start-up (issue 8 section 5): the daemon starts only on a state it can trust, and a
// refusal names the real cause, with exit code 4 (main.cpp): job folders whose database is
// gone or empty, a damaged database, a read-only data folder (not "in use by another
// liqsphd", which stays exit code 3).
#include <gtest/gtest.h>
#include <sys/mount.h>

#include "daemon.hpp"

using namespace svctest;
using nlohmann::json;

namespace {

// A data folder holding one finished job, the daemon stopped cleanly (WAL checkpointed).
fs::path folder_with_one_job(const std::string& tag) {
  auto root = make_temp_dir(tag);
  Daemon d(root);
  auto r = d.post("/jobs", tiny_case(0.02).dump());
  EXPECT_EQ(r.status, 201);
  EXPECT_EQ(d.wait_done(r.json()["jobID"])["status"], "successful");
  EXPECT_EQ(d.terminate(), 0);
  return root;
}

// Runs liqsphd on the folder as an operator would, expecting it to refuse: its exit code
// (124 from `timeout` if it started serving instead) and what it printed.
int exit_code_of_refusal(const fs::path& root, std::string& log) {
  const auto out = root / "refusal.log";
  const std::string cmd = "timeout 20 '" + std::string(LIQSPHD_BIN) + "' --port 0 --data-dir '" +
                          (root / "var").string() + "' --cores 1 > '" + out.string() + "' 2>&1";
  const int status = std::system(cmd.c_str());
  log = read_text(out);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(Startup, ZeroByteDatabaseWithJobFoldersIsRefused) {
  auto root = folder_with_one_job("zero");
  const auto db = root / "var" / "liqsphd.sqlite";
  fs::resize_file(db, 0);
  fs::remove(root / "var" / "liqsphd.sqlite-wal");
  fs::remove(root / "var" / "liqsphd.sqlite-shm");
  std::string log;
  ASSERT_EQ(exit_code_of_refusal(root, log), 4) << log;
  EXPECT_NE(log.find("1 job folder(s)"), std::string::npos) << log;
  EXPECT_NE(log.find("zero bytes"), std::string::npos) << log;
  // Nothing was touched: the job's folder is still there for a restore.
  EXPECT_EQ(std::distance(fs::directory_iterator(root / "var" / "jobs"), fs::directory_iterator()), 1);
  fs::remove(db);
  ASSERT_EQ(exit_code_of_refusal(root, log), 4) << log;
  EXPECT_NE(log.find("missing"), std::string::npos) << log;
  fs::remove_all(root);
}

TEST(Startup, DamagedDatabaseIsRefusedNotServedAsHealthy) {
  auto root = folder_with_one_job("damaged");
  const auto db = root / "var" / "liqsphd.sqlite";
  // Scribble over every page but the first (the header stays valid, so only an integrity
  // check can tell).
  const auto size = fs::file_size(db);
  ASSERT_GT(size, 8192u);
  {
    std::fstream f(db, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(4096);
    const std::string junk(size - 4096, '\xa5');
    f.write(junk.data(), static_cast<std::streamsize>(junk.size()));
  }
  std::string log;
  ASSERT_EQ(exit_code_of_refusal(root, log), 4) << log;
  EXPECT_NE(log.find("damaged"), std::string::npos) << log;
  fs::remove_all(root);
}

TEST(Startup, ReadOnlyDataFolderSaysReadOnly) {
  auto root = make_temp_dir("rofs");
  const auto var = root / "var";
  fs::create_directories(var);
  if (::mount("tmpfs", var.c_str(), "tmpfs", MS_RDONLY, "size=1m") != 0)
    GTEST_SKIP() << "cannot mount a read-only tmpfs here (needs root)";
  std::string log;
  const int code = exit_code_of_refusal(root, log);
  ::umount2(var.c_str(), MNT_DETACH);
  ASSERT_EQ(code, 4) << log;
  EXPECT_NE(log.find("read-only file system"), std::string::npos) << log;
  EXPECT_EQ(log.find("in use by another"), std::string::npos) << log;
  fs::remove_all(root);
}

TEST(Startup, OrphanJobFoldersAreReportedNotHidden) {
  // An older backup restored: the database holds jobs, but not every folder's.
  auto root = folder_with_one_job("orphan");
  std::string orphan;
  {
    Daemon d(root);
    auto r = d.post("/jobs", tiny_case(0.02).dump());
    orphan = r.json()["jobID"];
    ASSERT_EQ(d.wait_done(orphan)["status"], "successful");
    EXPECT_EQ(d.terminate(), 0);
  }
  const std::string sql = "import sqlite3, sys\nc = sqlite3.connect(sys.argv[1])\n"
                          "for t in ('events', 'history'): c.execute('DELETE FROM ' + t + ' WHERE job_id = ?', (sys.argv[2],))\n"
                          "c.execute('DELETE FROM jobs WHERE id = ?', (sys.argv[2],))\nc.commit()\n";
  write_text(root / "forget.py", sql);
  ASSERT_EQ(std::system((std::string(LIQSPH_PYTHON) + " '" + (root / "forget.py").string() + "' '" +
                         (root / "var" / "liqsphd.sqlite").string() + "' " + orphan)
                            .c_str()),
            0);
  Daemon d(root);
  auto h = d.get("/health").json();
  EXPECT_EQ(h["status"], "degraded") << h.dump();
  EXPECT_NE(h["reasons"].dump().find("1 job folder(s)"), std::string::npos) << h.dump();
  EXPECT_NE(d.log().find("have no job in the database"), std::string::npos);
  EXPECT_TRUE(fs::exists(root / "var" / "jobs" / orphan)) << "reported, not removed";
  EXPECT_EQ(d.terminate(), 0);
  fs::remove_all(root);
}

TEST(Startup, SecondDaemonOnTheSameFolderIsToldItIsInUse) {
  auto root = make_temp_dir("inuse");
  Daemon first(root);
  std::string log;
  ASSERT_EQ(exit_code_of_refusal(root, log), 3) << log;
  EXPECT_NE(log.find("in use by another liqsphd"), std::string::npos) << log;
  EXPECT_EQ(first.get("/health").json()["database"]["state"], "ok");
  EXPECT_EQ(first.terminate(), 0);
  fs::remove_all(root);
}

}  // namespace
