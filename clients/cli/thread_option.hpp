#pragma once
// --threads N, read whole: a number from 1 to liqsph::kMaxThreads (the case schema's
// numerics.threads bound), else a usage error that says so. std::atoi read "abc" as 0 and
// "-1" as -1, and the run went on with every core, unannounced; a count past libgomp's
// reach crashed inside it.
#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "core/sim/openmp_runtime.hpp"

namespace liqsph::cli {

// True with `out` set when `text` is such a number; else false, with the reason on stderr.
inline bool parse_thread_count(const char* text, int& out) {
  int n = 0;
  const char* end = text + std::strlen(text);
  const auto [stop, ec] = std::from_chars(text, end, n);
  if (ec != std::errc() || stop != end || n < 1 || n > kMaxThreads) {
    std::fprintf(stderr, "--threads takes a whole number from 1 to %d, not '%s'\n", kMaxThreads, text);
    return false;
  }
  out = n;
  return true;
}

// "" unless OMP_NUM_THREADS is set to what libgomp cannot read: a whole number from 1 up, or
// a comma-separated list of them (the team at each nesting level), spaces around each and
// a '+' allowed. libgomp only warns ("Invalid value") and starts one thread per core, which the
// user did not ask for. An empty value reads as unset; a count past kMaxThreads is
// team_size_problem's to refuse.
inline std::string omp_num_threads_problem() {
  const char* text = std::getenv("OMP_NUM_THREADS");
  if (!text || !*text) return {};
  const char* p = text;
  const char* const end = text + std::strlen(text);
  auto blanks = [&] {
    while (p < end && (*p == ' ' || *p == '\t')) ++p;
  };
  for (;;) {
    blanks();
    if (p < end && *p == '+') ++p;  // strtoul's sign, which libgomp takes
    unsigned long n = 0;
    const auto [stop, ec] = std::from_chars(p, end, n);
    if (ec == std::errc::result_out_of_range) return {};  // a number, too large: team_size_problem says so
    if (ec != std::errc() || n == 0) break;
    p = stop;
    blanks();
    if (p == end) return {};
    if (*p != ',') break;
    ++p;
  }
  return "OMP_NUM_THREADS='" + std::string(text) +
         "' is not a thread count (a whole number from 1, or a comma-separated list of them): libgomp would ignore "
         "it and start one thread per core. Correct or unset it, or pass --threads N";
}

}  // namespace liqsph::cli
