// The engine in three dimensions: still water stays still, and a dam break (a 2D column
// extruded along a periodic y axis) runs like Martin & Moyce's within the accuracy of a
// 10-particle-high column.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/sim/run.hpp"
#include "core/sim/simulation.hpp"
#include "core/studies/analytic_references.hpp"
#include "tests/validation/memory_sink.hpp"
#include "tests/validation/scenes.hpp"

namespace liqsph {
namespace {

TEST(ThreeD, StillWaterStaysAtRest) {
  const double H = 0.1, dx = 0.01;
  CaseSpec spec = testing::column_3d(0.1, H, dx, 0.1, /*closed=*/true);
  Simulation<3> sim(spec);
  ASSERT_EQ(sim.fluid_count(), 1000u);
  double top0 = 0;
  for (auto i : sim.fluid_slots()) top0 = std::max(top0, sim.particles().x[i][2]);
  while (sim.time() < 0.3) ASSERT_FALSE(sim.step().has_value()) << sim.time();
  double top = 0;
  for (auto i : sim.fluid_slots()) top = std::max(top, sim.particles().x[i][2]);
  const double c = spec.materials[0].sound_speed;
  std::printf("3D still water: max|v| = %.4f m/s, max|rho/rho0-1| = %.4f, top %.4f -> %.4f m\n",
              sim.monitors().max_speed, sim.monitors().max_density_deviation, top0, top);
  // Hydrostatic start and Adami wall pressure: speeds far below sqrt(gH) = 1 m/s, the
  // density within twice the hydrostatic g H / c^2 = 1 %, the surface within half a spacing.
  EXPECT_LT(sim.monitors().max_speed, 0.05 * std::sqrt(9.81 * H));
  EXPECT_LT(sim.monitors().max_density_deviation, 2 * 9.81 * H / (c * c));
  EXPECT_NEAR(top, top0, 0.5 * dx);
  EXPECT_EQ(sim.monitors().wall_crossings, 0);
}

TEST(ThreeD, DamBreakFrontFollowsMartinMoyce) {
  const double H = 0.1, dx = 0.01, g = 9.81;
  CaseSpec spec = testing::column_3d(H, H, dx, 0.6, /*closed=*/false);
  spec.end_time = 2.2 / std::sqrt(g / H);
  ProbeSpec front;
  front.name = "front";
  front.kind = ProbeKind::SurgeFront;
  spec.probes.push_back(front);
  testing::MemorySink sink;
  const RunSummary s = run_case(spec, sink);
  ASSERT_EQ(s.outcome, RunOutcome::Completed) << s.reason;
  const auto series = sink.series("front");
  for (const auto& row : reference::kMartinMoyce) {
    if (row.T > 2.2) continue;
    const double X = testing::at_time(series, row.T / std::sqrt(g / H)) / H;
    std::printf("3D dam break T = %.2f: X = %.3f (exp %.2f)\n", row.T, X, row.X_exp);
    EXPECT_NEAR(X, row.X_exp, 0.15 * row.X_exp) << "T = " << row.T;
  }
}

}  // namespace
}  // namespace liqsph
