#include "server/disk_guard.hpp"

#include <fcntl.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <limits>

namespace liqsphd {

std::uint64_t DiskGuard::free_bytes() const {
  struct statvfs st {};
  if (::statvfs(dir_.c_str(), &st) != 0) return std::numeric_limits<std::uint64_t>::max();
  return static_cast<std::uint64_t>(st.f_bavail) * static_cast<std::uint64_t>(st.f_frsize);
}

std::string DiskGuard::refusal() const {
  // Not writable (a chmod, an operator's mistake): every job would fail in its set-up.
  // (A missing jobs/ is no refusal: a run creates it with its own folder.)
  if (::access((dir_ / "jobs").c_str(), W_OK) != 0 && errno != ENOENT)
    return "no permission to write " + (dir_ / "jobs").string() + "; no new work is taken until it is writable";
  if (min_free_ == 0) return "";
  const auto free = free_bytes();
  if (free >= min_free_) return "";
  return "the data folder has " + human_bytes(free) + " free, below min-free-bytes = " + human_bytes(min_free_) +
         "; no new work is taken until space is freed";
}

void DiskGuard::keep_reserve() {
  if (min_free_ == 0) return;
  const auto path = dir_ / "liqsphd.reserve";
  std::error_code ec;
  if (std::filesystem::exists(path, ec) || free_bytes() < min_free_ + 2 * kReserveBytes) return;
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC, 0600);
  if (fd < 0) return;
  const bool ok = ::posix_fallocate(fd, 0, static_cast<off_t>(kReserveBytes)) == 0;
  ::close(fd);
  if (!ok) std::filesystem::remove(path, ec);
}

bool DiskGuard::release_reserve() {
  std::error_code ec;
  return std::filesystem::remove(dir_ / "liqsphd.reserve", ec);
}

std::string human_bytes(std::uint64_t b) {
  char buf[64];
  if (b >= (1ull << 30)) std::snprintf(buf, sizeof buf, "%.1f GiB", static_cast<double>(b) / (1ull << 30));
  else if (b >= (1ull << 20)) std::snprintf(buf, sizeof buf, "%.1f MiB", static_cast<double>(b) / (1ull << 20));
  else std::snprintf(buf, sizeof buf, "%llu bytes", static_cast<unsigned long long>(b));
  return buf;
}

}  // namespace liqsphd
