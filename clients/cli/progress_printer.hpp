#pragma once
// One progress line per report: simulated time, step, dt, ETA, throughput, monitors.
#include <cstdio>

#include "core/sim/run.hpp"

namespace liqsph::cli {

void print_progress(std::FILE* out, const Progress& p);
void print_summary(std::FILE* out, const RunSummary& s);

}  // namespace liqsph::cli
