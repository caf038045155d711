#pragma once
// Checkpoint files: the whole state of a run at one step, so that it can go on after a
// suspend, a SIGTERM drain or a crash, bit for bit as if it had never stopped.
// Scheme and API: core/sim/CHECKPOINTS.md.
//
// A checkpoint is a flat list of named records after a fixed header and before a trailer
// that holds a checksum of everything before it:
//   header   "LIQSPHCK" | u32 format version | u32 byte-order mark 0x01020304
//   record*  u32 key length | key | u8 kind | u8 scalar | u16 0 | u32 components |
//            u64 count | u64 payload bytes | payload
//   trailer  "LIQSPHEN" | u64 record count | u64 checksum of all bytes before the trailer
// Numbers are in the writing machine's byte order; the mark refuses another order.
// The writer streams into `<path>.tmp`, fsyncs it, renames it over `<path>` and fsyncs
// the directory (POSIX rename is atomic), so `<path>` is always a whole checkpoint: the
// previous one or the new one, never a torn mix.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include <Eigen/Core>

#include "core/case_spec.hpp"

namespace liqsph {

// A checkpoint that cannot be written, read or used for this case. what() names the file.
class CheckpointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// 2: the JSON defaults changed (smoothing ratio, artificial viscosity, settling, LJ
// cut-off), so a version-1 checkpoint of a case that relied on them is not its state
inline constexpr std::uint32_t kCheckpointVersion = 2;

// 64-bit checksum used for the case text and the file's integrity (word-wise
// multiply-rotate with MurmurHash3's 64-bit finaliser). It detects truncation and
// accidental corruption; it is not a cryptographic hash.
class Checksum64 {
 public:
  void update(const void* data, std::size_t n);
  std::uint64_t value() const;

 private:
  std::uint64_t h_ = 0x9E3779B97F4A7C15ull, length_ = 0;
  unsigned char carry_[8] = {};
  std::size_t carried_ = 0;
  void mix(std::uint64_t word);
};

// The hash by which a checkpoint names its case: the case JSON exactly as submitted.
std::uint64_t case_hash(const std::string& case_json);

namespace checkpoint_detail {
enum class Kind : std::uint8_t { Scalar = 1, String = 2, Array = 3, Bytes = 4, File = 5 };
enum class Scalar : std::uint8_t { None = 0, F64 = 1, I64 = 2, I32 = 3, U32 = 4, U8 = 5 };

template <class S>
constexpr Scalar scalar_of() {
  if constexpr (std::is_same_v<S, double>) return Scalar::F64;
  else if constexpr (std::is_same_v<S, std::int64_t>) return Scalar::I64;
  else if constexpr (std::is_same_v<S, std::int32_t>) return Scalar::I32;
  else if constexpr (std::is_same_v<S, std::uint32_t>) return Scalar::U32;
  else if constexpr (std::is_same_v<S, std::uint8_t>) return Scalar::U8;
  else static_assert(sizeof(S) == 0, "add this scalar type to checkpoint_detail::Scalar");
}

// Element layout of a per-particle array: scalar type and components per element.
template <class T>
struct Element {
  static_assert(std::is_trivially_copyable_v<T>);
  using S = typename std::conditional_t<std::is_enum_v<T>, std::underlying_type<T>, std::type_identity<T>>::type;
  static constexpr Scalar scalar = scalar_of<S>();
  static constexpr std::uint32_t components = 1;
};
template <class Sc, int R, int C, int O, int MR, int MC>
struct Element<Eigen::Matrix<Sc, R, C, O, MR, MC>> {
  static_assert(R > 0 && C > 0, "only fixed-size Eigen types are stored raw");
  using S = Sc;
  static constexpr Scalar scalar = scalar_of<Sc>();
  static constexpr std::uint32_t components = static_cast<std::uint32_t>(R * C);
};
}  // namespace checkpoint_detail

class CheckpointWriter {
 public:
  // Starts `<path>.tmp` and records the case (name, hash, dimension). Throws CheckpointError.
  CheckpointWriter(std::filesystem::path path, const CaseSpec& spec);
  // Without commit() (an exception on the way): removes the temporary file; `path` keeps
  // the previous checkpoint.
  ~CheckpointWriter();
  CheckpointWriter(const CheckpointWriter&) = delete;
  CheckpointWriter& operator=(const CheckpointWriter&) = delete;

  void put(const std::string& key, double value);
  void put(const std::string& key, std::int64_t value);
  void put(const std::string& key, const std::string& value);
  void put_bytes(const std::string& key, const void* data, std::size_t bytes);
  // Copies the whole of the file at `source` into the checkpoint (streamed, not loaded).
  void put_file(const std::string& key, const std::filesystem::path& source);

