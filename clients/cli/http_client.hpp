#pragma once
// A small synchronous HTTP/1.1 client over Boost.Beast for the remote commands: one
// connection per request (Connection: close), a bearer token when one is given, and a
// streaming mode that hands the body over as it arrives (SSE streams, big downloads).
#include <chrono>
#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "clients/cli/url.hpp"

namespace liqsph::cli {

// The server could not be reached or the exchange broke off; what() says which and where.
class HttpError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct HttpResponse {
  int status = 0;
  std::map<std::string, std::string> headers;  // names in lower case
  std::string body;                            // empty for stream()
  std::string header(const std::string& lower_name) const {
    const auto it = headers.find(lower_name);
    return it == headers.end() ? std::string() : it->second;
  }
};

using Headers = std::vector<std::pair<std::string, std::string>>;

class HttpClient {
 public:
  HttpClient(Url base, std::string token, std::chrono::milliseconds timeout = std::chrono::seconds(30));

  // A whole exchange. `method` is "GET", "POST", "DELETE"; throws HttpError.
  HttpResponse request(const std::string& method, const std::string& path, const std::string& body = {},
                       const Headers& headers = {}) const;

  // GET whose body is passed to `on_data` chunk by chunk. `on_head` sees the status and
  // headers first and returns false to skip the body. `on_data` returns false to stop.
  // `idle` bounds the wait for each chunk (an SSE stream sends heartbeats). Returns the
  // head; throws HttpError when the connection fails or breaks before the body ended.
  HttpResponse stream(const std::string& path, const Headers& headers,
                      const std::function<bool(const HttpResponse&)>& on_head,
                      const std::function<bool(std::string_view)>& on_data,
                      std::chrono::milliseconds idle) const;

  const Url& base() const { return base_; }

 private:
  Url base_;
  std::string token_;
  std::chrono::milliseconds timeout_;
};

}  // namespace liqsph::cli
