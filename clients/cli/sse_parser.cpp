#include "clients/cli/sse_parser.hpp"

#include <cctype>

namespace liqsph::cli {

std::vector<SseEvent> SseParser::feed(std::string_view chunk) {
  static constexpr std::string_view kBom = "\xEF\xBB\xBF";
  std::vector<SseEvent> out;
  for (char ch : chunk) {
    if (bom_seen_ < kBom.size()) {  // a UTF-8 byte-order mark may open the stream
      if (ch == kBom[bom_seen_]) {
        ++bom_seen_;
        continue;
      }
      pending_.append(kBom.substr(0, bom_seen_));  // a prefix of it that was text after all
      bom_seen_ = kBom.size();
    }
    if (skip_lf_) {
      skip_lf_ = false;
      if (ch == '\n') continue;
    }
    if (ch == '\r' || ch == '\n') {
      line(pending_, out);
      pending_.clear();
      skip_lf_ = ch == '\r';
    } else {
      pending_ += ch;
    }
  }
  return out;
}

void SseParser::line(std::string_view l, std::vector<SseEvent>& out) {
  if (l.empty()) {  // dispatch
    if (has_data_) out.push_back({last_id_, event_.empty() ? "message" : event_, data_});
    event_.clear();
    data_.clear();
    has_data_ = false;
    return;
  }
  if (l[0] == ':') return;  // comment (heartbeat)
  const auto colon = l.find(':');
  std::string_view field = l.substr(0, colon), value;
  if (colon != std::string_view::npos) {
    value = l.substr(colon + 1);
    if (!value.empty() && value[0] == ' ') value.remove_prefix(1);
  }
  if (field == "event") {
    event_ = value;
  } else if (field == "data") {
    if (has_data_) data_ += '\n';
    data_ += value;
    has_data_ = true;
  } else if (field == "id") {
    if (value.find('\0') == std::string_view::npos) last_id_ = value;
  } else if (field == "retry") {
    std::int64_t ms = 0;
    bool digits = !value.empty();
    for (char ch : value) digits = digits && std::isdigit(static_cast<unsigned char>(ch));
    if (digits && value.size() < 12) {
      for (char ch : value) ms = ms * 10 + (ch - '0');
      retry_ms_ = ms;
    }
  }  // other fields are ignored, as the specification says
}

}  // namespace liqsph::cli
