// Checksum64 and CheckpointWriter (the reader is in checkpoint_reader.cpp).
#include "core/sim/checkpoint.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>

#include "core/sim/checkpoint_format.hpp"

namespace liqsph {

using namespace checkpoint_detail;

namespace {

std::uint64_t fmix64(std::uint64_t k) {  // MurmurHash3's finaliser (public domain)
  k ^= k >> 33;
  k *= 0xFF51AFD7ED558CCDull;
  k ^= k >> 33;
  k *= 0xC4CEB9FE1A85EC53ull;
  k ^= k >> 33;
  return k;
}

}  // namespace

// ---------------------------------------------------------------------------------------
// Checksum64

void Checksum64::mix(std::uint64_t w) {
  h_ ^= w * 0x87C37B91114253D5ull;
  h_ = (h_ << 31) | (h_ >> 33);
  h_ = h_ * 5 + 0x52DCE729ull;
}

void Checksum64::update(const void* data, std::size_t n) {
  auto p = static_cast<const unsigned char*>(data);
  length_ += n;
  if (carried_ > 0) {
    while (carried_ < 8 && n > 0) {
      carry_[carried_++] = *p++;
      --n;
    }
    if (carried_ < 8) return;
    mix(load64(carry_));
    carried_ = 0;
  }
  for (; n >= 8; p += 8, n -= 8) mix(load64(p));
  std::memcpy(carry_, p, n);
  carried_ = n;
}

std::uint64_t Checksum64::value() const {
  Checksum64 c = *this;
  if (c.carried_ > 0) {
    unsigned char tail[8] = {};
    std::memcpy(tail, c.carry_, c.carried_);
    c.mix(load64(tail));
  }
  return fmix64(c.h_ ^ c.length_);
}

std::uint64_t case_hash(const std::string& case_json) {
  Checksum64 c;
  c.update(case_json.data(), case_json.size());
  return c.value();
}

// ---------------------------------------------------------------------------------------
// CheckpointWriter

CheckpointWriter::CheckpointWriter(std::filesystem::path path, const CaseSpec& spec)
    : path_(std::move(path)) {
  if (path_.empty()) throw CheckpointError("checkpoint: no file name given");
  tmp_ = path_;
  tmp_ += ".tmp";
  std::error_code ec;
  if (path_.has_parent_path()) std::filesystem::create_directories(path_.parent_path(), ec);
  fd_ = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) fail("cannot create: " + errno_text());
  buffer_.reserve(kBufferBytes);
  write(kMagic, sizeof kMagic);
  const std::uint32_t version = kCheckpointVersion, mark = kByteOrderMark;
  write(&version, 4);
  write(&mark, 4);
  put("case.name", spec.name);
  put("case.hash", static_cast<std::int64_t>(case_hash(spec.source_json)));
  put("case.dimension", static_cast<std::int64_t>(spec.dimension));
}

CheckpointWriter::~CheckpointWriter() {
  if (fd_ >= 0) ::close(fd_);
  if (!committed_) {
    std::error_code ec;
    std::filesystem::remove(tmp_, ec);
  }
}

void CheckpointWriter::fail(const std::string& what) const {
  throw CheckpointError("checkpoint '" + path_.string() + "': " + what);
}

void CheckpointWriter::flush_buffer() {
  std::size_t done = 0;
  while (done < buffer_.size()) {
    const ssize_t w = ::write(fd_, buffer_.data() + done, buffer_.size() - done);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) fail("write failed: " + errno_text());
    done += static_cast<std::size_t>(w);
  }
  buffer_.clear();
}

void CheckpointWriter::write(const void* data, std::size_t n) {
  sum_.update(data, n);
  offset_ += n;
  auto p = static_cast<const unsigned char*>(data);
  while (n > 0) {
    const std::size_t take = std::min(n, kBufferBytes - buffer_.size());
    buffer_.insert(buffer_.end(), p, p + take);
    p += take;
    n -= take;
    if (buffer_.size() == kBufferBytes) flush_buffer();
  }
}

