#pragma once
// A result file never holds a NaN or an infinity: run_case checks each snapshot and each
// probe record before it goes to the sink, and a non-finite value stops the run as
// unstable (monitor "non_finite") with the field, the particle (or probe) and the time,
// instead of being written. The stability monitor sees only x, v and rho after a step;
// this guard also covers t = 0 (a hydrostatic start under an absurd gravity) and every
// derived field (pressure, viscosity, probe interpolations).
#include <optional>
#include <vector>

#include "core/results.hpp"
#include "core/sim/monitors.hpp"

namespace liqsph {

std::optional<StopReason> non_finite_in(const SnapshotView& snapshot);
std::optional<StopReason> non_finite_in(const std::vector<ProbeSample>& samples,
                                        const std::vector<ProbeLayout>& layouts, long step);

}  // namespace liqsph
