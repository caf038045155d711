// Load benchmark for liqsphd (not a test): 2 jobs run on 2 workers while N pollers hammer
// GET /jobs/{id} and M clients hold the jobs' event streams open. Reports request latency
// percentiles and the solver's slow-down against the same 2 jobs run without load.
//   bench_service_load LIQSPHD CASE.json [pollers=200] [streams=20] [poll_pause_ms=100]
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <thread>

#include "tests/server/http_client.hpp"

using namespace svctest;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

pid_t start_daemon(const std::string& bin, const fs::path& dir, int& port) {
  fs::create_directories(dir);
  const auto port_file = dir / "port";
  const pid_t pid = fork();
  if (pid == 0) {
    setenv("OMP_NUM_THREADS", "1", 1);
    freopen((dir / "log").c_str(), "w", stderr);
    execl(bin.c_str(), bin.c_str(), "--port", "0", "--port-file", port_file.c_str(), "--data-dir",
          (dir / "var").c_str(), "--workers", "2", "--threads-per-worker", "1", "--cores", "2", "--max-streams",
          "100", (char*)nullptr);
    _exit(127);
  }
  while (!fs::exists(port_file)) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  port = std::stoi(slurp(port_file));
  return pid;
}

std::vector<std::string> submit_two(int port, const std::string& text) {
  std::vector<std::string> ids;
  for (int i = 0; i < 2; ++i) ids.push_back(request(port, "POST", "/jobs", text).json()["jobID"]);
  return ids;
}

bool done(int port, const std::string& id, double& wall) {
  auto j = request(port, "GET", "/jobs/" + id).json();
  if (j["status"] == "running" || j["status"] == "accepted") return false;
  wall = j["summary"]["wall_seconds"];
  return true;
}

double pct(std::vector<double>& v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(p / 100.0 * v.size()))];
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s LIQSPHD CASE.json [pollers] [streams] [poll_pause_ms]\n", argv[0]);
    return 1;
  }
  const int pollers = argc > 3 ? std::atoi(argv[3]) : 200;
  const int streams = argc > 4 ? std::atoi(argv[4]) : 20;
  const int pause_ms = argc > 5 ? std::atoi(argv[5]) : 100;
  const std::string text = slurp(argv[2]);
  const auto dir = fs::temp_directory_path() / ("liqsphd-bench-" + std::to_string(getpid()));
  int port = 0;
  const pid_t pid = start_daemon(argv[1], dir, port);

  // Baseline: the two jobs alone.
  double base[2] = {0, 0};
  auto ids = submit_two(port, text);
  for (int k = 0; k < 2; ++k)
    while (!done(port, ids[k], base[k])) std::this_thread::sleep_for(std::chrono::milliseconds(500));

  // Loaded: the same two jobs with pollers and streams.
  ids = submit_two(port, text);
  std::atomic<bool> stop{false};
  std::mutex m;
  std::vector<double> lat;
  std::atomic<long> errors{0}, events{0};
  std::vector<std::thread> threads;
  for (int s = 0; s < streams; ++s)
    threads.emplace_back([&, s] {
      auto r = request(port, "GET", "/jobs/" + ids[s % 2] + "/events", "", {}, 600);
      if (r.status != 200) ++errors;
      events += static_cast<long>(parse_sse(r.body).size());
    });
  for (int p = 0; p < pollers; ++p)
    threads.emplace_back([&, p] {
      std::vector<double> mine;
      while (!stop) {
        const auto t0 = std::chrono::steady_clock::now();
        auto r = request(port, "GET", "/jobs/" + ids[p % 2]);
        mine.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        if (r.status != 200) ++errors;
        std::this_thread::sleep_for(std::chrono::milliseconds(pause_ms));
      }
      std::lock_guard lock(m);
      lat.insert(lat.end(), mine.begin(), mine.end());
    });
  double loaded[2] = {0, 0};
  for (int k = 0; k < 2; ++k)
    while (!done(port, ids[k], loaded[k])) std::this_thread::sleep_for(std::chrono::milliseconds(500));
  stop = true;
  for (auto& t : threads) t.join();
  kill(pid, SIGTERM);
  waitpid(pid, nullptr, 0);
  fs::remove_all(dir);

  const double base_s = (base[0] + base[1]) / 2, load_s = (loaded[0] + loaded[1]) / 2;
  std::printf("pollers %d (pause %d ms), streams %d, requests %zu, errors %ld, stream events %ld\n", pollers, pause_ms,
              streams, lat.size(), errors.load(), events.load());
  std::printf("poll latency ms: p50 %.2f  p90 %.2f  p99 %.2f  max %.2f\n", 1e3 * pct(lat, 50), 1e3 * pct(lat, 90),
              1e3 * pct(lat, 99), 1e3 * pct(lat, 100));
  std::printf("solver wall s per job: alone %.2f, under load %.2f (slow-down %.1f %%)\n", base_s, load_s,
              100.0 * (load_s / base_s - 1.0));
  return 0;
}
