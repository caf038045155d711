#pragma once
// DiskGuard: the free space of the data folder, against the floor below which the daemon
// takes no new work. A full disk must never take the daemon down, and it must not turn a job
// into a crash loop (run, fill the disk, die, re-queue, run again). So the floor is checked
// before a worker claims a job, before a submission is stored, and by every running job at
// each progress report: a job that would take the folder below it stops and fails with the
// reason, while there is still room to record that. Reads are always served.
#include <cstdint>
#include <filesystem>
#include <string>

namespace liqsphd {

class DiskGuard {
 public:
  DiskGuard(std::filesystem::path dir, std::uint64_t min_free_bytes) : dir_(std::move(dir)), min_free_(min_free_bytes) {}

  // Bytes an unprivileged writer can still use there (statvfs f_bavail); UINT64_MAX when the
  // file system cannot say (then nothing is refused on its account).
  std::uint64_t free_bytes() const;
  std::uint64_t min_free_bytes() const { return min_free_; }
  // "" while the folder has room; otherwise why work is refused, for /health and 507s.
  std::string refusal() const;

  // A disk at 100 % leaves SQLite no room even to open the database (WAL needs its -shm
  // file), which would make a restart exit. So while the floor is set and there is room the
  // daemon keeps a small reserve file (liqsphd.reserve), and gives it up at start-up when
  // the disk is (nearly) full: the database opens, reads are served, refusals recorded.
  static constexpr std::uint64_t kReserveBytes = 4u << 20;
  void keep_reserve();     // creates it when absent and free space allows (cheap otherwise)
  bool release_reserve();  // true when it existed and was removed

 private:
  std::filesystem::path dir_;
  std::uint64_t min_free_;
};

std::string human_bytes(std::uint64_t bytes);

}  // namespace liqsphd
