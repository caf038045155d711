#include "clients/cli/url.hpp"

#include <cctype>
#include <cstdlib>

namespace liqsph::cli {

std::string Url::authority() const {
  const bool v6 = host.find(':') != std::string::npos;
  std::string a = v6 ? "[" + host + "]" : host;
  if (port != "80") a += ":" + port;
  return a;
}

std::optional<Url> parse_url(const std::string& text, std::string& error) {
  constexpr const char* kScheme = "http://";
  if (text.rfind("https://", 0) == 0) {
    error = "https is not supported by this client; use http:// (or a local TLS proxy)";
    return std::nullopt;
  }
  if (text.rfind(kScheme, 0) != 0) {
    error = "the server URL must start with http://";
    return std::nullopt;
  }
  std::string rest = text.substr(7);
  if (rest.find_first_of("?#") != std::string::npos) {
    error = "the server URL takes no query or fragment";
    return std::nullopt;
  }
  const auto slash = rest.find('/');
  std::string authority = rest.substr(0, slash);
  Url u;
  if (slash != std::string::npos) u.prefix = rest.substr(slash);
  while (!u.prefix.empty() && u.prefix.back() == '/') u.prefix.pop_back();
  if (authority.find('@') != std::string::npos) {
    error = "the server URL takes no user name; pass a token with --token or LIQSPH_TOKEN";
    return std::nullopt;
  }
  std::string port;
  if (!authority.empty() && authority[0] == '[') {  // [v6]:port
    const auto close = authority.find(']');
    if (close == std::string::npos) {
      error = "unclosed '[' in the server URL";
      return std::nullopt;
    }
    u.host = authority.substr(1, close - 1);
    const std::string after = authority.substr(close + 1);
    if (!after.empty()) {
      if (after[0] != ':') {
        error = "unexpected text after ']' in the server URL";
        return std::nullopt;
      }
      port = after.substr(1);
    }
  } else {
    const auto colon = authority.find(':');
    u.host = authority.substr(0, colon);
    if (colon != std::string::npos) port = authority.substr(colon + 1);
  }
  if (u.host.empty()) {
    error = "the server URL has no host";
    return std::nullopt;
  }
  if (!port.empty()) {
    long p = 0;
    for (char ch : port) {
      if (!std::isdigit(static_cast<unsigned char>(ch)) || (p = p * 10 + (ch - '0')) > 65535) {
        error = "bad port '" + port + "' in the server URL";
        return std::nullopt;
      }
    }
    if (p == 0) {
      error = "bad port '" + port + "' in the server URL";
      return std::nullopt;
    }
    u.port = std::to_string(p);
  }
  return u;
}

std::string default_server(const char* flag_value) {
  if (flag_value && *flag_value) return flag_value;
  if (const char* env = std::getenv("LIQSPH_SERVER"); env && *env) return env;
  return "http://127.0.0.1:8080";
}

std::string encode_path_segment(const std::string& s) {
  static const char* hex = "0123456789ABCDEF";
  std::string out;
  for (unsigned char ch : s) {
    if (std::isalnum(ch) || ch == '-' || ch == '.' || ch == '_' || ch == '~') {
      out += static_cast<char>(ch);
    } else {
      out += '%';
      out += hex[ch >> 4];
      out += hex[ch & 15];
    }
  }
  return out;
}

}  // namespace liqsph::cli
