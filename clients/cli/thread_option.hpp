#pragma once
// --threads N, read whole: a number from 1 to liqsph::kMaxThreads (the case schema's
// numerics.threads bound), else a usage error that says so. std::atoi read "abc" as 0 and
// "-1" as -1, and the run went on with every core, unannounced; a count past libgomp's
// reach crashed inside it.
#include <charconv>
#include <cstdio>
#include <cstring>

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

}  // namespace liqsph::cli
