// Dam break of a water column (thesis section 3.5.2, Table 3.2) against Martin & Moyce
// (1952): surge front X = x/H and column height h/H at T = t sqrt(g/H) = 0.71, 1.39, 2.1,
// 3.2 (Tables 3.3-3.4). Criterion: the root-mean-square error over the four times, for X
// and for h separately, is no worse than that of the thesis's beta = 1 column, within the
// spread that round-off alone gives it. The front is the leading particle of a splashing
// surge, and the run is chaotic there: the same case summed in another order (1 or 2
// threads, with or without fused multiply-adds; issue 15) gave X 0.138-0.160 and h
// 0.026-0.042 against the thesis's 0.151 and 0.040, so the bound is the thesis's plus 10 %.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/sim/run.hpp"
#include "core/studies/analytic_references.hpp"
#include "tests/validation/case_files.hpp"
#include "tests/validation/memory_sink.hpp"

namespace liqsph {
namespace {

constexpr double H = 0.2, g = 9.81;

TEST(DamBreakValidation, FrontAndHeightNoWorseThanThesisBetaOne) {
  CaseSpec spec = testing::load_case("dam-break.json");
  spec.output.snapshot_times.clear();
  testing::MemorySink sink;
  const RunSummary s = run_case(spec, sink);
  ASSERT_EQ(s.outcome, RunOutcome::Completed) << s.reason;
  const auto front = sink.series("front"), height = sink.series("column");
  double eX = 0, eh = 0, tX = 0, th = 0;
  for (const auto& row : reference::kMartinMoyce) {
    const double t = row.T / std::sqrt(g / H);
    const double X = testing::at_time(front, t) / H, h = testing::at_time(height, t) / H;
    std::printf("T = %.2f  X = %.3f (exp %.2f, thesis %.2f)  h = %.3f (exp %.2f, thesis %.3f)\n",
                row.T, X, row.X_exp, row.X_thesis, h, row.h_exp, row.h_thesis);
    eX += std::pow(X - row.X_exp, 2);
    eh += std::pow(h - row.h_exp, 2);
    tX += std::pow(row.X_thesis - row.X_exp, 2);
    th += std::pow(row.h_thesis - row.h_exp, 2);
  }
  const double n = std::size(reference::kMartinMoyce);
  eX = std::sqrt(eX / n), eh = std::sqrt(eh / n), tX = std::sqrt(tX / n), th = std::sqrt(th / n);
  std::printf("RMS error X: %.3f (thesis %.3f)   h: %.3f (thesis %.3f)\n", eX, tX, eh, th);
  EXPECT_LE(eX, 1.1 * tX);
  EXPECT_LE(eh, 1.1 * th);
  // Weak compressibility held: c = 20 m/s gives Mach ~ 0.14; the peak density error, a
  // few particles at the toe when the column lands on the floor, stays under 9 %.
  std::printf("peak |rho/rho0 - 1| = %.4f, peak |v| = %.3f m/s\n", s.peak_density_deviation, s.peak_speed);
  EXPECT_LT(s.peak_density_deviation, 0.09);
  EXPECT_GT(s.peak_speed, 1.5);  // the surge runs at ~ 2 sqrt(gH) = 2.8 m/s at most
  EXPECT_LT(s.peak_speed, 2 * std::sqrt(2 * g * H) + 0.5);
}

// Without artificial viscosity the thesis's run blew up 0.2 s after release (section
// 3.5.2). This solver stops cleanly instead: the density monitor trips before any NaN,
// the stop is reported with its monitor, value, limit and time, and what was recorded up
// to then is kept.
TEST(DamBreakStability, WithoutArtificialViscosityStopsCleanlyWithReason) {
  CaseSpec spec = testing::load_case("dam-break.json");
  spec.artificial_viscosity.reset();
  spec.end_time = 0.3;
  spec.output.snapshot_times = {0.0, 0.1};
  testing::MemorySink sink;
  const RunSummary s = run_case(spec, sink);
  ASSERT_EQ(s.outcome, RunOutcome::Unstable);
  EXPECT_EQ(s.monitor, "density_deviation");
  EXPECT_GT(s.value, spec.limits.max_density_deviation);
  EXPECT_DOUBLE_EQ(s.limit, spec.limits.max_density_deviation);
  EXPECT_GT(s.time, 0.1);
  EXPECT_LT(s.time, 0.25);
  EXPECT_NE(s.reason.find("exceeds the limit"), std::string::npos) << s.reason;
  ASSERT_TRUE(sink.finished);
  // snapshots at 0 and 0.1 s plus the state at the stop, all finite
  ASSERT_EQ(sink.snapshot_times.size(), 3u);
  for (const auto& pos : sink.snapshot_positions)
    for (double v : pos) ASSERT_TRUE(std::isfinite(v));
  EXPECT_FALSE(sink.series("front").empty());
}

}  // namespace
}  // namespace liqsph
