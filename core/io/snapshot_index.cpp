#include "core/io/snapshot_index.hpp"

#include <cstdint>
#include <cstring>

#include "core/io/io_error.hpp"

namespace liqsph::io {

namespace {

class Bytes {
 public:
  void u64(std::uint64_t v) { raw(&v, 8); }
  void f64(double v) { raw(&v, 8); }
  void str(const std::string& s) {
    u64(s.size());
    raw(s.data(), s.size());
  }
  const std::vector<unsigned char>& data() const { return data_; }

 private:
  void raw(const void* p, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    data_.insert(data_.end(), b, b + n);
  }
  std::vector<unsigned char> data_;
};

class BytesIn {
 public:
  BytesIn(const std::vector<unsigned char>& d, const std::string& file) : d_(d), file_(file) {}
  std::uint64_t u64() {
    std::uint64_t v;
    raw(&v, 8);
    return v;
  }
  double f64() {
    double v;
    raw(&v, 8);
    return v;
  }
  std::string str() {
    const std::uint64_t n = u64();
    if (n > d_.size() - at_) bad();
    std::string s(reinterpret_cast<const char*>(d_.data() + at_), n);
    at_ += n;
    return s;
  }
  bool done() const { return at_ == d_.size(); }

 private:
  [[noreturn]] void bad() const { throw IoError(file_, "resume", "the checkpoint's snapshot index is damaged"); }
  void raw(void* p, std::size_t n) {
    if (n > d_.size() - at_) bad();
    std::memcpy(p, d_.data() + at_, n);
    at_ += n;
  }
  const std::vector<unsigned char>& d_;
  const std::string& file_;
  std::size_t at_ = 0;
};

}  // namespace

std::vector<unsigned char> encode_snapshots(const std::vector<XdmfSnapshot>& snaps) {
  Bytes b;
  b.u64(snaps.size());
  for (const XdmfSnapshot& s : snaps) {
    b.str(s.group);
    b.f64(s.time);
    b.u64(static_cast<std::uint64_t>(s.step));
    b.u64(s.count);
    b.u64(s.fields.size());
    for (const auto& f : s.fields) {
      b.str(f.name);
      b.u64(static_cast<std::uint64_t>(f.components));
    }
  }
  return b.data();
}

std::vector<XdmfSnapshot> decode_snapshots(const std::vector<unsigned char>& bytes, const std::string& file) {
  BytesIn in(bytes, file);
  const std::uint64_t n = in.u64();
  if (n > bytes.size()) throw IoError(file, "resume", "the checkpoint's snapshot index is damaged");
  std::vector<XdmfSnapshot> snaps;
  for (std::uint64_t k = 0; k < n; ++k) {
    XdmfSnapshot s;
    s.group = in.str();
    s.time = in.f64();
    s.step = static_cast<long>(in.u64());
    s.count = in.u64();
    const std::uint64_t fields = in.u64();
    if (fields > bytes.size()) throw IoError(file, "resume", "the checkpoint's snapshot index is damaged");
    for (std::uint64_t f = 0; f < fields; ++f) {
      XdmfSnapshot::Field field;
      field.name = in.str();
      field.components = static_cast<int>(in.u64());
      s.fields.push_back(std::move(field));
    }
    snaps.push_back(std::move(s));
  }
  if (!in.done()) throw IoError(file, "resume", "the checkpoint's snapshot index is damaged");
  return snaps;
}

}  // namespace liqsph::io
