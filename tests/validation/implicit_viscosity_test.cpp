// The implicit viscosity solve (core/physics/implicit_viscosity.hpp) is the explicit Morris
// term taken backward in time: on Newtonian Poiseuille it must follow the same Morris et al.
// 1997 series as the explicit run (tests/validation/poiseuille_test.cpp) at the explicit
// step, and stay stable and accurate at a step ten times past the explicit viscous limit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <optional>
#include <vector>

#include "core/sim/simulation.hpp"
#include "core/studies/analytic_references.hpp"
#include "tests/validation/case_files.hpp"

namespace liqsph {
namespace {

CaseSpec implicit_case(const std::string& file, double dt) {
  CaseSpec spec = testing::load_case(file);
  spec.viscosity_solver = ViscositySolverSpec{ViscositySolver::Implicit, 1e-10, 2000};
  spec.time_step.fixed_dt = dt;
  return spec;
}

// L_inf of u - series over the fluid, relative to the steady peak F L^2 / (8 nu).
double poiseuille_linf(const Simulation<2>& sim, double F, double nu, double L) {
  double e = 0;
  for (auto i : sim.fluid_slots())
    e = std::max(e, std::abs(sim.particles().v[i][0] -
                             reference::poiseuille_velocity(sim.particles().x[i][1], sim.time(), F, nu, L)));
  return e / (F * L * L / (8 * nu));
}

// At dt = 1e-4 s (0.145 h^2/nu, the explicit case's own step) the backward-Euler split
// adds an O(dt / tau) transient error, tau = L^2 / (pi^2 nu) = 0.1 s: the thesis's 0.6 %
// bound still holds at every time of Fig. 3.10. At dt = 1e-3 s (1.45 h^2/nu, where the
// explicit term diverges) the t = 0.1 s profile is still within 0.3 % and the steady
// state is the explicit one again (measured: 0.082 %, 0.084 %, 0.086 %).
TEST(ImplicitViscosity, NewtonianPoiseuilleFollowsTheMorrisSeries) {
  struct Run { double dt, tol_transient, end; };
  for (const Run run : {Run{1e-4, 0.006, 0.5}, Run{1e-3, 0.003, 1.0}}) {
    const CaseSpec spec = implicit_case("poiseuille.json", run.dt);
    const double F = spec.gravity[0], L = 1e-3;
    const double nu = spec.materials[0].dynamic_viscosity / spec.materials[0].density;
    Simulation<2> sim(spec);
    ASSERT_TRUE(sim.implicit_viscosity());
    EXPECT_EQ(sim.executed_pair_mask() & kViscMorris, 0u);  // the term left the pair loop
    for (double t : {0.1, 0.5, 1.0}) {
      if (t > run.end) break;
      while (sim.time() < t - 0.5 * run.dt) ASSERT_FALSE(sim.step().has_value());
      const double e = poiseuille_linf(sim, F, nu, L);
      std::printf("implicit dt = %g s (%.2f h^2/nu): t = %.1f s  L_inf = %.3f %%  CG its/solve = %.1f\n", run.dt,
                  run.dt * nu / std::pow(sim.smoothing_length(), 2), sim.time(), 100 * e,
                  double(sim.implicit_viscosity_stats().iterations) / sim.implicit_viscosity_stats().solves);
      EXPECT_LT(e, t < 0.3 ? run.tol_transient : 0.006) << "dt = " << run.dt << ", t = " << t;
    }
    EXPECT_EQ(sim.implicit_viscosity_stats().unconverged, 0);
    EXPECT_LT(sim.monitors().max_density_deviation, 0.01);
  }
}

}  // namespace
}  // namespace liqsph

namespace liqsph {
namespace {

// The steep recovery of rigidity of the thesis's Model 2 (Table 4.4: B = 1.1e5 Pa s per
// unit strain, eq. 4.4) on lateral-spreading Case 3 with the dt = 1e-5 s variant's caps
// (bilinear 1e4 Pa s, recovered eta_y up to 3000 Pa s), made short for CI: 0.04 m spacing
// and the critical strain lowered from 0.1 to 0.005 (C = -B gamma_c, as in the table) so
// that the recovery engages within 0.15 s. The explicit run needs dt = 1e-5 s (at 1e-4 s
// the viscous monitor stops it at the first step: 0.125 h^2 rho / 1e4 Pa s = 3.6e-5 s);
// the implicit solve at 1e-4 s runs through and its displacement field matches the
// explicit dt = 1e-5 s one to within 2 % of the largest displacement (measured 0.05 %,
// with 537 of the 550 particles past gamma_c).
CaseSpec short_recovery_case(double dt, bool implicit) {
  CaseSpec spec = testing::load_case("lateral-spreading/lateral-spreading-case3-model2-dt1e-5.json");
  spec.spacing = 0.04;
  spec.walls.lennard_jones->cutoff = 0.04;
  RecoverySpec& rec = *spec.materials[0].rheology->recovery;
  rec.critical_strain = 0.005;
  rec.C = -rec.B * rec.critical_strain;
  spec.probes.clear();
  spec.output.snapshot_fields.clear();
  spec.time_step.fixed_dt = dt;
  if (implicit) spec.viscosity_solver = ViscositySolverSpec{ViscositySolver::Implicit, 1e-8, 2000};
  return spec;
}

struct RecoveryRun {
  std::vector<Vec<2>> disp;  // by particle id
  long recovered = 0;        // particles past the critical strain at the end
  double eta_max = 0;        // largest mu_eff seen
  std::optional<StopReason> stop;
};

RecoveryRun run_recovery(double dt, bool implicit, double end) {
  const CaseSpec spec = short_recovery_case(dt, implicit);
  Simulation<2> sim(spec);
  RecoveryRun r;
  while (sim.time() < end - 0.5 * dt && !r.stop) r.stop = sim.step();
  const auto& P = sim.particles();
  r.disp.assign(P.size(), Vec<2>::Zero());
  for (auto i : sim.fluid_slots()) {
    r.disp[static_cast<std::size_t>(P.id[i])] = P.disp[i];
    if (std::sqrt(0.5 * P.strain[i].squaredNorm()) > spec.materials[0].rheology->recovery->critical_strain) ++r.recovered;
  }
  return r;
}

TEST(ImplicitViscosity, SteepRecoveryAtTenTimesTheExplicitStep) {
  const double end = 0.15;
  const RecoveryRun bad = run_recovery(1e-4, false, end);
  ASSERT_TRUE(bad.stop.has_value());
  EXPECT_EQ(bad.stop->monitor, "viscous_time_step");
  const RecoveryRun ref = run_recovery(1e-5, false, end);
  ASSERT_FALSE(ref.stop.has_value()) << ref.stop->message;
  const RecoveryRun imp = run_recovery(1e-4, true, end);
  ASSERT_FALSE(imp.stop.has_value()) << imp.stop->message;
  double dmax = 0, diff = 0;
  for (std::size_t k = 0; k < ref.disp.size(); ++k) {
    dmax = std::max(dmax, ref.disp[k].norm());
    diff = std::max(diff, (imp.disp[k] - ref.disp[k]).norm());
  }
  std::printf("recovery, t = %.2f s: max displacement %.3e m, implicit dt = 1e-4 s off by %.2f %% of it; %ld / %ld "
              "particles past gamma_c\n",
              end, dmax, 100 * diff / dmax, imp.recovered, ref.recovered);
  EXPECT_GT(ref.recovered, 50);  // the recovery law is engaged, not just the initial plateau
  EXPECT_GT(dmax, 1e-3);
  EXPECT_LT(diff, 0.02 * dmax);
}

}  // namespace
}  // namespace liqsph
