#pragma once
// The service's own limits on a valid case, checked before it is queued: a case the engine
// accepts may still be too big for this daemon (particles, simulated time, steps, probes,
// line-probe samples, snapshot values, estimated result bytes). Each breach is a Violation
// with the JSON pointer of the input to change; the route answers 422 limit-exceeded.
// Every estimate is a double that saturates at +inf: nothing wraps around.
#include <vector>

#include "api/validation_error.hpp"
#include "core/case_spec.hpp"
#include "server/config.hpp"

namespace liqsphd {

double estimated_particles(const liqsph::CaseSpec& spec);

// What a run of the case will write, estimated before any work.
struct ResultEstimate {
  double particles = 0;
  double snapshots = 0;        // snapshot_times + the final snapshot of a stopped run
  double snapshot_values = 0;  // doubles stored in all snapshots
  double probe_records = 0;    // probe samples per probe over the run
  double probe_values = 0;     // doubles stored in all probe histories (time stamps included)
  double bytes = 0;            // 8 x (snapshot_values + probe_values)
};
ResultEstimate estimate_results(const liqsph::CaseSpec& spec, long max_steps);

std::vector<liqsph::api::Violation> admission_violations(const liqsph::CaseSpec& spec, const Limits& limits);

}  // namespace liqsphd
