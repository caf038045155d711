// Richardson extrapolation, Roache's GCI, the Pareto front and the next-level prediction
// (core/studies/convergence.hpp) on synthetic tables whose answers are known in closed form.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "core/studies/convergence.hpp"

namespace liqsph::studies {
namespace {

TEST(Richardson, RecoversOrderTwoAndTheLimitOfAPurePowerLaw) {
  auto f = [](double h) { return 1.0 + 0.5 * h * h; };
  const auto e = richardson({{0.04, f(0.04)}, {0.01, f(0.01)}, {0.02, f(0.02)}});  // any order
  EXPECT_NEAR(e.observed_order, 2.0, 1e-9);
  EXPECT_NEAR(e.extrapolated, 1.0, 1e-12);
  // GCI21 = 1.25 |f1 - f2| / |f1| / (2^2 - 1)
  EXPECT_NEAR(e.gci_fine, 1.25 * (f(0.02) - f(0.01)) / f(0.01) / 3.0, 1e-15);
  // Roache's ratio GCI32 / (r^p GCI21) is f1 / f2 for a constant refinement ratio
  EXPECT_NEAR(e.asymptotic_ratio, f(0.01) / f(0.02), 1e-12);
  EXPECT_FALSE(e.oscillatory);
  // three levels cannot check the asymptotic range, and say so
  EXPECT_FALSE(e.asymptotic);
  ASSERT_EQ(e.warnings.size(), 1u);
  EXPECT_NE(e.warnings[0].find("not checked"), std::string::npos);
  // a fourth level observes the same order: asymptotic, no warning
  const auto e4 = richardson({{0.04, f(0.04)}, {0.01, f(0.01)}, {0.02, f(0.02)}, {0.08, f(0.08)}});
  EXPECT_TRUE(e4.asymptotic);
  EXPECT_NEAR(*e4.coarser_order, 2.0, 1e-9);
  EXPECT_TRUE(e4.warnings.empty());
}

// Celik et al. 2008's iteration for a refinement ratio that changes between levels.
TEST(Richardson, RecoversAFractionalOrderWithUnequalRatios) {
  auto f = [](double h) { return 2.0 - 3.0 * std::pow(h, 1.5); };
  const auto e = richardson({{0.1, f(0.1)}, {0.07, f(0.07)}, {0.04, f(0.04)}});
  EXPECT_NEAR(e.observed_order, 1.5, 1e-8);
  EXPECT_NEAR(e.extrapolated, 2.0, 1e-10);
}

TEST(Richardson, FlagsOscillationAndTheNonAsymptoticRange) {
  const auto osc = richardson({{0.01, 1.0}, {0.02, 1.1}, {0.04, 0.95}});
  EXPECT_TRUE(osc.oscillatory);
  EXPECT_FALSE(osc.warnings.empty());
  // a cubic term that still matters on the coarse levels: the order observed on levels 1-3
  // and on 2-4 differ (the leading order, 1, is only reached as h -> 0)
  auto g = [](double h) { return 1.0 + h + 400.0 * h * h * h; };
  const auto far = richardson({{0.025, g(0.025)}, {0.05, g(0.05)}, {0.1, g(0.1)}, {0.2, g(0.2)}});
  EXPECT_FALSE(far.asymptotic);
  EXPECT_GT(*far.coarser_order, far.observed_order);
  bool said = false;
  for (const auto& w : far.warnings) said |= w.find("asymptotic") != std::string::npos;
  EXPECT_TRUE(said);
}

TEST(Richardson, RefusesLevelsThatCannotGiveAnOrder) {
  EXPECT_THROW(richardson({{0.01, 1.0}, {0.01, 1.1}, {0.04, 0.95}}), std::invalid_argument);
  EXPECT_THROW(richardson({{0.01, 1.0}, {0.02, 1.1}}), std::invalid_argument);
  EXPECT_THROW(richardson({{0.01, 1.0}, {0.02, 1.1}, {0.04, 1.2}, {0.02, 1.3}}), std::invalid_argument);
  EXPECT_THROW(richardson({{-0.01, 1.0}, {0.02, 1.1}, {0.04, 1.2}}), std::invalid_argument);
  const auto same = richardson({{0.01, 3.0}, {0.02, 3.0}, {0.04, 3.0}});
  EXPECT_TRUE(same.converged);
  EXPECT_DOUBLE_EQ(same.extrapolated, 3.0);
}

TEST(ParetoFront, KeepsOnlyTheMembersNoOtherBeatsInErrorAndCost) {
  // (error, cost): member 3 is beaten by member 0 (same error, cheaper)
  const std::vector<CostPoint> pts{{0.1, 10}, {0.05, 20}, {0.2, 5}, {0.1, 30}, {0.04, 100}, {0.3, 6}};
  const auto front = pareto_front(pts);
  ASSERT_EQ(front.size(), 4u);
  EXPECT_EQ(front[0], 2u);
  EXPECT_EQ(front[1], 0u);
  EXPECT_EQ(front[2], 1u);
  EXPECT_EQ(front[3], 4u);
}

TEST(NextLevel, ExtrapolatesErrorAsHToThePAndCostAsItsPowerLaw) {
  auto f = [](double h) { return 1.0 + 0.5 * h * h; };
  const std::vector<Level> levels{{0.04, f(0.04)}, {0.02, f(0.02)}, {0.01, f(0.01)}};
  const std::vector<double> cost{0.125, 1.0, 8.0};  // cost ~ h^-3 (2D: particles ~ h^-2, steps ~ h^-1)
  const auto e = richardson(levels);
  const auto next = next_level(e, levels, cost, 2.0);
  EXPECT_NEAR(next.h, 0.005, 1e-15);
  EXPECT_NEAR(next.cost_exponent, 3.0, 1e-12);
  EXPECT_NEAR(next.predicted_cost, 64.0, 1e-9);
  EXPECT_NEAR(next.predicted_error, f(0.005) - 1.0, 1e-12);  // exactly, for a pure power law
}

}  // namespace
}  // namespace liqsph::studies
