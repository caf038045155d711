// CheckpointReader: verifies a checkpoint file whole, then reads its records by offset.
#include <sys/stat.h>

#include <algorithm>
#include <cstdio>

#include "core/sim/checkpoint.hpp"
#include "core/sim/checkpoint_format.hpp"

namespace liqsph {

using namespace checkpoint_detail;

namespace {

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

}  // namespace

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
    char hashes[96];
    std::snprintf(hashes, sizeof hashes, "case hash %016llx there, %016llx here",
                  static_cast<unsigned long long>(case_hash_), static_cast<unsigned long long>(h));
    // the same name with other JSON (an edited member) is named once, as another version
    const std::string which =
        case_name_ == spec.name
            ? "was written for another version of case '" + case_name_ + "' (its JSON text differs, and a change of " +
                  "layout alone counts: " + hashes + ")"
            : "was written for case '" + case_name_ + "', not for case '" + spec.name + "' (" + hashes + ")";
    fail(which +
         "; a run resumes only from a checkpoint of the same case JSON: restore that JSON, or start the "
         "run again without the checkpoint");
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
