// The analytic references of the studies (issue 10 §2) on real runs: the shipped Couette and
// infinite-slope studies, each three levels, run as a user runs them. Measured on this
// machine (bench/RESULTS.md, "Analytic references"):
//   Couette at t = 0.1 s:       L_inf 1.15e-3 / 5.7e-4 / 2.6e-4 of V0, observed order 2.0
//   infinite slope, steady:     L_inf 0.66 % / 0.42 % / 0.31 %; surface velocity 6.952 cm/s,
//                               Richardson 6.946 against the exact 6.947 cm/s
#include <gtest/gtest.h>

#include <cmath>

#include "core/studies/analytic_references.hpp"
#include "tests/validation/study_runner.hpp"

namespace liqsph {
namespace {

TEST(ReferenceStudies, CouetteStartUpConvergesAtSecondOrderToTheMorrisSeries) {
  const testing::StudyRun r = testing::run_shipped_study("couette-refine");
  ASSERT_FALSE(r.table.is_null());
  for (const auto& m : r.table["members"]) EXPECT_EQ(m["outcome"], "completed");
  const auto* early = r.analysis("linf_error_t0.1");
  ASSERT_TRUE(early);
  EXPECT_GE((*early)["observed_order"].get<double>(), 1.7);
  EXPECT_LE((*early)["observed_order"].get<double>(), 2.3);
  EXPECT_LT(r.finest("linf_error_t0.1"), 5e-4);
  EXPECT_LT(r.finest("linf_error_t0.5"), r.finest("linf_error_t0.1"));  // the start-up decays into the line
  std::filesystem::remove_all(r.out);
}

TEST(ReferenceStudies, InfiniteSlopeReachesTheExactSurfaceVelocityOfHamadasViscousReading) {
  const testing::StudyRun r = testing::run_shipped_study("infinite-slope-refine");
  ASSERT_FALSE(r.table.is_null());
  for (const auto& m : r.table["members"]) EXPECT_EQ(m["outcome"], "completed");
  EXPECT_LT(r.finest("linf_error_end"), 0.005);
  EXPECT_LT(r.finest("linf_error_t0.1"), 0.005);
  const double F = 0.411899, nu = 333.5 / 1800, H = 0.25;
  const double exact = reference::infinite_slope_velocity(H, 1.0, F, nu, H);
  const auto* vs = r.analysis("surface_velocity");
  ASSERT_TRUE(vs && (*vs).contains("extrapolated"));
  EXPECT_NEAR((*vs)["extrapolated"].get<double>(), exact, 1e-3 * exact);
  EXPECT_NEAR(r.finest("surface_velocity"), exact, 3e-3 * exact);
  std::filesystem::remove_all(r.out);
}

}  // namespace
}  // namespace liqsph
