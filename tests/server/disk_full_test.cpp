// The daemon on a full disk (issue 8 section 1): a tmpfs of a few MiB is the data folder.
// A run that fills it fails with the reason and frees its space; the free-space floor stops
// a run before the disk fills; a daemon started on a disk full to the last byte serves
// reads and says why it refuses work. Where tmpfs cannot be mounted (not root) the tests
// that need ENOSPC are skipped with the reason, and the start-up test falls back to a floor
// above the real disk's free space.
#include "fault_helpers.hpp"

using namespace svctest;
using nlohmann::json;

namespace {

TEST(DiskFull, RunThatFillsItFailsAndTheDaemonGoesOn) {
  auto root = make_temp_dir("enospc");
  Tmpfs disk(root / "var", 16 << 20);
  if (!disk.ok()) GTEST_SKIP() << "cannot mount a tmpfs here (" << disk.why() << "): the floor tests cover the rest";
  Daemon d(root, {"--min-free-bytes", "0"});  // no floor: the run really meets ENOSPC
  const auto a = submit(d, tiny_case(0.02));
  ASSERT_EQ(d.wait_done(a)["status"], "successful");
  const auto h5 = d.get("/jobs/" + a + "/results/results.h5").body;
  const auto b = submit(d, big_output_case());
  auto done = d.wait_done(b, 120);
  EXPECT_EQ(done["status"], "failed");
  EXPECT_NE(done.dump().find("disk full"), std::string::npos) << done.dump();
  EXPECT_TRUE(d.alive()) << d.log();
  EXPECT_FALSE(fs::exists(d.data_dir() / "jobs" / b)) << "its partial results free the space";
  // Reads of what was stored before are intact, and work goes on.
  EXPECT_EQ(d.get("/jobs/" + a + "/results/results.h5").body, h5);
  const auto c = submit(d, tiny_case(0.02));
  EXPECT_EQ(d.wait_done(c)["status"], "successful");
  // Not re-queued on restart either: a failed job stays failed.
  EXPECT_EQ(d.terminate(), 0);
  d.start();
  EXPECT_EQ(d.get("/jobs/" + b).json()["status"], "failed");
  EXPECT_EQ(d.get("/jobs/" + b).json()["attempts"], 1);
  EXPECT_EQ(d.terminate(), 0);
  disk.unmount();
  fs::remove_all(root);
}

TEST(DiskFull, FreeSpaceFloorStopsTheJobBeforeTheDiskFills) {
  auto root = make_temp_dir("floor");
  Tmpfs disk(root / "var", 40 << 20);
  if (!disk.ok()) GTEST_SKIP() << "cannot mount a tmpfs here (" << disk.why() << ")";
  Daemon d(root, {"--min-free-bytes", std::to_string(24 << 20)});
  const auto b = submit(d, big_output_case());
  auto done = d.wait_done(b, 120);
  EXPECT_EQ(done["status"], "failed");
  EXPECT_NE(done.dump().find("min-free-bytes"), std::string::npos) << done.dump();
  EXPECT_EQ(done["attempts"], 1);
  EXPECT_TRUE(d.alive());
  // The space came back with its results: the next job runs.
  EXPECT_GE(free_bytes(d.data_dir()), std::uint64_t{24} << 20);
  const auto c = submit(d, tiny_case(0.02));
  EXPECT_EQ(d.wait_done(c)["status"], "successful");
  EXPECT_EQ(d.terminate(), 0);
  disk.unmount();
  fs::remove_all(root);
}

TEST(DiskFull, StartUpOnAFullDiskServesReadsAndSaysWhyItRefusesWork) {
  auto root = make_temp_dir("fullstart");
  Tmpfs disk(root / "var", 32 << 20);
  const std::uint64_t floor = 8 << 20;
  std::vector<std::string> flags{"--min-free-bytes", std::to_string(floor)};
  std::string a;
  {
    Daemon d(root, flags);
    a = submit(d, tiny_case(0.02));
    ASSERT_EQ(d.wait_done(a)["status"], "successful");
    EXPECT_EQ(d.terminate(), 0);
  }
  const auto filler = root / "var" / "filler";
  if (disk.ok()) {
    // Fill it to the last byte: even SQLite's -shm file has no room.
    EXPECT_TRUE(fs::exists(root / "var" / "liqsphd.reserve"));
    std::ofstream out(filler, std::ios::binary);
    const std::string block(64 << 10, 'f');
    while (out.write(block.data(), block.size())) {
    }
    EXPECT_LT(free_bytes(root / "var"), std::uint64_t{64} << 10);
  } else {
    // Fallback without tmpfs: a floor above what the real disk has free.
    flags = {"--min-free-bytes", std::to_string(free_bytes(root) + (std::uint64_t{1} << 40))};
  }
  Daemon d(root, flags);
  EXPECT_TRUE(d.alive());
  auto h = d.get("/health");
  EXPECT_EQ(h.status, 200);
  auto hj = h.json();
  EXPECT_EQ(hj["status"], "degraded");
  EXPECT_EQ(hj["accepting_jobs"], false);
  ASSERT_FALSE(hj["reasons"].empty());
  EXPECT_NE(hj["reasons"][0].get<std::string>().find("min-free-bytes"), std::string::npos) << hj.dump();
  EXPECT_EQ(d.get("/jobs/" + a).json()["status"], "successful");
  auto r = d.post("/jobs", tiny_case(0.02).dump());
  EXPECT_EQ(r.status, 507) << r.body;
  EXPECT_EQ(r.json()["type"], "/problems/insufficient-storage");
  EXPECT_NE(r.json()["detail"].get<std::string>().find("min-free-bytes"), std::string::npos);
  EXPECT_EQ(d.get("/jobs").json()["jobs"].size(), 1u);
  if (disk.ok()) {
    fs::remove(filler);
    EXPECT_EQ(d.get("/health").json()["accepting_jobs"], true);
    const auto c = submit(d, tiny_case(0.02));
    EXPECT_EQ(d.wait_done(c)["status"], "successful");
  }
  EXPECT_EQ(d.terminate(), 0);
  disk.unmount();
  fs::remove_all(root);
}

}  // namespace
