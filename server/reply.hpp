#pragma once
// What a route answers, independent of how the connection sends it: a document, a file
// range, or the start of an event stream (the connection is then handed to a StreamSession).
#include <boost/beast/http.hpp>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace liqsphd {

namespace http = boost::beast::http;
using Request = http::request<http::string_body>;

struct FileRange {
  std::filesystem::path path;
  std::uint64_t offset = 0, length = 0;
};

struct StreamStart {
  std::string job_id;
  bool ndjson = false;
  std::int64_t after = 0;  // Last-Event-ID: replay what came after it
  // Header lines ("Name: value\r\n" each) the stream's head must carry besides its own:
  // the CORS headers route() gives an allowed origin.
  std::string extra_headers;
  // A study's stream (GET /studies/{id}/events, study_stream_session.hpp) instead of a job's:
  // the study's id, and "http://host" for the members' links.
  std::string study_id, base;
};

struct Reply {
  http::status status = http::status::ok;
  std::string content_type = "application/json";  // "" sends none (204)
  std::string body;
  std::vector<std::pair<std::string, std::string>> headers;
  std::optional<FileRange> file;
  std::optional<StreamStart> stream;
  std::string route = "unmatched";  // the route pattern, for metrics
  // Close the connection after this answer: the request's framing was in doubt (RFC 9112
  // §6.1), so bytes after it must not be read as a next request.
  bool close = false;

  Reply& header(std::string name, std::string value) {
    headers.emplace_back(std::move(name), std::move(value));
    return *this;
  }
};

}  // namespace liqsphd
