// Water at rest (issue 9 §3).
//  - The hydrostatic start is in discrete balance (core/scene/hydrostatic.hpp): m = rho V,
//    the exact Tait profile for g / M. A closed tank's interior starts with zero net force
//    to round-off, and so do the rows by its floor and side walls (Adami walls weigh
//    m_w = rho_w V_w, core/physics/pre_pass.hpp).
//  - The profile's pieces against their closed forms.
//  - A damped settling before t = 0 (numerics.initial_settling) removes what the profile
//    cannot balance, the surface rows and the corners: with it (and h = 1.3 dx) the tank
//    starts at rest and stays there.
//  - The tank under the JSON defaults (h = 1.21 dx, alpha = 0.01, the automatic settling)
//    is long_rest_test.cpp; its 60 s hold is bench/still_water_rest.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/scene/hydrostatic.hpp"
#include "core/sim/simulation.hpp"
#include "tests/validation/scenes.hpp"

namespace liqsph {
namespace {

constexpr double kG = 9.81;

// A W x H tank of still water, c0 = 10 sqrt(g H), mu = 1e-3 Pa s, every option at its default.
CaseSpec tank(double W, double H, double dx) { return testing::still_tank(W, H, dx, 10 * std::sqrt(kG * H), 1e-3); }

TEST(HydrostaticProfile, TaitPressureSolvesDpDdEqualsRhoG) {
  const double rho0 = 1000, c0 = 20, gamma = 7, B = rho0 * c0 * c0 / gamma;
  for (double d : {0.01, 0.3, 3.0}) {
    const double e = 1e-6, p = tait_hydrostatic_pressure(rho0, B, gamma, kG, d);
    const double dpdd = (tait_hydrostatic_pressure(rho0, B, gamma, kG, d + e) -
                         tait_hydrostatic_pressure(rho0, B, gamma, kG, d - e)) / (2 * e);
    EXPECT_NEAR(dpdd / (tait_density(rho0, B, gamma, p) * kG), 1.0, 1e-6) << d;
    // Above the linear profile by about (rho0 g d)^2 / (2 rho0 c0^2)
    const double lin = rho0 * kG * d;
    EXPECT_NEAR((p - lin) / (lin * lin / (2 * rho0 * c0 * c0)), 1.0, 0.05 + 0.1 * d) << d;
  }
  // gamma = 1: p = B (exp(rho0 g d / B) - 1)
  EXPECT_NEAR(tait_hydrostatic_pressure(rho0, 4e5, 1.0, kG, 2.0), 4e5 * std::expm1(1000 * kG * 2 / 4e5), 1e-6);
}

TEST(HydrostaticProfile, LatticeGradientMomentTendsToOne) {
  // A lattice sum, so not exactly 1 at the default h = 1.05 dx; the continuum limit at large h.
  const double m105 = lattice_gradient_moment(KernelKind::Quintic, 2, 1.05);
  std::printf("quintic 2D gradient moment: h = 1.05 dx %.8f, 1.3 dx %.8f, 2 dx %.8f; 3D 1.05 dx %.8f\n", m105,
              lattice_gradient_moment(KernelKind::Quintic, 2, 1.3), lattice_gradient_moment(KernelKind::Quintic, 2, 2.0),
              lattice_gradient_moment(KernelKind::Quintic, 3, 1.05));
  EXPECT_GT(std::abs(m105 - 1.0), 1e-5);
  EXPECT_LT(std::abs(m105 - 1.0), 1e-2);
  for (KernelKind k : {KernelKind::Quintic, KernelKind::CubicSpline, KernelKind::WendlandC2, KernelKind::Gaussian})
    for (int dim : {2, 3}) EXPECT_NEAR(lattice_gradient_moment(k, dim, 2.5), 1.0, 5e-3) << static_cast<int>(k) << dim;
}

struct StartForces {
  double interior = 0, by_walls = 0, surface = 0;  // max |a| / g
};

StartForces start_forces(const CaseSpec& c, double W, double H) {
  Simulation<2> sim(c);
  const auto& P = sim.particles();
  const double reach = 3 * sim.smoothing_length();
  StartForces f;
  for (auto i : sim.fluid_slots()) {
    const double x = P.x[i][0], y = P.x[i][1], a = P.a[i].norm() / kG;
    const bool near_surface = y > H - reach, near_wall = x < reach || x > W - reach || y < reach;
    double& slot = near_surface ? f.surface : near_wall ? f.by_walls : f.interior;
    slot = std::max(slot, a);
  }
  return f;
}

TEST(BalancedStart, ATankStartsWithZeroNetForceBelowItsSurfaceRows) {
  const double W = 0.5, H = 0.3;
  const StartForces f = start_forces(tank(W, H, 0.01), W, H);
  std::printf("max |a|/g at t = 0: interior %.3e, rows by the walls %.3e, surface rows %.3e\n", f.interior, f.by_walls,
              f.surface);
  // The naive start (m = rho0 V, p = rho0 g d) gives 3e-2 g inside and 0.27 g by the walls.
  EXPECT_LT(f.interior, 1e-5);
  EXPECT_LT(f.by_walls, 1e-3);
  // The surface rows see half a kernel: they settle, the test only bounds them.
  EXPECT_LT(f.surface, 0.2);
}

// numerics.initial_settling (core/sim/settling.cpp): two damped seconds before t = 0 let
// the surface rows and corners find the equilibrium no profile gives them. The run then
// starts at t = 0, at rest, with no displacement and every net force small, and held for
// 2 s it stays below 1e-3 sqrt(g H), where the same tank without the settling passes 1e-2.
// At h = 1.3 dx: at the default h = 1.05 dx the loaded square lattice is itself unstable
// (measured: the settled state keeps 5.9e-3 g and leaves rest at 2.3e-2 sqrt(g H) within
// 2 s, with or without density diffusion and artificial viscosity; bench/RESULTS.md).
TEST(InitialSettling, StartsTheTankAtRestAndKeepsItThere) {
  const double W = 0.5, H = 0.3, dx = 0.01, scale = std::sqrt(kG * H);
  auto hold = [&](bool settled, double& a_start, double& v_max) {
    CaseSpec c = tank(W, H, dx);
    c.smoothing_ratio = 1.3;
    if (settled) c.initial_settling = SettlingSpec{2.0, 0.1};
    c.threads = 1;
    Simulation<2> sim(c);
    EXPECT_EQ(sim.time(), 0.0);
    EXPECT_EQ(sim.steps(), 0);
    const auto& P = sim.particles();
    a_start = v_max = 0;
    for (auto i : sim.fluid_slots()) {
      a_start = std::max(a_start, P.a[i].norm() / kG);
      EXPECT_EQ(P.v[i].norm(), 0.0);
      EXPECT_EQ(P.disp[i].norm(), 0.0);
    }
    while (sim.time() < 2.0 - 1e-9) {
      const auto stop = sim.step();
      ASSERT_FALSE(stop.has_value()) << stop->message;
      if (sim.steps() % 10 == 0)
        for (auto i : sim.fluid_slots()) v_max = std::max(v_max, P.v[i].norm() / scale);
    }
  };
  double a_raw = 0, v_raw = 0, a_settled = 0, v_settled = 0;
  hold(false, a_raw, v_raw);
  hold(true, a_settled, v_settled);
  std::printf("max |a|/g at t = 0: %.3e without settling, %.3e after; max |v|/sqrt(gH) over 2 s: %.3e, %.3e\n", a_raw,
              a_settled, v_raw, v_settled);
  EXPECT_LT(a_settled, 1e-2 * a_raw);
  EXPECT_GT(v_raw, 1e-2);
  EXPECT_LT(v_settled, 1e-3);
}

}  // namespace
}  // namespace liqsph
