#pragma once
// Starts a real liqsphd on loopback for one test: a free port (the daemon binds port 0 and
// writes the port it got to a file), a fresh temporary data directory, one worker on one
// thread. The binaries' paths come from CMake (LIQSPHD_BIN, LIQSPH_CLI).
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "http_client.hpp"

namespace svctest {

namespace fs = std::filesystem;

inline fs::path make_temp_dir(const std::string& tag) {
  std::random_device rd;
  auto dir = fs::temp_directory_path() / ("liqsphd-test-" + tag + "-" + std::to_string(::getpid()) + "-" +
                                          std::to_string(rd() % 1000000));
  fs::create_directories(dir);
  return dir;
}

inline std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline std::string source_file(const std::string& rel) { return read_text(fs::path(LIQSPH_SOURCE_DIR) / rel); }

// tests/server/data/tiny.json run to `end_time` (snapshots at 0 and at the end).
inline nlohmann::json tiny_case(double end_time) {
  auto doc = nlohmann::json::parse(source_file("tests/server/data/tiny.json"));
  doc["numerics"]["end_time"] = end_time;
  doc["output"]["snapshot_times"] = nlohmann::json::array({0.0, end_time});
  return doc;
}

class Daemon {
 public:
  // address_space_bytes > 0: the daemon runs under that RLIMIT_AS (what `prlimit --as` sets).
  explicit Daemon(fs::path root, std::vector<std::string> extra = {}, rlim_t address_space_bytes = 0)
      : root_(std::move(root)), extra_(std::move(extra)), as_limit_(address_space_bytes) {
    start();
  }
  ~Daemon() {
    if (pid_ > 0) kill9();
  }

  void start() {
    fs::remove(root_ / "port");
    std::vector<std::string> args{LIQSPHD_BIN,
                                  "--port", "0",
                                  "--port-file", (root_ / "port").string(),
                                  "--data-dir", (root_ / "var").string(),
                                  "--cores", "1",
                                  "--threads-per-worker", "1",
                                  "--progress-period", "0.1",
                                  "--heartbeat", "0.3"};
    args.insert(args.end(), extra_.begin(), extra_.end());
    pid_ = ::fork();
    if (pid_ == 0) {
      std::vector<char*> argv;
      for (auto& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      const auto log = (root_ / "daemon.log").string();
      freopen(log.c_str(), "a", stderr);
      ::setenv("OMP_NUM_THREADS", "1", 1);
      if (as_limit_ > 0) {
        const rlimit lim{as_limit_, as_limit_};
        ::setrlimit(RLIMIT_AS, &lim);
      }
      ::execv(argv[0], argv.data());
      _exit(127);
    }
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (!fs::exists(root_ / "port")) {
      int status = 0;
      if (::waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        last_exit_ = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
        throw std::runtime_error("liqsphd exited at start-up: " + read_text(root_ / "daemon.log"));
      }
      if (std::chrono::steady_clock::now() > deadline) throw std::runtime_error("liqsphd did not start");
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    port_ = std::stoi(read_text(root_ / "port"));
  }

  // SIGTERM and wait; returns the exit code (-1 when it had to be killed).
  int terminate(double timeout_s = 30) {
    ::kill(pid_, SIGTERM);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    int status = 0;
    while (::waitpid(pid_, &status, WNOHANG) != pid_) {
      if (std::chrono::steady_clock::now() > deadline) {
        kill9();
        return -1;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    pid_ = -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

  void kill9() {
    ::kill(pid_, SIGKILL);
    int status = 0;
    ::waitpid(pid_, &status, 0);
    pid_ = -1;
  }

  // Reaps the daemon if it has exited, so a crashed one (a zombie until reaped) is not alive.
  bool alive() const {
    if (pid_ <= 0) return false;
    int status = 0;
    if (::waitpid(pid_, &status, WNOHANG) == pid_) {
      pid_ = -1;
      last_exit_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      return false;
    }
    return true;
  }
  int last_exit() const { return last_exit_; }  // of a start() that threw: the daemon's exit code
  std::string log() const { return read_text(root_ / "daemon.log"); }
  int port() const { return port_; }
  pid_t pid() const { return pid_; }  // for /proc/PID/status (memory checks)
  fs::path data_dir() const { return root_ / "var"; }

  Response get(const std::string& target, const Headers& h = {}) const { return request(port_, "GET", target, "", h); }
  Response post(const std::string& target, const std::string& body, const Headers& h = {}) const {
    return request(port_, "POST", target, body, h);
  }
  Response del(const std::string& target, const Headers& h = {}) const { return request(port_, "DELETE", target, "", h); }

  // Polls GET /jobs/{id} until its status is terminal; returns the last status document.
  nlohmann::json wait_done(const std::string& id, double timeout_s = 120, const Headers& h = {}) const {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    for (;;) {
      auto r = get("/jobs/" + id, h);
      if (r.status != 200) throw std::runtime_error("GET /jobs/" + id + " answered " + std::to_string(r.status));
      auto j = r.json();
      const std::string s = j["status"];
      if (s == "successful" || s == "failed" || s == "dismissed") return j;
      if (std::chrono::steady_clock::now() > deadline) throw std::runtime_error("job " + id + " did not finish");
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  }

 private:
  fs::path root_;
  std::vector<std::string> extra_;
  rlim_t as_limit_ = 0;
  mutable pid_t pid_ = -1;
  int port_ = 0;
  mutable int last_exit_ = 0;
};

// Runs the liqsph CLI on a case; returns its exit code.
inline int run_cli(const fs::path& case_file, const fs::path& out_dir) {
  const std::string cmd = std::string("OMP_NUM_THREADS=1 '") + LIQSPH_CLI + "' run '" + case_file.string() +
                          "' --out '" + out_dir.string() + "' --threads 1 --quiet > /dev/null";
  return std::system(cmd.c_str());
}

// tests/server/compare_h5.py with the system interpreter (h5py from Debian).
inline int compare_h5(const std::string& args) {
  const std::string cmd = std::string(LIQSPH_PYTHON) + " '" + LIQSPH_SOURCE_DIR + "/tests/server/compare_h5.py' " + args;
  return std::system(cmd.c_str());
}

inline void write_text(const fs::path& p, const std::string& s) {
  std::ofstream out(p, std::ios::binary);
  out << s;
}

}  // namespace svctest
