#include "server/request_checks.hpp"

#include <algorithm>
#include <cctype>
#include <string>
#include <string_view>

#include "server/problem.hpp"

namespace liqsphd {

namespace {

std::string lower(std::string_view v) {
  std::string s(v);
  for (auto& ch : s) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return s;
}

std::string_view value_of(const Request& req, http::field f) {
  const auto it = req.find(f);
  return it == req.end() ? std::string_view() : std::string_view(it->value().data(), it->value().size());
}

Reply bad_framing(const std::string& type, const std::string& title, const std::string& detail) {
  Reply r = problem(http::status::bad_request, type, title, detail);
  r.close = true;
  r.route = "request-checks";
  return r;
}

// A Host value split into its host (lower-case, IPv6 in brackets, no trailing dot) and port.
struct HostPort {
  std::string host, port;
};

std::optional<HostPort> split_host(std::string_view v) {
  HostPort hp;
  std::string s = lower(v);
  std::string rest;
  if (s.starts_with('[')) {
    const auto close = s.find(']');
    if (close == std::string::npos) return std::nullopt;
    hp.host = s.substr(0, close + 1);
    rest = s.substr(close + 1);
    if (hp.host.find_first_not_of("[]0123456789abcdef:.") != std::string::npos) return std::nullopt;
  } else {
    const auto colon = s.find(':');
    hp.host = s.substr(0, colon);
    rest = colon == std::string::npos ? "" : s.substr(colon);
    if (hp.host.ends_with('.')) hp.host.pop_back();  // "localhost." is localhost
    if (hp.host.empty() || hp.host.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789.-") != std::string::npos)
      return std::nullopt;
  }
  if (!rest.empty()) {
    if (rest[0] != ':' || rest.size() > 6 || rest.find_first_not_of("0123456789", 1) != std::string::npos)
      return std::nullopt;
    hp.port = rest.substr(1);
  }
  return hp;
}

// An allowed-hosts entry: "name" matches any port, "name:port" that port only.
bool host_matches(const std::string& entry, const HostPort& hp) {
  if (entry == "*") return true;
  const auto e = split_host(entry);
  if (!e) return false;
  return e->host == hp.host && (e->port.empty() || e->port == hp.port);
}

bool host_allowed(const Config& cfg, const HostPort& hp) {
  static const char* kLoopback[] = {"localhost", "127.0.0.1", "[::1]"};
  for (const char* name : kLoopback)
    if (hp.host == name) return true;
  if (!is_wildcard(cfg.address)) {
    std::string a = lower(cfg.address);
    if (!a.starts_with('[') && std::count(a.begin(), a.end(), ':') > 1) a = "[" + a + "]";
    if (host_matches(a, hp)) return true;
  }
  return std::any_of(cfg.allowed_hosts.begin(), cfg.allowed_hosts.end(),
                     [&](const std::string& e) { return host_matches(e, hp); });
}

bool configured_origin(const Config& cfg, const std::string& origin) {
  return std::find(cfg.allowed_origins.begin(), cfg.allowed_origins.end(), origin) != cfg.allowed_origins.end();
}

// Fields that carry one value: a second copy is either an attack on whoever reads the first
// one (a proxy, a log) or a client bug, and choosing either would be a guess.
constexpr std::string_view kSingletons[] = {"Host",   "Authorization", "Content-Type", "Content-Length",
                                            "Origin", "Idempotency-Key", "Last-Event-ID", "Range",
                                            "If-Range", "Transfer-Encoding"};

}  // namespace

std::optional<Reply> check_request(const Config& cfg, const Request& req) {
  // 1. Framing. Beast has already refused Content-Length after Transfer-Encoding, two
  // different Content-Lengths and two Transfer-Encodings; what it lets through is a
  // Transfer-Encoding it did not understand (its body length is then unknown) and a
  // Content-Length that came after one.
  for (auto name : kSingletons)
    if (req.count(name) > 1)
      return bad_framing("duplicate-field", "Duplicate header field",
                         "the " + std::string(name) + " field appears " + std::to_string(req.count(name)) +
                             " times; send it once");
  if (req.count(http::field::transfer_encoding)) {
    const auto te = lower(value_of(req, http::field::transfer_encoding));
    if (te != "chunked")
      return bad_framing("bad-transfer-encoding", "Unsupported Transfer-Encoding",
                         "Transfer-Encoding must be exactly 'chunked', got '" + te + "' (RFC 9112 section 6.1)");
    if (req.count(http::field::content_length))
      return bad_framing("bad-transfer-encoding", "Transfer-Encoding with Content-Length",
                         "send either Transfer-Encoding: chunked or a Content-Length, not both (RFC 9112 section 6.3)");
  }

  // 2. Host.
  const bool has_host = req.count(http::field::host) == 1;
  std::optional<HostPort> host;
  if (!has_host) {
    if (req.version() >= 11)
      return bad_framing("missing-host", "Host header required",
                         "an HTTP/1.1 request must carry a Host field (RFC 9112 section 3.2)");
  } else {
    host = split_host(value_of(req, http::field::host));
    if (!host)
      return bad_framing("bad-host", "Malformed Host header", "Host must be host[:port]");
    if (!host_allowed(cfg, *host)) {
      Reply r = problem(http::status::misdirected_request, "misdirected-request", "Misdirected request",
                        "this server does not answer to the name '" + host->host +
                            "'; an operator can add it to allowed-hosts");
      r.route = "request-checks";
      return r;
    }
  }

  // 3. Origin.
  if (!req.count(http::field::origin)) return std::nullopt;
  const auto origin = lower(value_of(req, http::field::origin));
  const std::string self = lower(value_of(req, http::field::host));
  const bool same = has_host && (origin == "http://" + self || origin == "https://" + self);
  const bool allowed = same || configured_origin(cfg, origin);
  const auto m = req.method();
  const bool preflight = m == http::verb::options && req.count(http::field::access_control_request_method);
  if (allowed && preflight) {
    Reply r;
    r.status = http::status::no_content;
    r.content_type.clear();
    r.header("Access-Control-Allow-Methods", "GET, HEAD, POST, DELETE");
    r.header("Access-Control-Allow-Headers",
             "Authorization, Content-Type, Idempotency-Key, Last-Event-ID, Range, If-Range, If-None-Match");
    r.header("Access-Control-Max-Age", "600");
    r.route = "preflight";
    return r;
  }
  const bool safe = m == http::verb::get || m == http::verb::head || m == http::verb::options;
  if (!allowed && (preflight || !safe)) {
    Reply r = problem(http::status::forbidden, "forbidden-origin", "Cross-origin request refused",
                      "a page from " + origin + " may not " + (preflight ? "call" : "change anything on") +
                          " this server; an operator can add it to allowed-origins");
    r.route = "request-checks";
    return r;
  }
  return std::nullopt;
}

void add_cors(const Config& cfg, const Request& req, Reply& r) {
  if (cfg.allowed_origins.empty()) return;
  // The answer depends on Origin whenever origins are configured: caches must key on it.
  r.header("Vary", r.route == "preflight"
                       ? "Origin, Access-Control-Request-Method, Access-Control-Request-Headers"
                       : "Origin");
  if (!req.count(http::field::origin)) return;
  const auto origin = lower(value_of(req, http::field::origin));
  if (!configured_origin(cfg, origin)) return;
  r.header("Access-Control-Allow-Origin", std::string(value_of(req, http::field::origin)));
  r.header("Access-Control-Expose-Headers",
           "Location, ETag, Content-Range, Accept-Ranges, Retry-After, Idempotent-Replayed, Result-Partial");
}

}  // namespace liqsphd
