// How many events a second the queue of record takes (issue 14 §3, for deploy/SCALING.md):
// JobStore::append_event, one transaction per event as the daemon writes them, from 1 to
// `max writers` threads, each appending to a job of its own (as workers, or the tailers of
// Slurm jobs' event logs, do), into a fresh SQLite file in a temporary folder. Also the file's
// growth per event. The figure bounds how many concurrent runs one daemon can stream.
//   bench_event_insert_rate [events per writer=5000] [payload bytes=200] [max writers=4]
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "server/job_store.hpp"

namespace fs = std::filesystem;

int main(int argc, char** argv) {
  const int per_writer = argc > 1 ? std::atoi(argv[1]) : 5000;
  const int payload = argc > 2 ? std::atoi(argv[2]) : 200;
  const int max_writers = argc > 3 ? std::atoi(argv[3]) : 4;
  // a probe event's shape: {"probe":..., "t":..., "values":[...]}, padded to `payload` bytes
  std::string data = R"({"probe":"centre-3cm","t":1.25,"values":[)";
  while (static_cast<int>(data.size()) < payload - 8) data += "0.123456,";
  data += "0.1]}";
  std::printf("%d events per writer, %zu bytes of data each, one transaction per event\n", per_writer, data.size());
  std::printf("%8s %12s %14s %16s\n", "writers", "seconds", "events/s", "file bytes/event");
  for (int writers = 1; writers <= max_writers; writers *= 2) {
    const fs::path dir = fs::temp_directory_path() / ("liqsph-event-rate-" + std::to_string(::getpid()) + "-" +
                                                      std::to_string(writers));
    fs::create_directories(dir);
    const std::string db = (dir / "liqsphd.sqlite").string();
    double seconds = 0;
    std::uintmax_t bytes = 0;
    {
      liqsphd::JobStore store(db);
      std::vector<std::string> ids;
      for (int w = 0; w < writers; ++w)
        ids.push_back(store.create({"bench", "bench-" + std::to_string(w), "{}", std::nullopt, ""}).first.id);
      const auto t0 = std::chrono::steady_clock::now();
      std::vector<std::thread> threads;
      for (int w = 0; w < writers; ++w)
        threads.emplace_back([&, w] {
          for (int k = 0; k < per_writer; ++k) store.append_event(ids[w], 1, "probe", data);
        });
      for (auto& t : threads) t.join();
      seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
    for (const auto& e : fs::directory_iterator(dir)) bytes += fs::file_size(e.path());
    const double events = static_cast<double>(writers) * per_writer;
    std::printf("%8d %12.3f %14.0f %16.1f\n", writers, seconds, events / seconds, static_cast<double>(bytes) / events);
    std::fflush(stdout);
    fs::remove_all(dir);
  }
}
