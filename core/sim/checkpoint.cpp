#include "core/sim/checkpoint.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <system_error>

namespace liqsph {

using checkpoint_detail::Kind;
using checkpoint_detail::Scalar;

namespace {

constexpr char kMagic[8] = {'L', 'I', 'Q', 'S', 'P', 'H', 'C', 'K'};
constexpr char kTrailerMagic[8] = {'L', 'I', 'Q', 'S', 'P', 'H', 'E', 'N'};
constexpr std::uint32_t kByteOrderMark = 0x01020304u;
constexpr std::size_t kHeaderBytes = 16, kTrailerBytes = 24;
constexpr std::size_t kRecordHeadBytes = 24;  // after the key: kind .. payload bytes
constexpr std::size_t kMaxKey = 4096;
constexpr std::size_t kBufferBytes = 1 << 20;

std::string errno_text() { return std::error_code(errno, std::generic_category()).message(); }

std::uint64_t load64(const unsigned char* p) {
  std::uint64_t w;
  std::memcpy(&w, p, 8);
  return w;
}

std::uint64_t fmix64(std::uint64_t k) {  // MurmurHash3's finaliser (public domain)
  k ^= k >> 33;
  k *= 0xFF51AFD7ED558CCDull;
  k ^= k >> 33;
  k *= 0xC4CEB9FE1A85EC53ull;
  k ^= k >> 33;
  return k;
}

const char* kind_name(Kind k) {
  switch (k) {
    case Kind::Scalar: return "scalar";
    case Kind::String: return "string";
    case Kind::Array: return "array";
    case Kind::Bytes: return "bytes";
    case Kind::File: return "file";
  }
  return "unknown";
}

const char* scalar_name(Scalar s) {
  switch (s) {
    case Scalar::None: return "none";
    case Scalar::F64: return "float64";
    case Scalar::I64: return "int64";
    case Scalar::I32: return "int32";
    case Scalar::U32: return "uint32";
    case Scalar::U8: return "uint8";
  }
  return "unknown";
}

void fsync_directory(const std::filesystem::path& dir) {
  const int fd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;  // best effort: some file systems do not open directories
  ::fsync(fd);
  ::close(fd);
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

void CheckpointWriter::write(const void* data, std::size_t n) {
  sum_.update(data, n);
  offset_ += n;
  auto p = static_cast<const unsigned char*>(data);
  while (n > 0) {
    const std::size_t take = std::min(n, kBufferBytes - buffer_.size());
    buffer_.insert(buffer_.end(), p, p + take);
    p += take;
    n -= take;
    if (buffer_.size() == kBufferBytes) {
      // flush the full buffer
      std::size_t done = 0;
      while (done < buffer_.size()) {
        const ssize_t w = ::write(fd_, buffer_.data() + done, buffer_.size() - done);
        if (w < 0 && errno == EINTR) continue;
        if (w <= 0) fail("write failed: " + errno_text());
        done += static_cast<std::size_t>(w);
      }
      buffer_.clear();
    }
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
  std::size_t done = 0;
  while (done < buffer_.size()) {
    const ssize_t w = ::write(fd_, buffer_.data() + done, buffer_.size() - done);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) fail("write failed: " + errno_text());
    done += static_cast<std::size_t>(w);
  }
  buffer_.clear();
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

// ---------------------------------------------------------------------------------------
// CheckpointReader

CheckpointReader::CheckpointReader(std::filesystem::path path) : path_(std::move(path)) {
  fd_ = ::open(path_.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd_ < 0) fail("cannot open: " + errno_text());
  struct stat st {};
  if (::fstat(fd_, &st) != 0) fail("cannot stat: " + errno_text());
  size_ = static_cast<std::uint64_t>(st.st_size);

  unsigned char head[kHeaderBytes];
  if (size_ < kHeaderBytes) fail("not a liqsph checkpoint (only " + std::to_string(size_) + " bytes)");
  read_at(0, head, kHeaderBytes);
  if (std::memcmp(head, kMagic, 8) != 0) fail("not a liqsph checkpoint (bad magic)");
  std::uint32_t version, mark;
  std::memcpy(&version, head + 8, 4);
  std::memcpy(&mark, head + 12, 4);
  if (mark != kByteOrderMark) fail("written on a machine of another byte order");
  if (version != kCheckpointVersion)
    fail("format version " + std::to_string(version) + "; this build reads version " +
         std::to_string(kCheckpointVersion));

  if (size_ < kHeaderBytes + kTrailerBytes) fail("truncated (no trailer)");
  unsigned char trailer[kTrailerBytes];
  const std::uint64_t end = size_ - kTrailerBytes;
  read_at(end, trailer, kTrailerBytes);
  if (std::memcmp(trailer, kTrailerMagic, 8) != 0)
    fail("truncated or damaged (no trailer at the end: was it written completely?)");
  std::uint64_t records, stored;
  std::memcpy(&records, trailer + 8, 8);
  std::memcpy(&stored, trailer + 16, 8);

  Checksum64 sum;
  std::vector<unsigned char> chunk(kBufferBytes);
  for (std::uint64_t at = 0; at < end;) {
    const std::uint64_t n = std::min<std::uint64_t>(chunk.size(), end - at);
    read_at(at, chunk.data(), n);
    sum.update(chunk.data(), static_cast<std::size_t>(n));
    at += n;
  }
  if (sum.value() != stored) fail("damaged (checksum mismatch)");

  // Index the records; every length is checked against the end before it is trusted.
  std::uint64_t at = kHeaderBytes;
  for (std::uint64_t r = 0; r < records; ++r) {
    std::uint32_t key_len = 0;
    if (at + 4 > end) fail("damaged (record " + std::to_string(r) + " runs past the end)");
    read_at(at, &key_len, 4);
    if (key_len == 0 || key_len > kMaxKey || at + 4 + key_len + kRecordHeadBytes > end)
      fail("damaged (record " + std::to_string(r) + " has a bad key)");
    std::string key(key_len, '\0');
    read_at(at + 4, key.data(), key_len);
    unsigned char rh[kRecordHeadBytes];
    read_at(at + 4 + key_len, rh, kRecordHeadBytes);
    Entry e{};
    e.kind = static_cast<Kind>(rh[0]);
    e.scalar = static_cast<Scalar>(rh[1]);
    std::memcpy(&e.components, rh + 4, 4);
    std::memcpy(&e.count, rh + 8, 8);
    std::memcpy(&e.bytes, rh + 16, 8);
    e.offset = at + 4 + key_len + kRecordHeadBytes;
    if (e.bytes > end - e.offset) fail("damaged (record '" + key + "' runs past the end)");
    index_[key] = e;
    at = e.offset + e.bytes;
  }
  if (at != end) fail("damaged (bytes after the last record)");

  case_name_ = get_string("case.name");
  case_hash_ = static_cast<std::uint64_t>(get_i64("case.hash"));
  dimension_ = static_cast<int>(get_i64("case.dimension"));
}

CheckpointReader::~CheckpointReader() {
  if (fd_ >= 0) ::close(fd_);
}

void CheckpointReader::fail(const std::string& what) const {
  throw CheckpointError("checkpoint '" + path_.string() + "': " + what);
}

void CheckpointReader::require_case(const CaseSpec& spec) const {
  const std::uint64_t h = liqsph::case_hash(spec.source_json);
  if (h != case_hash_) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "was written for case '%s' (case hash %016llx), not for case '%s' (hash %016llx)",
                  case_name_.c_str(), static_cast<unsigned long long>(case_hash_), spec.name.c_str(),
                  static_cast<unsigned long long>(h));
    fail(std::string(buf) + "; a run resumes only from a checkpoint of the same case JSON");
  }
  if (dimension_ != spec.dimension) fail("dimension differs from the case");
}

void CheckpointReader::read_at(std::uint64_t offset, void* data, std::uint64_t n) const {
  auto p = static_cast<unsigned char*>(data);
  while (n > 0) {
    const ssize_t r = ::pread(fd_, p, static_cast<std::size_t>(std::min<std::uint64_t>(n, 1u << 30)),
                              static_cast<off_t>(offset));
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) fail("read failed at byte " + std::to_string(offset) + ": " + (r < 0 ? errno_text() : "end of file"));
    p += r;
    n -= static_cast<std::uint64_t>(r);
    offset += static_cast<std::uint64_t>(r);
  }
}

const CheckpointReader::Entry& CheckpointReader::entry(const std::string& key, Kind kind) const {
  const auto it = index_.find(key);
  if (it == index_.end())
    fail("has no record '" + key + "' (written by another version of the engine?)");
  if (it->second.kind != kind)
    fail("record '" + key + "' is a " + kind_name(it->second.kind) + ", expected a " + kind_name(kind));
  return it->second;
}

double CheckpointReader::get_f64(const std::string& key) const {
  const Entry& e = entry(key, Kind::Scalar);
  if (e.scalar != Scalar::F64 || e.bytes != 8) fail("record '" + key + "' is not a float64");
  double v;
  read_at(e.offset, &v, 8);
  return v;
}

std::int64_t CheckpointReader::get_i64(const std::string& key) const {
  const Entry& e = entry(key, Kind::Scalar);
  if (e.scalar != Scalar::I64 || e.bytes != 8) fail("record '" + key + "' is not an int64");
  std::int64_t v;
  read_at(e.offset, &v, 8);
  return v;
}

std::string CheckpointReader::get_string(const std::string& key) const {
  const Entry& e = entry(key, Kind::String);
  std::string s(e.bytes, '\0');
  read_at(e.offset, s.data(), e.bytes);
  return s;
}

std::vector<unsigned char> CheckpointReader::get_bytes(const std::string& key) const {
  const Entry& e = entry(key, Kind::Bytes);
  std::vector<unsigned char> b(e.bytes);
  read_at(e.offset, b.data(), e.bytes);
  return b;
}

void CheckpointReader::extract_file(const std::string& key, const std::filesystem::path& dest) const {
  const Entry& e = entry(key, Kind::File);
  std::filesystem::path tmp = dest;
  tmp += ".tmp";
  const int out = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (out < 0) fail("cannot create '" + tmp.string() + "': " + errno_text());
  std::vector<unsigned char> chunk(kBufferBytes);
  bool ok = true;
  for (std::uint64_t done = 0; ok && done < e.bytes;) {
    const std::uint64_t n = std::min<std::uint64_t>(chunk.size(), e.bytes - done);
    read_at(e.offset + done, chunk.data(), n);
    for (std::uint64_t w = 0; ok && w < n;) {
      const ssize_t r = ::write(out, chunk.data() + w, static_cast<std::size_t>(n - w));
      if (r < 0 && errno == EINTR) continue;
      ok = r > 0;
      if (ok) w += static_cast<std::uint64_t>(r);
    }
    done += n;
  }
  ok = ok && ::fsync(out) == 0;
  ok = (::close(out) == 0) && ok;
  if (!ok || std::rename(tmp.c_str(), dest.c_str()) != 0) {
    const std::string why = errno_text();
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    fail("cannot restore '" + dest.string() + "': " + why);
  }
  fsync_directory(dest.parent_path());
}

void CheckpointReader::check_array(const std::string& key, const Entry& e, Scalar scalar,
                                   std::uint32_t components, std::size_t element_size,
                                   const std::vector<std::uint64_t>& allowed_counts) const {
  if (e.scalar != scalar || e.components != components)
    fail("array '" + key + "' holds " + std::to_string(e.components) + " x " + scalar_name(e.scalar) +
         " per element, this engine expects " + std::to_string(components) + " x " + scalar_name(scalar));
  if (e.bytes != e.count * element_size)
    fail("array '" + key + "' has " + std::to_string(e.bytes) + " bytes for " + std::to_string(e.count) +
         " elements");
  if (e.count == 0 || allowed_counts.empty()) return;
  for (auto n : allowed_counts)
    if (n == e.count) return;
  fail("array '" + key + "' has " + std::to_string(e.count) + " elements, expected " +
       std::to_string(allowed_counts.front()));
}

}  // namespace liqsph
