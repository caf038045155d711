// Stalled-stream benchmark for liqsphd (not a test): one job runs while N clients hold its
// event stream open and never read (small receive buffers; a client the daemon drops
// reconnects at once, from the start of the log). Compared with the same job and no
// clients, runs interleaved, a fresh daemon and data directory for each run:
//   - the solver's wall time (the job summary's wall_seconds),
//   - the daemon's peak RSS (VmHWM) above its idle RSS (VmRSS before the job),
//   - the daemon's CPU time (utime + stime), which includes the HTTP threads'.
//   bench_stalled_streams LIQSPHD CASE.json [clients=64] [end_time=5] [repeats=3] [threads=1]
// The case gets a probe sample every 1e-3 s and a 100-point line probe (about 6 KB an
// event), so that a stalled client has a large log to fall behind on.
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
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

pid_t start_daemon(const std::string& bin, const fs::path& dir, int threads, int& port) {
  fs::create_directories(dir);
  const auto port_file = dir / "port";
  const auto t = std::to_string(threads);
  const pid_t pid = fork();
  if (pid == 0) {
    setenv("OMP_NUM_THREADS", t.c_str(), 1);
    setenv("GOMP_SPINCOUNT", "1000", 1);  // as deploy/liqsphd.service sets it
    freopen((dir / "log").c_str(), "w", stderr);
    execl(bin.c_str(), bin.c_str(), "--port", "0", "--port-file", port_file.c_str(), "--data-dir",
          (dir / "var").c_str(), "--workers", "1", "--threads-per-worker", t.c_str(), "--cores", "2",
          "--max-streams", "200", (char*)nullptr);
    _exit(127);
  }
  while (!fs::exists(port_file)) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // the port file is written before listen returns
  port = std::stoi(slurp(port_file));
  return pid;
}

long status_kib(pid_t pid, const std::string& key) {
  const auto s = slurp("/proc/" + std::to_string(pid) + "/status");
  const auto at = s.find(key + ":");
  return at == std::string::npos ? -1 : std::stol(s.substr(at + key.size() + 1));
}

double cpu_seconds(pid_t pid) {
  const auto s = slurp("/proc/" + std::to_string(pid) + "/stat");
  std::istringstream in(s.substr(s.rfind(')') + 2));
  std::string field;
  unsigned long utime = 0, stime = 0;
  for (int i = 3; i <= 15 && in >> field; ++i) {
    if (i == 14) utime = std::stoul(field);
    if (i == 15) stime = std::stoul(field);
  }
  return static_cast<double>(utime + stime) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

int stalled_client(int port, const std::string& target) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  const int small = 2048;
  ::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &small, sizeof small);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    ::close(fd);
    return -1;
  }
  send_all(fd, build_request("GET", target, "", {}));
  return fd;
}

struct Run {
  double wall = 0, cpu = 0;
  long idle_kib = 0, peak_kib = 0;
  int reconnects = 0;
};

Run run_once(const std::string& bin, const std::string& case_text, int clients, int threads, const fs::path& dir) {
  int port = 0;
  const pid_t pid = start_daemon(bin, dir, threads, port);
  Run r;
  r.idle_kib = status_kib(pid, "VmRSS");
  const std::string id = request(port, "POST", "/jobs", case_text).json()["jobID"];
  const std::string target = "/jobs/" + id + "/events";
  std::vector<int> fds;
  for (int i = 0; i < clients; ++i) fds.push_back(stalled_client(port, target));
  for (;;) {
    // A client the daemon has closed comes straight back, from the start of the log.
    std::vector<pollfd> p;
    for (int fd : fds) p.push_back({fd, POLLRDHUP, 0});
    ::poll(p.data(), p.size(), 100);
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p[i].revents & (POLLRDHUP | POLLHUP | POLLERR)) {
        ::close(fds[i]);
        fds[i] = stalled_client(port, target);
        ++r.reconnects;
      }
    auto j = request(port, "GET", "/jobs/" + id).json();
    if (j["status"] != "running" && j["status"] != "accepted") {
      if (j["status"] != "successful") std::fprintf(stderr, "job %s: %s\n", id.c_str(), j.dump().c_str());
      r.wall = j["summary"].value("wall_seconds", 0.0);
      break;
    }
  }
  r.peak_kib = status_kib(pid, "VmHWM");
  r.cpu = cpu_seconds(pid);
  for (int fd : fds) ::close(fd);
  ::kill(pid, SIGTERM);
  int st = 0;
  ::waitpid(pid, &st, 0);
  fs::remove_all(dir);
  return r;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s LIQSPHD CASE.json [clients=64] [end_time=5] [repeats=3] [threads=1]\n", argv[0]);
    return 2;
  }
  const std::string bin = argv[1];
  const int clients = argc > 3 ? std::atoi(argv[3]) : 64;
  const double end_time = argc > 4 ? std::atof(argv[4]) : 5.0;
  const int repeats = argc > 5 ? std::atoi(argv[5]) : 3;
  const int threads = argc > 6 ? std::atoi(argv[6]) : 1;
  auto doc = json::parse(slurp(argv[2]));
  doc["numerics"]["end_time"] = end_time;
  doc["output"]["snapshot_times"] = json::array({0.0, end_time});
  doc["output"]["probe_interval"] = 1e-3;
  doc["probes"].push_back({{"name", "profile"}, {"type", "line"}, {"from", {0.0, 0.01}}, {"to", {0.4, 0.01}},
                           {"samples", 100}, {"fields", {"velocity"}}});
  const std::string text = doc.dump();
  const auto dir = fs::temp_directory_path() / ("liqsphd-bench-stalled-" + std::to_string(getpid()));
  std::vector<double> wall0, wall1, cpu0, cpu1, grow0, grow1;
  std::printf("run  clients  wall_s  cpu_s  idle_MiB  peak_MiB  reconnects\n");
  for (int k = 0; k < repeats; ++k)
    for (int n : {0, clients}) {
      const auto r = run_once(bin, text, n, threads, dir);
      std::printf("%3d  %7d  %6.2f  %5.2f  %8.1f  %8.1f  %10d\n", k + 1, n, r.wall, r.cpu, r.idle_kib / 1024.0,
                  r.peak_kib / 1024.0, r.reconnects);
      std::fflush(stdout);
      (n ? wall1 : wall0).push_back(r.wall);
      (n ? cpu1 : cpu0).push_back(r.cpu);
      (n ? grow1 : grow0).push_back((r.peak_kib - r.idle_kib) / 1024.0);
    }
  const double slow = median(wall1) / median(wall0) - 1;
  std::printf("median solver wall: %.2f s alone, %.2f s with %d stalled clients (%+.1f %%)\n", median(wall0),
              median(wall1), clients, 100 * slow);
  std::printf("median daemon CPU: %.2f s alone, %.2f s with clients\n", median(cpu0), median(cpu1));
  std::printf("median peak RSS above idle: %.1f MiB alone, %.1f MiB with clients\n", median(grow0), median(grow1));
  return 0;
}
