// Poiseuille flow (thesis section 3.5.1, Table 3.1) against the Morris et al. (1997) series.
// The thesis reports a relative error below 0.6 %; we assert L_inf and L2 below that at the
// four times of its Fig. 3.10. L_inf is relative to the steady peak F L^2 / (8 nu); L2 is
// the root-mean-square error relative to the RMS of the reference profile.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/sim/simulation.hpp"
#include "core/studies/analytic_references.hpp"
#include "tests/validation/case_files.hpp"

namespace liqsph {
namespace {

struct ProfileError {
  double linf = 0, l2 = 0;
};

ProfileError profile_error(const Simulation<2>& sim, double F, double nu, double L) {
  const auto& P = sim.particles();
  double linf = 0, err2 = 0, ref2 = 0;
  for (auto i : sim.fluid_slots()) {
    const double ref = reference::poiseuille_velocity(P.x[i][1], sim.time(), F, nu, L);
    const double e = P.v[i][0] - ref;
    linf = std::max(linf, std::abs(e));
    err2 += e * e;
    ref2 += ref * ref;
  }
  return {linf / (F * L * L / (8 * nu)), std::sqrt(err2 / ref2)};
}

TEST(PoiseuilleValidation, ProfileMatchesMorrisSeriesWithinThesisError) {
  const CaseSpec spec = testing::load_case("poiseuille.json");
  const double F = spec.gravity[0], L = 1e-3;
  const double nu = spec.materials[0].dynamic_viscosity / spec.materials[0].density;
  Simulation<2> sim(spec);
  ASSERT_EQ(sim.fluid_count(), 800u);  // 20 x 40 (Table 3.1)
  for (double t : {0.1, 0.5, 0.8, 1.0}) {
    while (sim.time() < t - 0.5 * spec.time_step.fixed_dt) ASSERT_FALSE(sim.step().has_value());
    const ProfileError e = profile_error(sim, F, nu, L);
    std::printf("t = %.1f s  L_inf = %.3f %%  L2 = %.3f %%\n", sim.time(), 100 * e.linf, 100 * e.l2);
    EXPECT_LT(e.linf, 0.006) << "t = " << t;
    EXPECT_LT(e.l2, 0.006) << "t = " << t;
  }
  // Bounded compressibility: Mach 0.1 keeps |rho/rho0 - 1| well under 1 % (section 3.3.1).
  EXPECT_LT(sim.monitors().max_density_deviation, 0.01);
}

// The same channel with the thesis's plain zero-velocity wall particles: the no-slip plane
// then sits inside the wall and the flow is too fast by several per cent. This pins the
// reason the shipped case extrapolates wall velocities (Morris et al. 1997).
TEST(PoiseuilleValidation, ZeroVelocityWallsOverpredictThePeak) {
  CaseSpec spec = testing::load_case("poiseuille.json");
  spec.walls.no_slip = NoSlip::ZeroVelocity;
  spec.end_time = 0.5;
  Simulation<2> sim(spec);
  while (sim.time() < 0.5 - 0.5 * spec.time_step.fixed_dt) ASSERT_FALSE(sim.step().has_value());
  const double nu = spec.materials[0].dynamic_viscosity / spec.materials[0].density;
  double peak = 0;
  for (auto i : sim.fluid_slots()) peak = std::max(peak, sim.particles().v[i][0]);
  const double ref = reference::poiseuille_velocity(0.5e-3 - 1.25e-5, sim.time(), spec.gravity[0], nu, 1e-3);
  EXPECT_GT(peak / ref, 1.03);
}

}  // namespace
}  // namespace liqsph

namespace liqsph {
namespace {

// The stress-tensor form of eq. 3.22 with the same extrapolated walls: the centre-line
// velocity follows the series within 3 %, but the two-step derivative (eq. 3.18, then the
// divergence of mu e) is much less accurate next to the walls than the Morris Laplacian
// (L_inf ~ 12 % there, bench/RESULTS.md); the Morris form is the validated one.
TEST(PoiseuilleValidation, StressFormCentreLineWithinThreePercent) {
  CaseSpec spec = testing::load_case("poiseuille.json");
  spec.viscosity = ViscosityForm::Stress;
  Simulation<2> sim(spec);
  ASSERT_NE(sim.compiled_pair_mask() & kViscStress, 0u);
  while (sim.time() < 1.0 - 0.5 * spec.time_step.fixed_dt) ASSERT_FALSE(sim.step().has_value());
  const double nu = spec.materials[0].dynamic_viscosity / spec.materials[0].density;
  double peak = 0;
  for (auto i : sim.fluid_slots()) peak = std::max(peak, sim.particles().v[i][0]);
  const double ref = reference::poiseuille_velocity(0.5e-3 - 1.25e-5, sim.time(), spec.gravity[0], nu, 1e-3);
  std::printf("stress form: centre-line peak / series = %.4f\n", peak / ref);
  EXPECT_NEAR(peak / ref, 1.0, 0.03);
}

}  // namespace
}  // namespace liqsph

namespace liqsph {
namespace {

// The wall treatments of core/boundary/ that set their own no-slip velocity, on the same
// channel at t = 1 s (studies/walls-poiseuille.json; bench/RESULTS.md "Wall treatments"):
// Adami et al. 2012's mirrored velocity within the thesis's 0.6 % (measured 0.15 %), and
// mDBC's, mirrored about the ghost node's Shepard velocity (zeroth order, as English et al.
// 2022), within 2 % (measured 1.4 %), against 5.6 % for zero-velocity walls.
TEST(PoiseuilleValidation, WallTreatmentsWithTheirOwnNoSlip) {
  for (const auto& [kind, bound] : {std::pair{WallTreatmentKind::GeneralizedAdami, 0.006},
                                    std::pair{WallTreatmentKind::Mdbc, 0.02}}) {
    CaseSpec spec = testing::load_case("poiseuille.json");
    spec.walls.no_slip = NoSlip::ZeroVelocity;
    spec.walls.treatment = kind;
    const double F = spec.gravity[0], L = 1e-3;
    const double nu = spec.materials[0].dynamic_viscosity / spec.materials[0].density;
    Simulation<2> sim(spec);
    while (sim.time() < 1.0 - 0.5 * spec.time_step.fixed_dt) ASSERT_FALSE(sim.step().has_value());
    const ProfileError e = profile_error(sim, F, nu, L);
    std::printf("%s: L_inf = %.3f %%\n", wall_treatment_info(kind).name, 100 * e.linf);
    EXPECT_LT(e.linf, bound) << wall_treatment_info(kind).name;
  }
}

}  // namespace
}  // namespace liqsph
