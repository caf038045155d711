// The SSE parser against the event-stream grammar (WHATWG HTML, "Parsing an event stream")
// and the daemon's own framing (server/stream_session.cpp: retry, id/event/data, heartbeats).
#include <gtest/gtest.h>

#include "clients/cli/sse_parser.hpp"

namespace liqsph::cli {
namespace {

TEST(SseParser, ParsesTheDaemonsFramingWithHeartbeatsAndRetry) {
  SseParser p;
  const auto events = p.feed(
      "retry: 2000\n\n"
      "id: 1\nevent: progress\ndata: {\"time\":0.1}\n\n"
      ": heartbeat\n\n"
      "id: 2\nevent: end\ndata: {\"status\":\"successful\"}\n\n");
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].id, "1");
  EXPECT_EQ(events[0].event, "progress");
  EXPECT_EQ(events[0].data, "{\"time\":0.1}");
  EXPECT_EQ(events[1].event, "end");
  EXPECT_EQ(p.last_event_id(), "2");
  ASSERT_TRUE(p.retry_ms());
  EXPECT_EQ(*p.retry_ms(), 2000);
}

TEST(SseParser, AnyChunkingGivesTheSameEvents) {
  const std::string stream = "id: 7\r\nevent: probe\r\ndata: a\r\ndata: b\r\n\r\nid: 8\rdata:c\r\r";
  for (std::size_t cut = 0; cut <= stream.size(); ++cut) {
    SseParser p;
    auto events = p.feed(stream.substr(0, cut));
    const auto rest = p.feed(stream.substr(cut));
    events.insert(events.end(), rest.begin(), rest.end());
    ASSERT_EQ(events.size(), 2u) << "cut at " << cut;
    EXPECT_EQ(events[0].data, "a\nb");  // data lines join with LF
    EXPECT_EQ(events[0].event, "probe");
    EXPECT_EQ(events[1].id, "8");
    EXPECT_EQ(events[1].event, "message");  // the default type
    EXPECT_EQ(events[1].data, "c");         // no space after the colon
  }
  // one byte at a time, a CR LF split across two chunks included
  SseParser p;
  std::vector<SseEvent> events;
  for (char ch : stream) {
    auto e = p.feed(std::string(1, ch));
    events.insert(events.end(), e.begin(), e.end());
  }
  EXPECT_EQ(events.size(), 2u);
}

TEST(SseParser, EdgeCasesOfTheGrammar) {
  SseParser p;
  auto e = p.feed(
      "\xEF\xBB\xBF"         // a byte-order mark before the first field
      "data\n\n"             // a field name without colon: empty data, still an event
      "event: lonely\n\n"    // no data: nothing dispatched
      "id: 3\nid\ndata: x\n\n"  // a bare "id" resets the last event id to empty
      "data:  two spaces\nunknown: field\n\n"
      "retry: soon\n\n"      // not digits: ignored
      "data: unfinished");   // no blank line yet: not dispatched
  ASSERT_EQ(e.size(), 3u);
  EXPECT_EQ(e[0].data, "");
  EXPECT_EQ(e[0].event, "message");
  EXPECT_EQ(e[1].id, "");
  EXPECT_EQ(e[1].data, "x");
  EXPECT_EQ(e[2].data, " two spaces");  // only one leading space is removed
  EXPECT_FALSE(p.retry_ms());
  EXPECT_EQ(p.feed("\n\n").at(0).data, "unfinished");
  SseParser q;
  // half a BOM is text: the field is then named "\xEF\xBB" "data", unknown, so no event
  EXPECT_TRUE(q.feed("\xEF\xBB" "data: y\n\n").empty());
}

}  // namespace
}  // namespace liqsph::cli