void CheckpointWriter::write_record_head(const std::string& key, Kind kind, Scalar scalar,
                                         std::uint32_t components, std::uint64_t count,
                                         std::uint64_t bytes) {
  if (committed_ || fd_ < 0) fail("record '" + key + "' after commit()");
  if (key.empty() || key.size() > kMaxKey) fail("bad record key '" + key + "'");
  const auto key_len = static_cast<std::uint32_t>(key.size());
  write(&key_len, 4);
  write(key.data(), key.size());
  const std::uint8_t k = static_cast<std::uint8_t>(kind), s = static_cast<std::uint8_t>(scalar);
  const std::uint16_t zero = 0;
  write(&k, 1);
  write(&s, 1);
  write(&zero, 2);
  write(&components, 4);
  write(&count, 8);
  write(&bytes, 8);
  ++records_;
}

void CheckpointWriter::put_raw(const std::string& key, Kind kind, Scalar scalar,
                               std::uint32_t components, std::uint64_t count, const void* data,
                               std::uint64_t bytes) {
  write_record_head(key, kind, scalar, components, count, bytes);
  if (bytes > 0) write(data, static_cast<std::size_t>(bytes));
}

void CheckpointWriter::put(const std::string& key, double value) {
  put_raw(key, Kind::Scalar, Scalar::F64, 1, 1, &value, 8);
}
void CheckpointWriter::put(const std::string& key, std::int64_t value) {
  put_raw(key, Kind::Scalar, Scalar::I64, 1, 1, &value, 8);
}
void CheckpointWriter::put(const std::string& key, const std::string& value) {
  put_raw(key, Kind::String, Scalar::U8, 1, value.size(), value.data(), value.size());
}
void CheckpointWriter::put_bytes(const std::string& key, const void* data, std::size_t bytes) {
  put_raw(key, Kind::Bytes, Scalar::U8, 1, bytes, data, bytes);
}

void CheckpointWriter::put_file(const std::string& key, const std::filesystem::path& source) {
  const int in = ::open(source.c_str(), O_RDONLY | O_CLOEXEC);
  if (in < 0) fail("cannot open '" + source.string() + "' to copy it in: " + errno_text());
  struct stat st {};
  if (::fstat(in, &st) != 0) {
    ::close(in);
    fail("cannot stat '" + source.string() + "': " + errno_text());
  }
  const auto size = static_cast<std::uint64_t>(st.st_size);
  write_record_head(key, Kind::File, Scalar::U8, 1, size, size);
  std::vector<unsigned char> chunk(kBufferBytes);
  std::uint64_t left = size;
  while (left > 0) {
    const ssize_t r = ::read(in, chunk.data(), std::min<std::uint64_t>(left, chunk.size()));
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) {
      ::close(in);
      std::string what = source.string();
      what += " shrank or failed while being copied in";
      fail(what);
    }
    write(chunk.data(), static_cast<std::size_t>(r));
    left -= static_cast<std::uint64_t>(r);
  }
  ::close(in);
}

void CheckpointWriter::commit() {
  if (committed_ || fd_ < 0) fail("commit() called twice");
  const std::uint64_t checksum = sum_.value();
  const std::uint64_t records = records_;
  // The trailer is not part of its own checksum.
  buffer_.insert(buffer_.end(), kTrailerMagic, kTrailerMagic + 8);
  const auto* r = reinterpret_cast<const unsigned char*>(&records);
  buffer_.insert(buffer_.end(), r, r + 8);
  const auto* c = reinterpret_cast<const unsigned char*>(&checksum);
  buffer_.insert(buffer_.end(), c, c + 8);
  offset_ += kTrailerBytes;
  flush_buffer();
  // Data on disk before the name points at it (rename(2) is atomic, but only fsync makes
  // the bytes durable), then the directory entry itself.
  if (::fsync(fd_) != 0) fail("fsync failed: " + errno_text());
  if (::close(fd_) != 0) {
    fd_ = -1;
    fail("close failed: " + errno_text());
  }
  fd_ = -1;
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0) fail("rename from .tmp failed: " + errno_text());
  committed_ = true;
  fsync_directory(path_.parent_path());
}

}  // namespace liqsph
