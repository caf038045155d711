#pragma once
// Server addresses for the remote commands: "http://host[:port][/prefix]". Plain HTTP only
// (liqsphd listens on loopback by default; put a TLS proxy in front for anything else).
#include <optional>
#include <string>

namespace liqsph::cli {

struct Url {
  std::string host;           // "127.0.0.1", "example.org" or "::1" (brackets removed)
  std::string port = "80";
  std::string prefix;         // path before the API's own ("" or "/liqsph"), no trailing '/'
  // The request target for an API path ("/jobs/abc" -> "/liqsph/jobs/abc").
  std::string target(const std::string& path) const { return prefix + path; }
  // host[:port] as the Host header wants it (RFC 9110 section 7.2).
  std::string authority() const;
};

// Parses `text`; returns nullopt and sets `error` for anything else (https, user info,
// a bad port, a query or fragment in the base).
std::optional<Url> parse_url(const std::string& text, std::string& error);

// --server, else $LIQSPH_SERVER, else the daemon's default http://127.0.0.1:8080
// (server/config.hpp: address 127.0.0.1, port 8080).
std::string default_server(const char* flag_value);

// Percent-encodes everything outside RFC 3986's unreserved set, for a job id in a path.
std::string encode_path_segment(const std::string& s);

}  // namespace liqsph::cli
