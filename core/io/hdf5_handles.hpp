#pragma once
// RAII ownership of HDF5 identifiers plus the error plumbing every HDF5 call goes through.
#include <hdf5.h>

#include <mutex>
#include <string>
#include <utility>

namespace liqsph::io {

// An owned hid_t, closed with `Close` exactly once. Move-only.
template <herr_t (*Close)(hid_t)>
class Handle {
 public:
  Handle() = default;
  explicit Handle(hid_t id) : id_(id) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& other) noexcept : id_(std::exchange(other.id_, H5I_INVALID_HID)) {}
  Handle& operator=(Handle&& other) noexcept {
    if (this != &other) {
      reset();
      id_ = std::exchange(other.id_, H5I_INVALID_HID);
    }
    return *this;
  }
  ~Handle() { reset(); }

  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  // Closes now; returns the close call's status (0 when nothing was open).
  herr_t reset() {
    herr_t status = 0;
    if (id_ >= 0) status = Close(id_);
    id_ = H5I_INVALID_HID;
    return status;
  }

 private:
  hid_t id_ = H5I_INVALID_HID;
};

using FileHandle = Handle<H5Fclose>;
using GroupHandle = Handle<H5Gclose>;
using DatasetHandle = Handle<H5Dclose>;
using DataspaceHandle = Handle<H5Sclose>;
using DatatypeHandle = Handle<H5Tclose>;
using AttributeHandle = Handle<H5Aclose>;
using PlistHandle = Handle<H5Pclose>;

// The serial HDF5 build is not thread-safe: every HDF5 call made by this library holds
// this lock. Other code in the process that calls HDF5 should hold it as well.
std::mutex& hdf5_mutex();

// Turns off HDF5's automatic printing of its error stack (we report errors ourselves).
void silence_hdf5_errors();

// For a program's main, before any other HDF5 call (H5dont_atexit). A result file whose
// write failed (disk full) leaves HDF5 an identifier it can no longer close, and HDF5's own
// atexit teardown then crashes on it (SIGSEGV in H5F__close_cb after a clean drain). Every
// file this library opens is closed by its owner; nothing is lost by skipping the teardown.
void skip_hdf5_teardown_at_exit();

// The innermost message of HDF5's current error stack ("" when empty); clears the stack.
std::string take_hdf5_error_message();

// Throws IoError(file, call, what + HDF5's innermost message).
[[noreturn]] void throw_hdf5_error(const std::string& file, const char* call,
                                   const std::string& what);

// Returns `status` (an hid_t or herr_t), or throws as above when it is negative.
template <typename T>
T check(T status, const std::string& file, const char* call, const std::string& what) {
  if (status < 0) throw_hdf5_error(file, call, what);
  return status;
}

}  // namespace liqsph::io
