// Following a run's event log as it grows (server/event_log_tailer.hpp; issue 14 §1): whole
// lines only, a line being written left for the next poll, an offset to go on from after a
// restart, bounded reads, malformed lines counted and skipped, a replaced file noticed, and
// a real log from the CLI's writer (clients/cli/event_log.hpp) read back event for event.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "clients/cli/event_log.hpp"
#include "server/event_log_tailer.hpp"
#include "tests/validation/memory_sink.hpp"

namespace fs = std::filesystem;
using liqsphd::EventLogTailer;

namespace {

struct TempFile {
  fs::path dir = fs::temp_directory_path() / ("liqsph-tailer-" + std::to_string(::getpid()));
  fs::path path = dir / "events.ndjson";
  TempFile() { fs::create_directories(dir); }
  ~TempFile() { fs::remove_all(dir); }
  void append(const std::string& text) const {
    std::ofstream out(path, std::ios::app | std::ios::binary);
    out << text;
  }
};

std::string event(int seq, const std::string& type, const std::string& data = "{}") {
  return R"({"seq":)" + std::to_string(seq) + R"(,"type":")" + type + R"(","at":1.5,"data":)" + data + "}\n";
}

TEST(EventLogTailer, ReadsWholeLinesAndLeavesAPartialOneForLater) {
  TempFile f;
  EventLogTailer tail(f.path);
  EXPECT_TRUE(tail.poll().empty()) << "no file yet is no line yet";
  f.append(event(1, "header", R"({"case_name":"x"})"));
  const std::string second = event(2, "progress", R"({"step":10})");
  f.append(second.substr(0, 20));  // the run is writing the second line
  auto lines = tail.poll();
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0].seq, 1);
  EXPECT_EQ(lines[0].type, "header");
  EXPECT_EQ(nlohmann::json::parse(lines[0].data)["case_name"], "x");
  EXPECT_DOUBLE_EQ(lines[0].at, 1.5);
  const auto after_first = tail.offset();
  EXPECT_EQ(after_first, event(1, "header", R"({"case_name":"x"})").size());
  EXPECT_TRUE(tail.poll().empty());
  f.append(second.substr(20) + event(3, "end", R"({"status":"successful"})"));
  lines = tail.poll();
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0].seq, 2);
  EXPECT_EQ(nlohmann::json::parse(lines[0].data)["step"], 10);
  EXPECT_EQ(lines[1].type, "end");
  EXPECT_TRUE(tail.ended());
  EXPECT_EQ(tail.offset(), fs::file_size(f.path));

  // A daemon restarted with the stored offset goes on from there: nothing twice.
  EventLogTailer again(f.path, after_first);
  lines = again.poll();
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0].seq, 2);
}

TEST(EventLogTailer, ReadsAtMostTheBoundButAlwaysOneWholeLine) {
  TempFile f;
  std::string text;
  for (int k = 1; k <= 10; ++k) text += event(k, "probe", R"({"samples":[]})");
  f.append(text);
  const std::size_t one = event(1, "probe", R"({"samples":[]})").size();
  EventLogTailer tail(f.path);
  auto lines = tail.poll(3 * one + 5);
  EXPECT_EQ(lines.size(), 3u);
  lines = tail.poll(1);  // a bound below one line still reads one
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0].seq, 4);
  EXPECT_EQ(tail.poll().size(), 6u);
}

TEST(EventLogTailer, ASuspendedEndIsNotTheLastLine) {
  TempFile f;
  f.append(event(1, "header") + event(2, "end", R"({"status":"suspended"})"));
  EventLogTailer tail(f.path);
  EXPECT_EQ(tail.poll().size(), 2u);
  EXPECT_FALSE(tail.ended());
  f.append(event(1, "header") + event(2, "end", R"({"status":"successful"})"));
  EXPECT_EQ(tail.poll().size(), 2u);
  EXPECT_TRUE(tail.ended());
}

TEST(EventLogTailer, SkipsAndCountsWhatIsNotAnEvent) {
  TempFile f;
  f.append(event(1, "header") + "not json\n" + "[1,2]\n" + R"({"type":"probe"})" + "\n" + event(2, "end"));
  EventLogTailer tail(f.path);
  const auto lines = tail.poll();
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[1].seq, 2);
  EXPECT_EQ(tail.malformed(), 3u);
}

TEST(EventLogTailer, NoticesAFileReplacedByAShorterOne) {
  TempFile f;
  f.append(event(1, "header") + event(2, "progress"));
  EventLogTailer tail(f.path);
  EXPECT_EQ(tail.poll().size(), 2u);
  fs::remove(f.path);
  f.append(event(1, "header"));
  EXPECT_TRUE(tail.poll().empty());
  EXPECT_TRUE(tail.shrank());
}

// What the CLI's writer logs is what the tailer reads, event for event.
TEST(EventLogTailer, ReadsTheLogTheRunWrites) {
  TempFile f;
  liqsph::testing::MemorySink memory;
  liqsph::RunHeader header;
  header.case_name = "written-by-the-run";
  EventLogTailer tail(f.path);
  {
    liqsph::cli::EventLogSink log(memory, f.path, 0.0);
    log.begin(header);
    ASSERT_EQ(tail.poll().size(), 1u) << "the header is on disk at once";
    liqsph::Progress p;
    p.time = 0.25, p.end_time = 1.0, p.step = 7;
    log.progress(p);
    log.end("successful", "", nullptr);
  }
  const auto lines = tail.poll();
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0].type, "progress");
  EXPECT_EQ(lines[0].seq, 2);
  EXPECT_EQ(nlohmann::json::parse(lines[0].data)["step"], 7);
  EXPECT_EQ(lines[1].type, "end");
  EXPECT_EQ(nlohmann::json::parse(lines[1].data)["status"], "successful");
  EXPECT_TRUE(tail.ended());
  EXPECT_EQ(tail.malformed(), 0u);
}

}  // namespace
