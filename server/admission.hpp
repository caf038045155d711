#pragma once
// The service's own limits on a valid case, checked before it is queued: a case the engine
// accepts may still be too big for this daemon (particles, simulated time, steps). Each
// breach is a Violation with the JSON pointer of the input to change.
#include <vector>

#include "api/validation_error.hpp"
#include "core/case_spec.hpp"
#include "server/config.hpp"

namespace liqsphd {

double estimated_particles(const liqsph::CaseSpec& spec);

std::vector<liqsph::api::Violation> admission_violations(const liqsph::CaseSpec& spec, const Limits& limits);

}  // namespace liqsphd
