#pragma once
// When a loop is worth a thread team.
#include <cstdint>

namespace liqsph {

// A loop that does a few flops per particle (a kick, the EOS, the monitors) runs on one
// thread below this many particles: waking the team and meeting at the barrier costs about
// 20 us per region with OMP_WAIT_POLICY=passive (issue 15), more than such a loop takes
// over a few thousand particles at 2-10 ns each. DualSPHysics keeps its small loops serial
// below a size in the same way (its OMP_LIMIT_ constants). Loops over neighbours do 20-100
// times the work per particle and stay parallel.
inline constexpr std::int64_t kLightLoopMinParallel = 10000;

}  // namespace liqsph
