#pragma once
// Reading untrusted JSON text: its nesting is bounded before it is parsed (a megabyte of
// '[' would otherwise cost the parser, and the destructor of what it built, a recursion
// deep enough to overflow the stack), and a syntax error becomes a Violation with rule
// "syntax" that says where the text broke.
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "api/json_pointer.hpp"
#include "api/validation_error.hpp"

namespace liqsph::api {

inline bool json_nesting_within(const std::string& text, int max_depth) {
  int depth = 0;
  bool in_string = false, escaped = false;
  for (char ch : text) {
    if (in_string) {
      if (escaped) escaped = false;
      else if (ch == '\\') escaped = true;
      else if (ch == '"') in_string = false;
    } else if (ch == '"') {
      in_string = true;
    } else if (ch == '[' || ch == '{') {
      if (++depth > max_depth) return false;
    } else if (ch == ']' || ch == '}') {
      --depth;
    }
  }
  return true;
}

// No case or study needs more (a case nests about 8 levels).
inline constexpr int kMaxDocumentDepth = 64;

namespace detail {

// Parses text, noting each member given twice in one object into `twice` (rule
// "duplicate_key", at the repeat's pointer). keep_values false keeps only the containers
// (what duplicate_keys needs); throwing: a syntax error throws nlohmann's parse_error, else
// the text that does not parse gives the repeats found before it broke.
inline nlohmann::json parse_noting_repeats(const std::string& text, std::vector<Violation>& twice, bool keep_values,
                                           bool throwing) {
  struct Frame {
    bool array = false;
    std::string pointer;
    std::size_t index = 0;  // an array's next element
    std::set<std::string> keys;
    std::string key;  // an object's member being read
  };
  std::vector<Frame> stack;
  std::vector<Violation>& out = twice;
  auto starting_outside = [&](std::size_t depth) -> std::string {  // the pointer of a value starting in stack[depth - 1]
    if (depth == 0) return "";
    const Frame& f = stack[depth - 1];
    return f.array ? detail::child_pointer(f.pointer, f.index) : detail::child_pointer(f.pointer, f.key);
  };
  auto ended = [&] {  // a value ended: in an array, the next one is the next element
    if (!stack.empty() && stack.back().array) ++stack.back().index;
  };
  using Event = nlohmann::json::parse_event_t;
  // containers are kept (one the callback discards takes its members' events with it), the
  // numbers and strings in them only with keep_values
  const nlohmann::json::parser_callback_t see = [&](int, Event event, nlohmann::json& parsed) {
    switch (event) {
      case Event::object_start:
      case Event::array_start:
        stack.emplace_back();
        stack.back().array = event == Event::array_start;
        stack.back().pointer = starting_outside(stack.size() - 1);
        break;
      case Event::object_end:
      case Event::array_end:
        if (!stack.empty()) stack.pop_back();
        ended();
        break;
      case Event::key:
        if (!stack.empty() && parsed.is_string()) {
          Frame& f = stack.back();
          f.key = parsed.get<std::string>();
          if (!f.keys.insert(f.key).second)
            out.push_back({detail::child_pointer(f.pointer, f.key), "duplicate_key",
                           "member '" + f.key + "' is given twice in this object (JSON keeps only the last): give it once"});
        }
        break;
      case Event::value:
        ended();
        return keep_values;
    }
    return true;
  };
  return nlohmann::json::parse(text, see, throwing);
}

}  // namespace detail

// Members given twice in one object, one Violation each (rule "duplicate_key", at the
// repeat's pointer): nlohmann keeps the last without a word, so {"spacing": 0.005, ...,
// "spacing": 0.01} ran at 0.01. Text that does not parse gives those found before it broke.
// Check the nesting first (json_nesting_within): the parser recurses.
inline std::vector<Violation> duplicate_keys(const std::string& text) {
  std::vector<Violation> twice;
  [[maybe_unused]] const nlohmann::json skeleton = detail::parse_noting_repeats(text, twice, false, false);
  return twice;
}

// The parsed document, or ValidationError({"", "syntax", ...}): nested deeper than max_depth
// (`what` says what the text should be), malformed ("parse error at line 2, column 5: ..."),
// or a number no double holds (1e999); or ValidationError(duplicate_keys(text)) where a
// member is given twice.
inline nlohmann::json parse_json_text(const std::string& text, int max_depth, const std::string& what) {
  if (!json_nesting_within(text, max_depth))
    throw ValidationError({{"", "syntax", "malformed JSON: nested deeper than " + std::to_string(max_depth) +
                                              " levels (" + what + ")"}});
  std::vector<Violation> twice;
  try {
    nlohmann::json doc = detail::parse_noting_repeats(text, twice, true, true);  // one parse for both
    if (!twice.empty()) throw ValidationError(std::move(twice));
    return doc;
  } catch (const nlohmann::json::exception& e) {  // parse_error, or out_of_range
    std::string message = e.what();
    if (auto pos = message.find("] "); message.rfind("[json.exception", 0) == 0 && pos != std::string::npos)
      message = message.substr(pos + 2);
    throw ValidationError({{"", "syntax", "malformed JSON: " + message}});
  }
}

}  // namespace liqsph::api
