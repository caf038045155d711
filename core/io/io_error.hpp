#pragma once
// The one error type of the result-file layer: which file, which call, what went wrong.
#include <stdexcept>
#include <string>

namespace liqsph::io {

class IoError : public std::runtime_error {
 public:
  // `call` is the HDF5 function (e.g. "H5Dcreate2") or the operation ("rename",
  // "snapshot") that failed; `detail` names the object and the library's message.
  IoError(std::string file, std::string call, const std::string& detail)
      : std::runtime_error(call + " failed for '" + file + "': " + detail),
        file_(std::move(file)),
        call_(std::move(call)) {}

  const std::string& file() const { return file_; }
  const std::string& call() const { return call_; }

 private:
  std::string file_;
  std::string call_;
};

}  // namespace liqsph::io
