// What OpenMP's wait policy costs on a machine that is doing other work (issue 11 §1).
// Runs the dam break (cases/dam-break.json refined to n x n particles) for `steps` steps
// with one OpenMP thread per core, under libgomp's default policy (OMP_WAIT_POLICY unset:
// a waiting thread spins some 300000 times before it sleeps), OMP_WAIT_POLICY=active and
// passive, and bounded spins (GOMP_SPINCOUNT=N, OMP_WAIT_POLICY unset: a waiting thread
// spins N times, then sleeps), each on its own and beside a load of one busy process per
// core (a build, another user's job). libgomp reads the policy when it is loaded, so each
// measurement is a fresh process: this program runs itself as a child.
//   bench_omp_wait_policy [steps=400] [n=40] [repeats=3] [busy processes per core=1]
//                         [policies=default,active,passive,spin3000,spin30000]
#include <omp.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "bench/scaled_dam_break.hpp"
#include "core/sim/openmp_runtime.hpp"
#include "core/sim/simulation.hpp"

using namespace liqsph;
using liqsph::bench::scaled_dam_break;

namespace {

// The child: seconds for `steps` steps after a warm-up, on every core.
int child(int steps, int n) {
  omp_set_num_threads(available_cores());
  Simulation<2> sim(scaled_dam_break(n));
  for (int k = 0; k < 20; ++k) sim.step();
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < steps; ++k) sim.step();
  std::printf("%.6f %zu\n", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
              sim.fluid_count());
  return 0;
}

// One busy process per core, until killed.
std::vector<pid_t> start_load(int cores) {
  std::vector<pid_t> pids;
  for (int i = 0; i < cores; ++i) {
    const pid_t pid = ::fork();
    if (pid == 0) {
      volatile unsigned long x = 0;
      for (;;) x = x + 1;
    }
    pids.push_back(pid);
  }
  return pids;
}

void stop_load(const std::vector<pid_t>& pids) {
  for (pid_t p : pids) ::kill(p, SIGKILL);
  for (pid_t p : pids) ::waitpid(p, nullptr, 0);
}

// Runs the child with `policy` ("default": libgomp's, nothing set; "spinN": GOMP_SPINCOUNT=N;
// else OMP_WAIT_POLICY=policy) and returns its seconds (-1 on failure).
double measure(const char* self, const std::string& policy, int steps, int n, std::size_t& particles) {
  int fd[2];
  if (::pipe(fd) != 0) return -1;
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::dup2(fd[1], 1);
    ::close(fd[0]);
    ::unsetenv("GOMP_SPINCOUNT");
    ::unsetenv("OMP_WAIT_POLICY");
    if (policy.rfind("spin", 0) == 0) ::setenv("GOMP_SPINCOUNT", policy.c_str() + 4, 1);
    else if (policy != "default") ::setenv("OMP_WAIT_POLICY", policy.c_str(), 1);
    const std::string s = std::to_string(steps), m = std::to_string(n);
    ::execl(self, self, "--child", s.c_str(), m.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  ::close(fd[1]);
  char buf[128] = {};
  const auto got = ::read(fd[0], buf, sizeof buf - 1);
  ::close(fd[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  double seconds = -1;
  if (got > 0 && std::sscanf(buf, "%lf %zu", &seconds, &particles) == 2) return seconds;
  return -1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 4 && !std::strcmp(argv[1], "--child")) return child(std::atoi(argv[2]), std::atoi(argv[3]));
  const int steps = argc > 1 ? std::atoi(argv[1]) : 400;
  const int n = argc > 2 ? std::atoi(argv[2]) : 40;
  const int repeats = argc > 3 ? std::atoi(argv[3]) : 3;
  const int load_per_core = argc > 4 ? std::atoi(argv[4]) : 1;
  std::vector<std::string> policies;
  {
    std::string list = argc > 5 ? argv[5] : "default,active,passive,spin3000,spin30000";
    for (std::size_t at = 0; at <= list.size();) {
      const std::size_t comma = std::min(list.find(',', at), list.size());
      if (comma > at) policies.push_back(list.substr(at, comma - at));
      at = comma + 1;
    }
  }
  if (std::find(policies.begin(), policies.end(), "passive") == policies.end())
    policies.push_back("passive");  // the reference column
  const int cores = available_cores();
  std::printf("dam break %d x %d, %d steps, %d threads (one per core), median of %d, load %d busy process(es) a core\n",
              n, n, steps, cores, repeats, load_per_core);
  std::printf("%-22s %-8s %12s %10s\n", "policy", "load", "seconds", "vs passive");
  const std::size_t passive = static_cast<std::size_t>(std::find(policies.begin(), policies.end(), "passive") - policies.begin());
  for (const bool loaded : {false, true}) {
    std::vector<double> medians;
    for (const auto& policy : policies) {
      std::vector<double> t;
      std::size_t particles = 0;
      for (int r = 0; r < repeats; ++r) {
        const auto load = loaded ? start_load(load_per_core * cores) : std::vector<pid_t>{};
        t.push_back(measure(argv[0], policy, steps, n, particles));
        stop_load(load);
      }
      std::sort(t.begin(), t.end());
      medians.push_back(t[t.size() / 2]);
    }
    for (std::size_t i = 0; i < policies.size(); ++i)
      std::printf("%-22s %-8s %12.3f %9.2fx\n", policies[i].c_str(), loaded ? "busy" : "none", medians[i],
                  medians[i] / medians[passive]);
    std::fflush(stdout);
  }
}
