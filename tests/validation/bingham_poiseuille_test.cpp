// Plane Poiseuille flow of a Bingham fluid against its analytic steady profile (plug of
// half-width tau_y / (rho F), parabolic shear zones): the rheology layer end to end
// (strain rate eq. 3.16, gamma-dot eq. 3.26, mu_eff eq. 3.25 capped by the bilinear law,
// variable-viscosity Morris term, adaptive viscous time step).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/sim/simulation.hpp"
#include "core/studies/analytic_references.hpp"
#include "tests/validation/bingham_scene.hpp"
#include "tests/validation/case_files.hpp"

namespace liqsph {
namespace {

struct BinghamCase {
  double F, rho, mu_b, tau_y, W = 1e-3;
};

BinghamCase parameters(const CaseSpec& spec) {
  const auto& r = *spec.materials[0].rheology;
  return {spec.gravity[0], spec.materials[0].density, r.parameters["plastic_viscosity"], r.yield_stress.constant};
}

// max |u - u_ref| over the fluid, relative to the analytic plug speed.
double linf_error(const Simulation<2>& sim, const BinghamCase& b) {
  const auto& P = sim.particles();
  const double u_plug = reference::bingham_poiseuille_velocity(0.5 * b.W, b.F, b.rho, b.mu_b, b.tau_y, b.W);
  double e = 0;
  for (auto i : sim.fluid_slots())
    e = std::max(e, std::abs(P.v[i][0] - reference::bingham_poiseuille_velocity(P.x[i][1], b.F, b.rho, b.mu_b,
                                                                                    b.tau_y, b.W)));
  return e / u_plug;
}

void run_to(Simulation<2>& sim, double t) {
  while (sim.time() < t * (1 - 1e-12)) {
    sim.clamp_next_dt(t - sim.time());
    ASSERT_FALSE(sim.step().has_value());
  }
}

TEST(BinghamPoiseuille, SteadyProfileMatchesTheAnalyticPlugFlow) {
  const CaseSpec spec = testing::load_case("bingham-poiseuille.json");
  const BinghamCase b = parameters(spec);
  Simulation<2> sim(spec);
  ASSERT_EQ(sim.fluid_count(), 200u);
  run_to(sim, 1.0);
  const double e = linf_error(sim, b);
  std::printf("Bingham Poiseuille, cap %g mu_B: L_inf = %.2f %% of the plug speed after %ld steps\n",
              spec.materials[0].rheology->max_viscosity / b.mu_b, 100 * e, sim.steps());
  EXPECT_LT(e, 0.03);
  // The yielded zones carry tau = tau_y + mu_B gamma-dot: at the walls the shear stress is
  // rho F L (the force balance), and mu_eff there is mu_B + tau_y / gamma-dot.
  const auto& P = sim.particles();
  double tau_wall_max = 0, plug_mu_min = 1e300;
  for (auto i : sim.fluid_slots()) {
    const double s = std::abs(P.x[i][1] - 0.5 * b.W);
    if (s > 0.45 * b.W) tau_wall_max = std::max(tau_wall_max, P.mu[i] * P.shear_rate[i]);
    if (s < 0.05 * b.W) plug_mu_min = std::min(plug_mu_min, P.mu[i]);
  }
  const double tau_wall = b.rho * b.F * 0.45 * b.W;  // the stress at the outermost particle rows
  EXPECT_NEAR(tau_wall_max, tau_wall, 0.15 * tau_wall);
  // the plug centre sits on the rigid branch: mu_eff at the cap
  EXPECT_DOUBLE_EQ(plug_mu_min, spec.materials[0].rheology->max_viscosity);
}

// The arithmetic pair viscosity mu_i + mu_j (Morris et al. 1997) lets the capped plug drag
// the sheared zone next to it: the same run is several times further off. This pins why
// rheology runs default to the harmonic mean.
TEST(BinghamPoiseuille, ArithmeticPairViscosityIsWorseAcrossTheYieldSurface) {
  CaseSpec spec = testing::load_case("bingham-poiseuille.json");
  const BinghamCase b = parameters(spec);
  spec.viscosity_harmonic_mean = false;
  Simulation<2> sim(spec);
  run_to(sim, 1.0);
  const double e = linf_error(sim, b);
  std::printf("arithmetic pair viscosity: L_inf = %.2f %% of the plug speed\n", 100 * e);
  EXPECT_GT(e, 0.03);
}

// Without a yield stress the same channel is Newtonian Poiseuille: the rheology layer
// must reduce to the constant-viscosity solution (u_max = F W^2 / (8 nu)).
TEST(BinghamPoiseuille, ZeroYieldStressIsNewtonian) {
  CaseSpec spec = testing::load_case("bingham-poiseuille.json");
  spec.materials[0].rheology->yield_stress.constant = 0.0;
  const BinghamCase b = parameters(spec);
  Simulation<2> sim(spec);
  run_to(sim, 1.0);
  const double u_max = b.F * b.rho * b.W * b.W / (8 * b.mu_b);
  double e = 0;
  for (auto i : sim.fluid_slots())
    e = std::max(e, std::abs(sim.particles().v[i][0] -
                             reference::bingham_poiseuille_velocity(sim.particles().x[i][1], b.F, b.rho, b.mu_b,
                                                                    0.0, b.W)));
  std::printf("tau_y = 0: L_inf = %.3f %% of u_max\n", 100 * e / u_max);
  EXPECT_LT(e / u_max, 0.01);
}

}  // namespace
}  // namespace liqsph

