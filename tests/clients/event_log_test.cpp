// The run's own event log (clients/cli/event_log.hpp; issue 14 §1): what `liqsph run --events`
// writes for a tailer on a shared file system to follow. A whole short run through the sink
// must log every output the run made, in order, as complete JSON lines with consecutive seq,
// header first and end last, the end carrying the run's summary; lines wait for the flush
// period, but the header and the end are on disk at once; a second run appends.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "api/case_parser.hpp"
#include "clients/cli/event_log.hpp"
#include "core/sim/run.hpp"
#include "tests/validation/memory_sink.hpp"

namespace fs = std::filesystem;

namespace {

std::vector<nlohmann::json> read_lines(const fs::path& file) {
  std::vector<nlohmann::json> out;
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) out.push_back(nlohmann::json::parse(line));  // throws on a broken line
  return out;
}

liqsph::CaseSpec tiny_case() {
  std::ifstream in(std::string(LIQSPH_SOURCE_DIR) + "/tests/server/data/tiny.json");
  std::stringstream text;
  text << in.rdbuf();
  return liqsph::api::parse_case(text.str());
}

struct TempDir {
  fs::path path = fs::temp_directory_path() / ("liqsph-event-log-" + std::to_string(::getpid()));
  TempDir() { fs::create_directories(path); }
  ~TempDir() { fs::remove_all(path); }
};

TEST(EventLog, AWholeRunIsLoggedInOrderHeaderFirstEndLast) {
  TempDir dir;
  const fs::path file = dir.path / "sub" / "events.ndjson";  // its folder is made
  liqsph::testing::MemorySink memory;
  liqsph::RunSummary summary;
  int progress_calls = 0;
  {
    liqsph::cli::EventLogSink log(memory, file, 3600.0);  // nothing but header and end flushes by itself
    auto progress = [&](const liqsph::Progress& p) {
      log.progress(p);
      ++progress_calls;
      return true;
    };
    summary = liqsph::run_case(tiny_case(), log, progress, 0.0);
    EXPECT_EQ(read_lines(file).size(), 1u) << "only the header is flushed before the end";
    log.end(liqsph::cli::end_status(summary.outcome), summary.reason, &summary);
    EXPECT_EQ(static_cast<std::size_t>(log.events()), read_lines(file).size()) << "the end flushes everything";
  }
  ASSERT_EQ(summary.outcome, liqsph::RunOutcome::Completed);
  const auto lines = read_lines(file);
  ASSERT_GE(lines.size(), 3u);
  std::map<std::string, int> count;
  for (std::size_t k = 0; k < lines.size(); ++k) {
    EXPECT_EQ(lines[k]["seq"], static_cast<int>(k + 1));
    EXPECT_TRUE(lines[k]["at"].is_number());
    ++count[lines[k]["type"].get<std::string>()];
  }
  EXPECT_EQ(lines.front()["type"], "header");
  EXPECT_EQ(lines.front()["data"]["case_name"], "tiny-dam-break");
  EXPECT_EQ(lines.front()["data"]["fluid_particles"], 400);
  EXPECT_EQ(lines.back()["type"], "end");
  EXPECT_EQ(lines.back()["data"]["status"], "successful");
  EXPECT_EQ(lines.back()["data"]["summary"]["steps"], summary.steps);
  // every output of the run, once: 4 snapshots (t = 0, 0.05, 0.1, 0.15), each probe sampling
  // instant (an event holds one instant's samples of every probe), each progress report
  EXPECT_EQ(count["snapshot"], 4);
  EXPECT_EQ(static_cast<std::size_t>(count["snapshot"]), memory.snapshot_times.size());
  EXPECT_EQ(count["progress"], progress_calls);
  std::size_t samples = 0;
  double last_time = -1;
  for (const auto& l : lines)
    if (l["type"] == "probe")
      for (const auto& s : l["data"]["samples"]) {
        ++samples;
        EXPECT_GE(s["time"].get<double>(), last_time);
        last_time = s["time"].get<double>();
      }
  EXPECT_EQ(samples, memory.samples.size());
  EXPECT_GT(samples, 100u);  // probe_interval 0.002 s over 0.15 s, two probes
  int index = 0;
  for (const auto& l : lines) {
    if (l["type"] == "snapshot") {
      EXPECT_EQ(l["data"]["index"], index++);
    }
  }
}

TEST(EventLog, LinesWaitForTheFlushPeriodAndASecondRunAppends) {
  TempDir dir;
  const fs::path file = dir.path / "events.ndjson";
  liqsph::testing::MemorySink memory;
  liqsph::RunHeader header;
  header.case_name = "first";
  {
    liqsph::cli::EventLogSink log(memory, file, 3600.0);
    log.begin(header);
    liqsph::Progress p;
    p.time = 0.5, p.end_time = 1.0, p.step = 10;
    log.progress(p);
    log.progress(p);
    EXPECT_EQ(read_lines(file).size(), 1u);  // the header only: the progress waits
  }
  EXPECT_EQ(read_lines(file).size(), 3u) << "closing the sink flushes what waits";
  {
    liqsph::cli::EventLogSink log(memory, file, 0.0);  // every line at once
    header.case_name = "second";
    log.begin(header);
    liqsph::Progress p;
    log.progress(p);
    EXPECT_EQ(read_lines(file).size(), 5u);
    log.end("failed", "stopped for the test", nullptr);
  }
  const auto lines = read_lines(file);
  ASSERT_EQ(lines.size(), 6u);
  EXPECT_EQ(lines[3]["data"]["case_name"], "second");
  EXPECT_EQ(lines[3]["seq"], 1);  // seq counts within each run
  EXPECT_EQ(lines[5]["data"]["status"], "failed");
  EXPECT_EQ(lines[5]["data"]["message"], "stopped for the test");
  EXPECT_FALSE(lines[5]["data"].contains("summary"));
}

TEST(EventLog, AFileThatCannotBeOpenedIsRefusedByName) {
  TempDir dir;
  liqsph::testing::MemorySink memory;
  const fs::path blocked = dir.path / "a-file";
  std::ofstream(blocked).put('x');
  try {
    liqsph::cli::EventLogSink log(memory, blocked / "events.ndjson");
    FAIL() << "opened a log under a file";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("a-file/events.ndjson"), std::string::npos) << e.what();
  }
}

TEST(EventLog, OutcomesAreSpelledAsTheDaemonSpellsThem) {
  EXPECT_STREQ(liqsph::cli::end_status(liqsph::RunOutcome::Completed), "successful");
  EXPECT_STREQ(liqsph::cli::end_status(liqsph::RunOutcome::Unstable), "failed");
  EXPECT_STREQ(liqsph::cli::end_status(liqsph::RunOutcome::Cancelled), "failed");
  EXPECT_STREQ(liqsph::cli::end_status(liqsph::RunOutcome::Suspended), "suspended");
}

}  // namespace
