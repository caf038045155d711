#pragma once
// How the programs (liqsph, liqsphd, benchmarks) set up OpenMP for full speed on a machine
// that is doing other work too (issue 11 §1).
//
// GCC's libgomp, by default, spins a thread that waits at a barrier or for work for some
// 300000 iterations before it sleeps. With as many threads as cores and anything else
// running, those spinning threads take the cores from the threads that have work: the demo
// dam break took 200 s instead of 17 s. OMP_WAIT_POLICY=passive makes waiting threads sleep
// at once. libgomp reads its environment in a constructor, when it is loaded, before
// main() runs: a setenv() in main() comes too late, so the program starts itself again
// (execv of /proc/self/exe) with the variable set.
namespace liqsph {

// Call first thing in main(), before any thread, file or signal handler exists. Unless the
// user chose a policy (OMP_WAIT_POLICY or GOMP_SPINCOUNT set), sets OMP_WAIT_POLICY=passive
// and re-executes the program with the same arguments; returns only when nothing needs to
// change, or when the re-exec failed (then with a warning on stderr, running as it is).
void adopt_passive_openmp_wait(char** argv);

// The cores this process may run on (its CPU affinity mask, which taskset, cgroups' cpusets
// and container runtimes narrow), at least 1; std::thread::hardware_concurrency() counts
// every core of the machine instead.
int available_cores();

// CPU seconds the calling thread's OpenMP team has used, summed over its threads (each
// reads its own CLOCK_THREAD_CPUTIME_ID in one parallel region). libgomp keeps one pool of
// threads per thread that starts parallel regions, so for a daemon worker this counts its
// own run only, which the process's CPU time cannot. Call with the team size the run uses.
double team_cpu_seconds();

}  // namespace liqsph
