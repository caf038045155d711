#pragma once
// run_case: the whole life of one run, the same for the CLI, the tests and the service.
// Compiles the case, streams snapshots and probe samples to the sink as they are made,
// reports progress, and stops at end_time, at max_steps, on a tripped stability monitor
// (after a last snapshot, so the state that failed can be looked at) or when the progress
// callback asks it to.
#include <functional>

#include "core/case_spec.hpp"
#include "core/results.hpp"
#include "core/sim/monitors.hpp"

namespace liqsph {

struct Progress {
  double time = 0.0, end_time = 0.0, dt = 0.0;  // s
  long step = 0;
  double elapsed_s = 0.0, eta_s = 0.0;
  double particle_steps_per_second = 0.0;
  MonitorValues monitors;
};

// Returns false to cancel the run.
using ProgressFn = std::function<bool(const Progress&)>;

RunSummary run_case(const CaseSpec& spec, ResultSink& sink, const ProgressFn& progress = {},
                    double progress_period_s = 1.0);

}  // namespace liqsph
