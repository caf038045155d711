#include "core/sim/openmp_runtime.hpp"

#include <omp.h>
#include <sched.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <thread>

namespace liqsph {

void adopt_bounded_openmp_wait(char** argv) {
  if (std::getenv("OMP_WAIT_POLICY") || std::getenv("GOMP_SPINCOUNT")) return;  // the user's choice
  ::setenv("GOMP_SPINCOUNT", kBoundedSpinCount, 1);
  // The new image loads libgomp afresh, which then reads GOMP_SPINCOUNT; the variable is
  // set now, so that image returns above and does not exec again.
  ::execv("/proc/self/exe", argv);
  std::fprintf(stderr,
               "warning: cannot restart with GOMP_SPINCOUNT=%s (%s); idle OpenMP threads will spin 300000 times. "
               "Set GOMP_SPINCOUNT=%s (or OMP_WAIT_POLICY=passive) in the environment.\n",
               kBoundedSpinCount, std::strerror(errno), kBoundedSpinCount);
}

int available_cores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (::sched_getaffinity(0, sizeof set, &set) == 0) {
    const int n = CPU_COUNT(&set);
    if (n > 0) return n;
  }
  const unsigned n = std::thread::hardware_concurrency();
  return n > 0 ? static_cast<int>(n) : 1;
}

std::string team_size_problem() {
  const int team = omp_get_max_threads();
  if (team <= kMaxThreads) return {};
  return "OpenMP would start " + std::to_string(team) + " threads (OMP_NUM_THREADS); a run takes at most " +
         std::to_string(kMaxThreads);
}

double team_cpu_seconds() {
  double total = 0.0;
#pragma omp parallel reduction(+ : total)
  {
    timespec ts{};
    if (::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts) == 0) total += static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
  }
  return total;
}

}  // namespace liqsph
