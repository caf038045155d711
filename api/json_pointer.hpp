#pragma once
// RFC 6901 JSON pointers built from reference tokens (internal helper of liqsph_api).
#include <string>
#include <string_view>
#include <vector>

namespace liqsph::api::detail {

// "~" -> "~0", "/" -> "~1".
inline std::string escape_pointer_token(std::string_view token) {
  std::string out;
  out.reserve(token.size());
  for (char c : token) {
    if (c == '~')
      out += "~0";
    else if (c == '/')
      out += "~1";
    else
      out += c;
  }
  return out;
}

inline std::string make_pointer(const std::vector<std::string>& tokens) {
  std::string out;
  for (const auto& t : tokens) {
    out += '/';
    out += escape_pointer_token(t);
  }
  return out;
}

// pointer + "/" + escaped token.
inline std::string child_pointer(const std::string& pointer, std::string_view token) {
  return pointer + "/" + escape_pointer_token(token);
}

inline std::string child_pointer(const std::string& pointer, std::size_t index) {
  return pointer + "/" + std::to_string(index);
}

}  // namespace liqsph::api::detail
