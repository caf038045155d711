#pragma once
// JSON text written straight into a reply string, for the result replies that can hold
// millions of numbers (snapshots, probe histories). They are never built as an nlohmann
// DOM: a DOM costs ~10x the text, and destroying a large one allocates (nlohmann's
// destroy keeps a helper stack) inside a noexcept destructor, so a std::bad_alloc while
// building it ended in std::terminate (issue 8). A bad_alloc while appending to a string
// is an ordinary exception the router answers with 503.
#include <cmath>
#include <string>

#include <nlohmann/json.hpp>

#include "api/status_json.hpp"

namespace liqsphd::json_text {

// Exactly as nlohmann's dump() writes a double (its own shortest round-trip formatter,
// "1.0" for integral values); a non-finite value is null, as dump() writes it.
inline void number(std::string& out, double v) {
  if (!std::isfinite(v)) {
    out += "null";
    return;
  }
  char buf[64];
  const char* end = nlohmann::detail::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, static_cast<std::size_t>(end - buf));
}

inline void integer(std::string& out, long long v) { out += std::to_string(v); }

// A quoted, escaped string (invalid UTF-8 replaced, as liqsph::api::dump does).
inline void string(std::string& out, const std::string& s) { out += liqsph::api::dump(nlohmann::json(s)); }

}  // namespace liqsphd::json_text
