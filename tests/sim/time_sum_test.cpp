// The simulation's time is the compensated sum of its steps (Simulation::advance_time, Kahan
// 1965): a fixed step lands on the snapshot times a case asks for, where the plain sum drifts
// by round-off. 1,000 plain steps of 1e-4 s make 0.10000000000000184, and 10,000 make
// 0.9999999999999062: a snapshot a user looks up at t = 1 was not there.
#include <gtest/gtest.h>

#include <vector>

#include "core/sim/run.hpp"
#include "core/sim/simulation.hpp"
#include "tests/validation/case_files.hpp"
#include "tests/validation/memory_sink.hpp"

namespace liqsph {
namespace {

// the service tests' 20 x 20 dam break, fixed dt 1e-4 s to 0.15 s, snapshots at 0, 0.05,
// 0.1 and 0.15 s
CaseSpec tiny() {
  CaseSpec spec = testing::load_case("../tests/server/data/tiny.json");
  spec.threads = 1;
  return spec;
}

TEST(TimeSum, FixedStepsLandOnTheSnapshotTimesTheCaseAskedFor) {
  const CaseSpec spec = tiny();
  ASSERT_FALSE(spec.time_step.adaptive);
  ASSERT_EQ(spec.time_step.fixed_dt, 1e-4);
  testing::MemorySink sink;
  const RunSummary s = run_case(spec, sink);
  ASSERT_EQ(s.outcome, RunOutcome::Completed) << s.reason;
  // exactly, not to a tolerance: the plain sum gives 0.050000000000000405 and
  // 0.10000000000000184 at the middle two
  EXPECT_EQ(sink.snapshot_times, (std::vector<double>{0.0, 0.05, 0.1, 0.15}));
}

// With the adaptive step the run clamps the step before each snapshot time onto it
// (core/sim/run.cpp): that step is added plainly and lands there, whatever carry the steps
// before it left.
TEST(TimeSum, AdaptiveStepsLandOnTheSnapshotTimesToo) {
  CaseSpec spec = tiny();
  spec.time_step.adaptive = true;
  spec.output.snapshot_times = {0.0, 0.0123, 0.05, 0.0777, 0.15};
  testing::MemorySink sink;
  const RunSummary s = run_case(spec, sink);
  ASSERT_EQ(s.outcome, RunOutcome::Completed) << s.reason;
  EXPECT_EQ(sink.snapshot_times, spec.output.snapshot_times);
}

TEST(TimeSum, TwoThousandStepsOfATenThousandthMakeExactlyOneFifth) {
  // the sum itself, on a simulation stepped by hand, where the plain sum already drifts
  // (2,000 steps: 0.1999999999999943)
  CaseSpec spec = tiny();
  spec.end_time = 0.2;
  Simulation<2> sim(spec);
  double plain = 0.0;
  for (int k = 0; k < 2000; ++k) {
    ASSERT_FALSE(sim.step().has_value()) << "step " << k;
    plain += 1e-4;
  }
  EXPECT_NE(plain, 0.2);  // the test can tell: the plain sum is off
  EXPECT_EQ(sim.time(), 0.2);
}

}  // namespace
}  // namespace liqsph
