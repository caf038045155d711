#include "core/io/hdf5_handles.hpp"

#include "core/io/io_error.hpp"

namespace liqsph::io {

std::mutex& hdf5_mutex() {
  static std::mutex m;
  return m;
}

void silence_hdf5_errors() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

void skip_hdf5_teardown_at_exit() { H5dont_atexit(); }

namespace {

struct InnermostError {
  std::string text;
};

herr_t record_innermost(unsigned n, const H5E_error2_t* err, void* client) {
  auto* out = static_cast<InnermostError*>(client);
  if (n != 0 || err == nullptr) return 0;
  std::string text;
  char minor[256] = {};
  if (H5Eget_msg(err->min_num, nullptr, minor, sizeof minor) > 0) text = minor;
  if (err->desc != nullptr && err->desc[0] != '\0') {
    if (!text.empty()) text += ": ";
    text += err->desc;
  }
  out->text = text;
  return 0;
}

}  // namespace

std::string take_hdf5_error_message() {
  InnermostError found;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, record_innermost, &found);
  H5Eclear2(H5E_DEFAULT);
  return found.text;
}

void throw_hdf5_error(const std::string& file, const char* call, const std::string& what) {
  std::string detail = what;
  const std::string hdf5 = take_hdf5_error_message();
  if (!hdf5.empty()) detail += " (" + hdf5 + ")";
  throw IoError(file, call, detail);
}

}  // namespace liqsph::io
