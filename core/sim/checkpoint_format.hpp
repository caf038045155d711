#pragma once
// Internal to core/sim/checkpoint*.cpp: the file's fixed bytes and small POSIX helpers.
#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <system_error>

namespace liqsph::checkpoint_detail {

inline constexpr char kMagic[8] = {'L', 'I', 'Q', 'S', 'P', 'H', 'C', 'K'};
inline constexpr char kTrailerMagic[8] = {'L', 'I', 'Q', 'S', 'P', 'H', 'E', 'N'};
inline constexpr std::uint32_t kByteOrderMark = 0x01020304u;
inline constexpr std::size_t kHeaderBytes = 16, kTrailerBytes = 24;
inline constexpr std::size_t kRecordHeadBytes = 24;  // after the key: kind .. payload bytes
inline constexpr std::size_t kMaxKey = 4096;
inline constexpr std::size_t kBufferBytes = 1 << 20;

inline std::string errno_text() { return std::error_code(errno, std::generic_category()).message(); }

inline std::uint64_t load64(const unsigned char* p) {
  std::uint64_t w;
  std::memcpy(&w, p, 8);
  return w;
}

// Makes a rename durable (the directory entry), best effort: some file systems do not
// open directories.
inline void fsync_directory(const std::filesystem::path& dir) {
  const int fd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

}  // namespace liqsph::checkpoint_detail
