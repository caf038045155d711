// The hard cases where the thesis saw blow-ups, shortened for CI. Each run must either
// finish with a bounded density error and no wall penetration, or stop with a named
// monitor and its reason; a result never carries NaN or Inf.
//   - artificial viscosity in flow confined between walls (thesis §4.3.3, lateral spreading)
//   - steep recovery-of-rigidity slopes at dt = 1e-4 s (§4.3.4, Model 2)
//   - small strain rates at the start of a Bingham run (§3.4)
#include <gtest/gtest.h>

#include <cstdio>

#include "core/sim/run.hpp"
#include "tests/validation/case_files.hpp"
#include "tests/validation/memory_sink.hpp"

namespace liqsph {
namespace {

// Snapshots every tenth of the run, so a stopped run still leaves a trail to inspect.
void shorten(CaseSpec& spec, double end) {
  spec.end_time = end;
  spec.output.snapshot_times.clear();
  for (int k = 0; k <= 4; ++k) spec.output.snapshot_times.push_back(end * k / 4);
  spec.output.probe_interval = end / 50;
}

void print(const char* what, const RunSummary& s) {
  std::printf("%s: %s at t = %.4f s after %ld steps, peak |rho/rho0 - 1| = %.4f, mu_eff %.3g..%.3g Pa s%s%s\n",
              what, s.outcome == RunOutcome::Completed ? "completed" : "stopped", s.time, s.steps,
              s.peak_density_deviation, s.viscosity.min, s.viscosity.max, s.reason.empty() ? "" : ": ",
              s.reason.c_str());
}

// A stop is acceptable only with a monitor that names the cause, and never after NaNs
// have reached a result.
void expect_clean(const testing::MemorySink& sink) {
  EXPECT_TRUE(sink.finished);
  EXPECT_EQ(sink.non_finite_values, 0);
  if (sink.summary.outcome == RunOutcome::Unstable) {
    EXPECT_FALSE(sink.summary.monitor.empty());
    EXPECT_FALSE(sink.summary.reason.empty());
  }
}

// The shipped lateral-spreading set-up (XSPH eps = 0.3, Bingham capped at 1000 Pa s,
// dt = 1e-4 s) stays bounded: |rho/rho0 - 1| < 1 % (Mach < 0.01 at c = 50 m/s) and no
// particle crosses the box.
TEST(HardCaseStability, LateralSpreadingWithXsphStaysBounded) {
  CaseSpec spec = testing::load_case("lateral-spreading-case3.json");
  shorten(spec, 0.5);
  testing::MemorySink sink;
  const RunSummary s = run_case(spec, sink);
  print("lateral spreading, XSPH", s);
  expect_clean(sink);
  EXPECT_EQ(s.outcome, RunOutcome::Completed);
  EXPECT_LT(s.peak_density_deviation, 0.01);
  EXPECT_GT(s.viscosity.max, s.viscosity.min);  // the Bingham law is live
  EXPECT_DOUBLE_EQ(s.viscosity.max, 1000.0);    // at rest the whole layer sits at the cap
}

// The thesis's first attempt: artificial viscosity instead of XSPH for soil confined in
// the box ("particles blow-up ... shortly after the beginning"). Whatever the scheme does,
// it must end bounded or stop with a reason, never in NaNs.
TEST(HardCaseStability, LateralSpreadingWithArtificialViscosityEndsCleanly) {
  CaseSpec spec = testing::load_case("lateral-spreading-case1.json");
  spec.xsph.reset();
  spec.artificial_viscosity = ArtificialViscositySpec{1.0, 2.0, 0.1};
  shorten(spec, 0.5);
  testing::MemorySink sink;
  const RunSummary s = run_case(spec, sink);
  print("lateral spreading, artificial viscosity", s);
  expect_clean(sink);
  if (s.outcome == RunOutcome::Completed) {
    EXPECT_LT(s.peak_density_deviation, spec.limits.max_density_deviation);
  }
}

// Case 3 with Model 2 of Table 4.4, gamma_c lowered so that a short run reaches the
// recovered branch.
CaseSpec steep_recovery() {
  CaseSpec spec = testing::load_case("lateral-spreading-case3-model1.json");
  auto& r = *spec.materials[0].rheology;
  r.recovery->B = 1.1e5;
  r.recovery->C = -1.1e4;
  r.recovery->critical_strain = 0.002;
  r.recovery->max_viscosity = 0.0;  // the thesis's unbounded law
  shorten(spec, 0.6);
  return spec;
}

// Model 2 of Table 4.4 at dt = 1e-4 s: once gamma passes gamma_c the recovered viscosity
// B gamma + C (which the bilinear cap does not bound) climbs past what an explicit step can
// diffuse. The viscous time-step monitor must stop the run, naming the cure, before
// anything blows up.
TEST(HardCaseStability, SteepRecoveryAtCoarseTimeStepStopsOnTheViscousLimit) {
  const CaseSpec spec = steep_recovery();
  testing::MemorySink sink;
  const RunSummary s = run_case(spec, sink);
  print("steep recovery, dt = 1e-4 s", s);
  expect_clean(sink);
  ASSERT_EQ(s.outcome, RunOutcome::Unstable);
  EXPECT_EQ(s.monitor, "viscous_time_step");
  EXPECT_NE(s.reason.find("lower the time step"), std::string::npos);
  EXPECT_GT(s.steps, 10);                     // the recovery, not the start, tripped it
  EXPECT_LT(s.peak_density_deviation, 0.01);  // stopped before the state degraded
}

// The same law with the check switched off: the solver is then on its own, and a blow-up
// must still end on a monitor (density, speed, NaN, wall crossing) with clean results.
TEST(HardCaseStability, SteepRecoveryWithoutTheViscousCheckStillEndsCleanly) {
  CaseSpec spec = steep_recovery();
  spec.limits.max_viscous_dt_ratio = 0.0;
  testing::MemorySink sink;
  const RunSummary s = run_case(spec, sink);
  print("steep recovery, no viscous check", s);
  expect_clean(sink);
}

// Eq. 3.25 as written: mu_eff is infinite at rest. With a fixed dt the first step stops
// on the viscous limit; with an adaptive dt the step collapses below dt_min. The bilinear
// model the thesis adopted for this (§3.4) runs.
TEST(HardCaseStability, UnregularisedBinghamAtRestStopsWithAReason) {
  CaseSpec spec = testing::load_case("gravity-flow-bingham.json");
  spec.materials[0].rheology->regularisation = Regularisation::None;
  shorten(spec, 0.05);
  {
    testing::MemorySink sink;
    const RunSummary s = run_case(spec, sink);
    print("unregularised, fixed dt", s);
    expect_clean(sink);
    ASSERT_EQ(s.outcome, RunOutcome::Unstable);
    EXPECT_EQ(s.monitor, "viscous_time_step");
    EXPECT_EQ(s.steps, 1);
  }
  spec.time_step.adaptive = true;
  spec.time_step.dt_min = 1e-8;
  {
    testing::MemorySink sink;
    const RunSummary s = run_case(spec, sink);
    print("unregularised, adaptive dt", s);
    expect_clean(sink);
    ASSERT_EQ(s.outcome, RunOutcome::Unstable);
    EXPECT_EQ(s.monitor, "time_step");
  }
}

TEST(HardCaseStability, BilinearBinghamStartsFromRestAndStaysBounded) {
  CaseSpec spec = testing::load_case("gravity-flow-bingham.json");
  shorten(spec, 0.25);
  testing::MemorySink sink;
  const RunSummary s = run_case(spec, sink);
  print("bilinear Bingham gravity flow", s);
  expect_clean(sink);
  EXPECT_EQ(s.outcome, RunOutcome::Completed);
  EXPECT_LT(s.peak_density_deviation, 0.05);
  EXPECT_DOUBLE_EQ(s.viscosity.max, 50.0);  // the cap, at rest
  EXPECT_LT(s.viscosity.min, 1.0);          // the collapsing column shears fast
  EXPECT_EQ(s.viscosity.viscous_limited_steps, 0);  // 1e-4 s sits under 0.125 h^2 rho / 50
}

}  // namespace
}  // namespace liqsph