  // A vector of plain elements (numbers, enums, fixed-size Eigen vectors and matrices),
  // stored raw with its element type and count, checked again on read.
  template <class T>
  void put_array(const std::string& key, const std::vector<T>& values) {
    using E = checkpoint_detail::Element<T>;
    // Eigen's fixed-size matrices are plain arrays of scalars (no padding: checked here),
    // so their bytes are their values.
    static_assert(sizeof(T) == E::components * sizeof(typename E::S), "elements must be packed");
    put_raw(key, checkpoint_detail::Kind::Array, E::scalar, E::components, values.size(),
            values.data(), values.size() * sizeof(T));
  }

  // Writes the trailer, fsyncs, renames over `path` and fsyncs the directory.
  void commit();
  std::uint64_t bytes_written() const { return offset_; }
  const std::filesystem::path& path() const { return path_; }

 private:
  void put_raw(const std::string& key, checkpoint_detail::Kind kind, checkpoint_detail::Scalar scalar,
               std::uint32_t components, std::uint64_t count, const void* data, std::uint64_t bytes);
  void write_record_head(const std::string& key, checkpoint_detail::Kind kind,
                         checkpoint_detail::Scalar scalar, std::uint32_t components,
                         std::uint64_t count, std::uint64_t bytes);
  void write(const void* data, std::size_t n);
  void flush_buffer();  // writes all of buffer_ to the file (retrying short writes), empties it
  [[noreturn]] void fail(const std::string& what) const;

  std::filesystem::path path_, tmp_;
  int fd_ = -1;
  Checksum64 sum_;
  std::uint64_t offset_ = 0, records_ = 0;
  std::vector<unsigned char> buffer_;
  bool committed_ = false;
};

class CheckpointReader {
 public:
  // Opens and verifies the file: magic, version, byte order, trailer and checksum.
  // Throws CheckpointError saying which (a truncated file fails its trailer or checksum).
  explicit CheckpointReader(std::filesystem::path path);
  ~CheckpointReader();
  CheckpointReader(const CheckpointReader&) = delete;
  CheckpointReader& operator=(const CheckpointReader&) = delete;

  // Throws CheckpointError unless the checkpoint was written for this very case.
  void require_case(const CaseSpec& spec) const;

  const std::filesystem::path& path() const { return path_; }
  const std::string& case_name() const { return case_name_; }
  std::uint64_t case_hash() const { return case_hash_; }
  int dimension() const { return dimension_; }
  std::uint64_t size_bytes() const { return size_; }

  bool has(const std::string& key) const { return index_.count(key) != 0; }
  double get_f64(const std::string& key) const;
  std::int64_t get_i64(const std::string& key) const;
  std::string get_string(const std::string& key) const;
  std::vector<unsigned char> get_bytes(const std::string& key) const;
  // Writes the file stored under `key` to `dest` (through `<dest>.tmp`, fsync, rename).
  void extract_file(const std::string& key, const std::filesystem::path& dest) const;

  // Reads an array written by put_array; refuses another element type. `values` takes
  // the stored count, which must be 0 or one of `allowed_counts` when that is not empty.
  template <class T>
  void get_array(const std::string& key, std::vector<T>& values,
                 const std::vector<std::uint64_t>& allowed_counts = {}) const {
    using E = checkpoint_detail::Element<T>;
    const Entry& e = entry(key, checkpoint_detail::Kind::Array);
    check_array(key, e, E::scalar, E::components, sizeof(T), allowed_counts);
    values.resize(e.count);
    read_at(e.offset, values.data(), e.bytes);
  }

 private:
  struct Entry {
    checkpoint_detail::Kind kind;
    checkpoint_detail::Scalar scalar;
    std::uint32_t components;
    std::uint64_t count, offset, bytes;
  };
  const Entry& entry(const std::string& key, checkpoint_detail::Kind kind) const;
  void check_array(const std::string& key, const Entry& e, checkpoint_detail::Scalar scalar,
                   std::uint32_t components, std::size_t element_size,
                   const std::vector<std::uint64_t>& allowed_counts) const;
  void read_at(std::uint64_t offset, void* data, std::uint64_t n) const;
  [[noreturn]] void fail(const std::string& what) const;

  std::filesystem::path path_;
  int fd_ = -1;
  std::uint64_t size_ = 0;
  std::map<std::string, Entry> index_;
  std::string case_name_;
  std::uint64_t case_hash_ = 0;
  int dimension_ = 0;
};

}  // namespace liqsph
