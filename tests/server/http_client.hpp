#pragma once
// A deliberately plain HTTP/1.1 client for the service tests: raw sockets, so that a test
// can send exactly the bytes it wants (malformed requests included) and see exactly what
// comes back. One connection per request ("Connection: close").
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <chrono>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace svctest {

struct Response {
  int status = 0;  // 0: no answer (connection closed or timed out before a status line)
  std::map<std::string, std::string> headers;  // names lower-cased
  std::string body;                            // de-chunked
  std::string raw;
  nlohmann::json json() const { return nlohmann::json::parse(body); }
  std::string header(const std::string& k) const {
    auto it = headers.find(k);
    return it == headers.end() ? "" : it->second;
  }
};

inline int connect_to(int port, double timeout_s) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  timeval tv{static_cast<long>(timeout_s), static_cast<long>((timeout_s - static_cast<long>(timeout_s)) * 1e6)};
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  ::setsockopt(fd, SOL_SOCKET, SO_SNDTIMEO, &tv, sizeof tv);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    ::close(fd);
    throw std::runtime_error("cannot connect to port " + std::to_string(port));
  }
  return fd;
}

inline bool send_all(int fd, const std::string& s) {
  std::size_t at = 0;
  while (at < s.size()) {
    const auto n = ::send(fd, s.data() + at, s.size() - at, MSG_NOSIGNAL);
    if (n <= 0) return false;
    at += static_cast<std::size_t>(n);
  }
  return true;
}

// Reads until the peer closes (or the timeout); returns the bytes.
inline std::string read_all(int fd) {
  std::string out;
  char buf[65536];
  for (;;) {
    const auto n = ::recv(fd, buf, sizeof buf, 0);
    if (n <= 0) break;
    out.append(buf, static_cast<std::size_t>(n));
  }
  return out;
}

inline std::string dechunk(const std::string& s) {
  std::string out;
  std::size_t at = 0;
  while (at < s.size()) {
    const auto eol = s.find("\r\n", at);
    if (eol == std::string::npos) break;
    const auto n = std::stoul(s.substr(at, eol - at), nullptr, 16);
    if (n == 0) break;
    out += s.substr(eol + 2, n);
    at = eol + 2 + n + 2;
  }
  return out;
}

inline Response parse_response(const std::string& raw) {
  Response r;
  r.raw = raw;
  const auto end = raw.find("\r\n\r\n");
  if (raw.rfind("HTTP/1.", 0) != 0 || end == std::string::npos) return r;
  r.status = std::stoi(raw.substr(9, 3));
  std::size_t at = raw.find("\r\n") + 2;
  while (at < end) {
    const auto eol = raw.find("\r\n", at);
    const auto line = raw.substr(at, eol - at);
    const auto colon = line.find(':');
    std::string k = line.substr(0, colon);
    for (auto& ch : k) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    std::string v = colon == std::string::npos ? "" : line.substr(colon + 1);
    while (!v.empty() && v.front() == ' ') v.erase(0, 1);
    r.headers[k] = v;
    at = eol + 2;
  }
  r.body = raw.substr(end + 4);
  if (r.header("transfer-encoding") == "chunked") r.body = dechunk(r.body);
  return r;
}

// Sends raw bytes, returns the parsed answer (status 0 when there was none).
inline Response raw_request(int port, const std::string& bytes, double timeout_s = 10) {
  const int fd = connect_to(port, timeout_s);
  send_all(fd, bytes);
  auto raw = read_all(fd);
  ::close(fd);
  return parse_response(raw);
}

using Headers = std::vector<std::pair<std::string, std::string>>;

inline std::string build_request(const std::string& method, const std::string& target, const std::string& body,
                                 const Headers& headers) {
  std::string req = method + " " + target + " HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n";
  bool has_type = false;
  for (const auto& [k, v] : headers) {
    req += k + ": " + v + "\r\n";
    has_type |= k == "Content-Type";
  }
  if (!body.empty() || method == "POST") {
    if (!has_type) req += "Content-Type: application/json\r\n";
    req += "Content-Length: " + std::to_string(body.size()) + "\r\n";
  }
  return req + "\r\n" + body;
}

inline Response request(int port, const std::string& method, const std::string& target, const std::string& body = "",
                        const Headers& headers = {}, double timeout_s = 30) {
  return raw_request(port, build_request(method, target, body, headers), timeout_s);
}

// One SSE event as parsed from a stream.
struct SseEvent {
  long id = -1;
  std::string event, data;
};

inline std::vector<SseEvent> parse_sse(const std::string& text) {
  std::vector<SseEvent> out;
  SseEvent cur;
  std::size_t at = 0;
  while (at < text.size()) {
    auto eol = text.find('\n', at);
    if (eol == std::string::npos) eol = text.size();
    const auto line = text.substr(at, eol - at);
    at = eol + 1;
    if (line.empty()) {
      if (!cur.event.empty() || !cur.data.empty()) out.push_back(cur);
      cur = {};
    } else if (line.rfind("id: ", 0) == 0) {
      cur.id = std::stol(line.substr(4));
    } else if (line.rfind("event: ", 0) == 0) {
      cur.event = line.substr(7);
    } else if (line.rfind("data: ", 0) == 0) {
      cur.data += line.substr(6);
    }
  }
  return out;
}

}  // namespace svctest
