#pragma once
// A Beast body that sends one byte range of a file (Beast's file_body always sends the
// whole file from its current position). Used for downloads with `Range:`, and for the
// whole file too, so that there is one download path.
#include <boost/beast/core/file.hpp>
#include <boost/beast/http/message.hpp>
#include <boost/optional.hpp>

#include <array>
#include <cstdint>

namespace liqsphd {

struct RangeFileBody {
  struct value_type {
    boost::beast::file file;
    std::uint64_t offset = 0, length = 0;
  };
  static std::uint64_t size(const value_type& v) { return v.length; }

  class writer {
   public:
    using const_buffers_type = boost::asio::const_buffer;
    template <bool isRequest, class Fields>
    writer(boost::beast::http::header<isRequest, Fields>&, value_type& v) : v_(v), remain_(v.length) {}
    void init(boost::beast::error_code& ec) { v_.file.seek(v_.offset, ec); }
    boost::optional<std::pair<const_buffers_type, bool>> get(boost::beast::error_code& ec) {
      const auto want = static_cast<std::size_t>(std::min<std::uint64_t>(remain_, buf_.size()));
      if (want == 0) {
        ec = {};
        return boost::none;
      }
      const auto got = v_.file.read(buf_.data(), want, ec);
      if (ec) return boost::none;
      if (got == 0) {
        ec = boost::beast::http::error::short_read;
        return boost::none;
      }
      remain_ -= got;
      return {{const_buffers_type(buf_.data(), got), remain_ > 0}};
    }

   private:
    value_type& v_;
    std::uint64_t remain_;
    std::array<char, 64 * 1024> buf_;
  };
};

}  // namespace liqsphd
