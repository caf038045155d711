// The kick and the stability monitors share one parallel region on a team
// (core/sim/simulation_step.cpp, kick_and_watch): each thread watches the particles it has
// just kicked, with no barrier between the two loops. That holds only while both loops take
// the same static schedule over the same fluid slots, and while the monitors' reductions
// go into each thread's own copies. On 2 threads and more fluid particles than
// kLightLoopMinParallel (where the region is shared), the monitors must be exactly the
// values the state after each step gives, and the state the one a single thread steps to
// (the pair sums' order differs between team sizes: to 1e-9 of the largest value).
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "core/parallel_loops.hpp"
#include "core/sim/simulation.hpp"
#include "tests/sim/stirred_state.hpp"

namespace liqsph {
namespace {

using testing::bare_case;

// The shipped still-water tank (Adami walls) at dp = 5 mm, 200 x 100 = 20,000 fluid
// particles, released from p = 0 rather than from the hydrostatic state: every particle
// starts to fall at g, so that a kick left out shows (dt/2 g is some 1e-4 m/s)
CaseSpec falling_tank() {
  CaseSpec spec = bare_case("still-water-tank.json");
  spec.spacing = 0.005;
  spec.hydrostatic_start = false;
  return spec;
}

// What the monitors of a state are, recomputed serially from its particles
MonitorValues watched(const Simulation<2>& sim) {
  const ParticleSet<2>& P = sim.particles();
  MonitorValues m;
  double speed2 = 0, acc2 = 0;
  for (auto i : sim.fluid_slots()) {
    const double r = P.rho[i];
    if (!std::isfinite(r) || !P.x[i].allFinite() || !P.v[i].allFinite()) {
      ++m.non_finite;
      continue;
    }
    m.max_density_deviation = std::max(m.max_density_deviation, std::abs(r / P.rho0[i] - 1.0));
    speed2 = std::max(speed2, P.v[i].squaredNorm());
    acc2 = std::max(acc2, P.a[i].squaredNorm());
    m.max_sound_speed = std::max(m.max_sound_speed, P.c0[i]);
    m.max_kinematic_viscosity = std::max(m.max_kinematic_viscosity, P.mu[i] / r);
  }
  m.max_speed = std::sqrt(speed2);
  m.max_acceleration = std::sqrt(acc2);
  return m;
}

TEST(SharedRegion, OnTwoThreadsTheMonitorsWatchEveryParticleTheKickMoved) {
  constexpr int kSteps = 25;
  omp_set_num_threads(1);
  Simulation<2> one(falling_tank());
  ASSERT_GT(static_cast<std::int64_t>(one.fluid_slots().size()), kLightLoopMinParallel);
  for (int k = 0; k < kSteps; ++k) {
    const auto stop = one.step();
    ASSERT_FALSE(stop.has_value()) << "1 thread, step " << k << ": " << stop->message;
  }

  omp_set_num_threads(2);
  Simulation<2> two(falling_tank());
  for (int k = 0; k < kSteps; ++k) {
    ASSERT_FALSE(two.step().has_value()) << "2 threads, step " << k;
    const MonitorValues expect = watched(two), got = two.monitors();
    const std::string at = "step " + std::to_string(k);
    EXPECT_EQ(got.max_density_deviation, expect.max_density_deviation) << at;
    EXPECT_EQ(got.max_speed, expect.max_speed) << at;
    EXPECT_EQ(got.max_acceleration, expect.max_acceleration) << at;
    EXPECT_EQ(got.max_sound_speed, expect.max_sound_speed) << at;
    EXPECT_EQ(got.max_kinematic_viscosity, expect.max_kinematic_viscosity) << at;
    EXPECT_EQ(got.non_finite, 0) << at;
    EXPECT_EQ(got.left_domain, 0) << at;
  }
  omp_set_num_threads(1);
  EXPECT_GT(two.monitors().max_speed, 0.01) << "the water has started to fall";

  // every particle kicked on both team sizes: the same state to round-off
  ASSERT_EQ(one.steps(), two.steps());
  EXPECT_NEAR(one.time(), two.time(), 1e-12);
  const ParticleSet<2>&P1 = one.particles(), &P2 = two.particles();
  double dv = 0, dx = 0, drho = 0;
  for (auto i : one.fluid_slots()) {
    dv = std::max(dv, (P1.v[i] - P2.v[i]).norm());
    dx = std::max(dx, (P1.x[i] - P2.x[i]).norm());
    drho = std::max(drho, std::abs(P1.rho[i] - P2.rho[i]));
  }
  EXPECT_LT(dv, 1e-9 * one.monitors().max_speed);
  EXPECT_LT(dx, 1e-12);
  EXPECT_LT(drho, 1e-9);

  // both modules timed, once a step each
  for (const char* name : {"integrator.kick", "monitors"}) {
    bool found = false;
    for (const auto& t : two.module_timings())
      if (t.name == name) {
        found = true;
        EXPECT_EQ(t.calls, kSteps) << name;
        EXPECT_GT(t.seconds, 0.0) << name;
      }
    EXPECT_TRUE(found) << name;
  }
}

}  // namespace
}  // namespace liqsph
