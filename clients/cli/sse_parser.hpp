#pragma once
// Incremental parser of a Server-Sent Events stream (WHATWG HTML, "Parsing an event
// stream"): bytes in any chunking, LF / CRLF / CR line ends; `id:`, `event:`, `data:`
// (several data lines join with '\n'), `retry:`, comments (`:` lines, the daemon's
// heartbeats). An event is dispatched at a blank line; one without data is dropped.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace liqsph::cli {

struct SseEvent {
  std::string id;     // the last id seen so far in the stream (may be from an earlier event)
  std::string event;  // "message" when the event named none
  std::string data;
};

class SseParser {
 public:
  // Consumes a chunk and returns the events it completed.
  std::vector<SseEvent> feed(std::string_view chunk);

  // What a reconnect sends as Last-Event-ID ("" before any id).
  const std::string& last_event_id() const { return last_id_; }
  // The reconnection delay the stream asked for with `retry:`, in ms.
  std::optional<std::int64_t> retry_ms() const { return retry_ms_; }

 private:
  void line(std::string_view l, std::vector<SseEvent>& out);

  std::string pending_;  // an incomplete line
  bool skip_lf_ = false; // the previous chunk ended in CR: a leading LF belongs to it
  std::size_t bom_seen_ = 0;  // bytes of a leading UTF-8 BOM matched so far
  std::string event_, data_, last_id_;
  bool has_data_ = false;
  std::optional<std::int64_t> retry_ms_;
};

}  // namespace liqsph::cli
