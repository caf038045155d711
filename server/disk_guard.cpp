#include "server/disk_guard.hpp"

#include <sys/statvfs.h>

#include <cstdio>
#include <limits>

namespace liqsphd {

std::uint64_t DiskGuard::free_bytes() const {
  struct statvfs st {};
  if (::statvfs(dir_.c_str(), &st) != 0) return std::numeric_limits<std::uint64_t>::max();
  return static_cast<std::uint64_t>(st.f_bavail) * static_cast<std::uint64_t>(st.f_frsize);
}

std::string DiskGuard::refusal() const {
  if (min_free_ == 0) return "";
  const auto free = free_bytes();
  if (free >= min_free_) return "";
  return "the data folder has " + human_bytes(free) + " free, below min-free-bytes = " + human_bytes(min_free_) +
         "; no new work is taken until space is freed";
}

std::string human_bytes(std::uint64_t b) {
  char buf[64];
  if (b >= (1ull << 30)) std::snprintf(buf, sizeof buf, "%.1f GiB", static_cast<double>(b) / (1ull << 30));
  else if (b >= (1ull << 20)) std::snprintf(buf, sizeof buf, "%.1f MiB", static_cast<double>(b) / (1ull << 20));
  else std::snprintf(buf, sizeof buf, "%llu bytes", static_cast<unsigned long long>(b));
  return buf;
}

}  // namespace liqsphd
