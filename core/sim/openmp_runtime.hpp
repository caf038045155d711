#pragma once
// How the programs (liqsph, liqsphd, benchmarks) set up OpenMP for full speed on a machine
// that is doing other work too (issue 11 §1).
//
// GCC's libgomp, by default, spins a thread that waits at a barrier or for work for some
// 300000 iterations before it sleeps. With as many threads as cores and anything else
// running, those spinning threads take the cores from the threads that have work: the demo
// dam break took 200 s instead of 17 s. OMP_WAIT_POLICY=passive makes waiting threads sleep
// at once, but then every parallel region wakes its team from sleep: on 1,600 particles a
// step of some 370 us on 2 threads spent 10 % of it so (issue 15). A bounded spin,
// GOMP_SPINCOUNT=1000 (a waiting thread spins 1000 times, some tens of microseconds, then
// sleeps), keeps a team awake between the regions of one step and still yields a loaded
// core: against passive, 0.95x the time on an idle machine, 0.89x beside one busy process
// per core and 1.10x beside two, where libgomp's default took 34x (bench/RESULTS.md,
// bench_omp_wait_policy). libgomp reads its environment in a constructor, when it is loaded,
// before main() runs: a setenv() in main() comes too late, so the program starts itself
// again (execv of /proc/self/exe) with the variable set.
#include <string>

namespace liqsph {

// Call first thing in main(), before any thread, file or signal handler exists. Unless the
// user chose a policy (OMP_WAIT_POLICY or GOMP_SPINCOUNT set), sets GOMP_SPINCOUNT to
// kBoundedSpinCount and re-executes the program with the same arguments; returns only when
// nothing needs to change, or when the re-exec failed (then with a warning on stderr,
// running as it is).
inline constexpr const char* kBoundedSpinCount = "1000";
void adopt_bounded_openmp_wait(char** argv);

// The cores this process may run on (its CPU affinity mask, which taskset, cgroups' cpusets
// and container runtimes narrow), at least 1; std::thread::hardware_concurrency() counts
// every core of the machine instead.
int available_cores();

// CPU seconds the calling thread's OpenMP team has used, summed over its threads (each
// reads its own CLOCK_THREAD_CPUTIME_ID in one parallel region). libgomp keeps one pool of
// threads per thread that starts parallel regions, so for a daemon worker this counts its
// own run only, which the process's CPU time cannot. Call with the team size the run uses.
double team_cpu_seconds();

// The most threads a run takes: the case schema's numerics.threads bound. libgomp itself
// crashed (SIGSEGV in GOMP_parallel) on a team of 99999 from OMP_NUM_THREADS.
inline constexpr int kMaxThreads = 4096;

// "" when the team OpenMP starts now (omp_get_max_threads(), from omp_set_num_threads or
// OMP_NUM_THREADS) is within kMaxThreads; else what is wrong, naming OMP_NUM_THREADS.
std::string team_size_problem();

}  // namespace liqsph
