#pragma once
// Reading members of a schema-valid case document with their defaults (internal to
// liqsph_api: api/case_mapping.cpp, api/material_mapping.cpp).
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include <nlohmann/json.hpp>

#include "api/json_pointer.hpp"
#include "api/validation_error.hpp"

namespace liqsph::api::detail::members {

using nlohmann::json;

inline const json& empty_object() {
  static const json empty = json::object();
  return empty;
}

// Member `key` of `obj`, or an empty object when absent.
inline const json& section(const json& obj, const char* key) {
  auto it = obj.find(key);
  return it == obj.end() ? empty_object() : *it;
}

// Non-integer members only: integers go through int_or, which checks their range.
template <class T>
T value_or(const json& obj, const char* key, T fallback) {
  static_assert(!std::is_integral_v<T> || std::is_same_v<T, bool>, "read integers with int_or");
  auto it = obj.find(key);
  return it == obj.end() ? fallback : it->get<T>();
}

// Integer member `key` of `obj` (at `parent`), range-checked against T before it is
// narrowed: nlohmann's get<int>() truncates 2^32 + 1 to 1 without a word. The schema's
// maxima refuse such values first; this is the guard for every path that skips it.
template <class T>
T int_or(const json& obj, const char* key, T fallback, const std::string& parent) {
  static_assert(std::is_integral_v<T> && !std::is_same_v<T, bool>);
  auto it = obj.find(key);
  if (it == obj.end()) return fallback;
  const json& v = *it;
  constexpr auto lo = std::numeric_limits<T>::min();
  constexpr auto hi = std::numeric_limits<T>::max();
  bool fits = false;
  if (v.is_number_unsigned())
    fits = v.get<std::uint64_t>() <= static_cast<std::uint64_t>(hi);
  else if (v.is_number_integer())
    fits = v.get<std::int64_t>() >= static_cast<std::int64_t>(lo) && v.get<std::int64_t>() <= static_cast<std::int64_t>(hi);
  else if (v.is_number_float()) {
    const double d = v.get<double>();  // compared as doubles: no cast of a huge value
    fits = std::isfinite(d) && d == std::floor(d) && d >= static_cast<double>(lo) && d <= static_cast<double>(hi);
  } else {
    return v.get<T>();  // not a number: nlohmann's type error, as for any other member
  }
  if (!fits)
    throw ValidationError({{child_pointer(parent, key), "range",
                            "integer " + v.dump() + " is out of range [" + std::to_string(lo) + ", " +
                                std::to_string(hi) + "]"}});
  return v.is_number_float() ? static_cast<T>(v.get<double>()) : v.get<T>();
}

inline std::vector<std::string> string_list(const json& obj, const char* key,
                                     std::vector<std::string> fallback) {
  auto it = obj.find(key);
  return it == obj.end() ? fallback : it->get<std::vector<std::string>>();
}

}  // namespace liqsph::api::detail::members