// Issue 9: three Bingham numbers (plug half-width 30, 60, 80 % of L) with the implicit
// viscosity solve at the CFL step (dt = dt_max = 0.01 s here, 150 steps) and a bilinear
// cap of 1e5 mu_B, which the explicit term could only carry at dt ~ 1e-9 s. At n = 40 and
// 80 particles across the channel (bench/bingham_plug.cpp gives the full table, measured:
//   plug speed error  30 %: 0.78 -> 0.40 %   60 %: 3.95 -> 2.14 %   80 %: 1.4 -> 7.0 %)
// the 30 % and 60 % plugs converge at first order in h (0.18 % and 1.0 % at n = 160); the
// 80 % one (a yielded layer of 4-8 particles) converges only past n = 80 (4.3 % at 160,
// too slow for CI) and is held to 10 % here. The plug core, one kernel support
// inside the yield surface, moves as one body to within 1 % of its speed (0.01 %, 0.13 %,
// 0.84 % measured).
namespace liqsph {
namespace {

TEST(BinghamPoiseuille, ImplicitCapOf1e5AtThreeBinghamNumbers) {
  struct Row { double fraction, err80, rigid; bool converges; };
  for (const Row row : {Row{0.3, 0.006, 1e-3, true}, Row{0.6, 0.03, 3e-3, true}, Row{0.8, 0.10, 0.01, false}}) {
    testing::PlugErrors at[2];
    for (int k = 0; k < 2; ++k) {
      const int n = k == 0 ? 40 : 80;
      CaseSpec spec = testing::bingham_channel(n, row.fraction, 1e5, true);
      Simulation<2> sim(spec);
      run_to(sim, 1.5);
      EXPECT_GT(sim.last_dt(), 5e-3);  // the CFL/force step, not 0.125 h^2 / nu_cap
      EXPECT_EQ(sim.implicit_viscosity_stats().unconverged, 0);
      at[k] = testing::plug_errors(sim, spec);
      std::printf("plug at %.0f %% of L, n = %d: plug speed %+.2f %%, L_inf %.2f %%, core rigid to %.3f %%\n",
                  100 * row.fraction, n, 100 * at[k].plug, 100 * at[k].linf, 100 * at[k].rigidity);
    }
    EXPECT_LT(std::abs(at[1].plug), row.err80) << row.fraction;
    EXPECT_LT(at[1].rigidity, row.rigid) << row.fraction;
    if (row.converges) {
      EXPECT_LT(std::abs(at[1].plug), 0.6 * std::abs(at[0].plug)) << row.fraction;
    }
  }
}

}  // namespace
}  // namespace liqsph
