// "Only what a scene calls for": the compiled pipeline holds exactly the modules a case
// names, and the pair loop that runs was compiled with exactly its terms. The loop writes
// its own compile-time mask into the context when it runs, so these tests see which code
// executed, not what the configuration meant to select.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/sim/simulation.hpp"
#include "tests/validation/scenes.hpp"

namespace liqsph {
namespace {

CaseSpec inviscid_box() {
  CaseSpec c;
  c.name = "box";
  c.spacing = 0.01;
  c.domain_min = {-0.1, -0.1, 0};
  c.domain_max = {0.3, 0.3, 0};
  c.materials.push_back({"water", 1000.0, 10.0, 7.0, 0.0, {}});
  c.bodies.push_back(testing::box_body("column", BodyKind::Fluid, {0, 0, 0}, {0.1, 0.1, 0}));
  c.end_time = 0.01;
  return c;
}

bool has(const std::vector<std::string>& names, const std::string& prefix) {
  return std::any_of(names.begin(), names.end(), [&](const std::string& n) { return n.rfind(prefix, 0) == 0; });
}

TEST(Pipeline, InviscidSceneRunsPressureAndContinuityOnly) {
  Simulation<2> sim(inviscid_box());
  for (int k = 0; k < 5; ++k) ASSERT_FALSE(sim.step().has_value());
  EXPECT_EQ(sim.executed_pair_mask(), unsigned(kContinuity));
  const std::vector<std::string> expected = {"integrator.kick_drift", "neighbour_search", "eos.tait",
                                             "pair_forces[pressure,continuity]", "integrator.kick", "monitors"};
  EXPECT_EQ(sim.module_names(), expected);
  for (const auto& m : sim.module_timings()) EXPECT_GE(m.calls, 5) << m.name;
}

TEST(Pipeline, EachRequestedEffectAddsItsModuleAndNothingElse) {
  CaseSpec c = inviscid_box();
  c.materials[0].dynamic_viscosity = 1e-3;
  c.viscosity = ViscosityForm::Stress;
  c.xsph = XsphSpec{0.5};
  c.artificial_viscosity = ArtificialViscositySpec{};
  c.density = DensityMethod::Summation;
  c.gravity = {0, -9.81, 0};
  c.bodies.push_back(testing::box_body("floor", BodyKind::Wall, {-0.03, -0.03, 0}, {0.2, 0, 0}));
  c.walls.lennard_jones = LennardJonesSpec{1.0, 0.0, 12, 6};
  c.limits.max_density_deviation = 0.5;  // summation density is deficient at a free surface
  Simulation<2> sim(c);
  for (int k = 0; k < 3; ++k) ASSERT_FALSE(sim.step().has_value());
  EXPECT_EQ(sim.executed_pair_mask(), unsigned(kViscStress | kArtificialViscosity | kXsph));
  const auto names = sim.module_names();
  EXPECT_TRUE(has(names, "density.summation"));
  EXPECT_TRUE(has(names, "strain_rate"));
  EXPECT_TRUE(has(names, "walls.lennard_jones"));
  EXPECT_TRUE(has(names, "pair_forces[pressure,viscosity.stress,artificial_viscosity,xsph,body_force]"));
}

TEST(Pipeline, ZeroEffectsAreNotCompiledIn) {
  // A viscosity of 0 and an XSPH epsilon of 0 are absent effects, not zero-valued terms.
  CaseSpec c = inviscid_box();
  c.viscosity = ViscosityForm::Morris;
  c.xsph = XsphSpec{0.0};
  Simulation<2> sim(c);
  ASSERT_FALSE(sim.step().has_value());
  EXPECT_EQ(sim.executed_pair_mask(), unsigned(kContinuity));
  EXPECT_FALSE(has(sim.module_names(), "strain_rate"));
}

TEST(Pipeline, WallsWithoutLennardJonesStillMonitorCrossing) {
  CaseSpec c = inviscid_box();
  c.bodies.push_back(testing::box_body("floor", BodyKind::Wall, {-0.03, -0.03, 0}, {0.2, 0, 0}));
  Simulation<2> sim(c);
  EXPECT_TRUE(has(sim.module_names(), "walls.crossing_monitor"));
  EXPECT_FALSE(has(sim.module_names(), "walls.lennard_jones"));
}

}  // namespace
}  // namespace liqsph

namespace liqsph {
namespace {

// The rheology layer exists only when a case names it: a Newtonian viscous scene has no
// strain-rate pass, no rheology module, no strain history, and no memory for any of them.
TEST(Pipeline, RheologyCostsNothingWhenAbsent) {
  CaseSpec c = inviscid_box();
  c.materials[0].dynamic_viscosity = 1e-3;
  c.viscosity = ViscosityForm::Morris;
  Simulation<2> sim(c);
  for (int k = 0; k < 3; ++k) ASSERT_FALSE(sim.step().has_value());
  const auto names = sim.module_names();
  EXPECT_FALSE(has(names, "strain_rate"));
  EXPECT_FALSE(has(names, "rheology"));
  EXPECT_TRUE(sim.particles().strain_rate.empty());
  EXPECT_TRUE(sim.particles().shear_rate.empty());
  EXPECT_TRUE(sim.particles().strain.empty());
  EXPECT_TRUE(sim.particles().yield_stress.empty());
  EXPECT_FALSE(sim.computes_field("shear_rate"));
  const auto fields = sim.default_snapshot_fields();
  EXPECT_EQ(std::count(fields.begin(), fields.end(), "shear_rate"), 0);
}

// Bingham adds the strain-rate pass and its rheology module (after the EOS, which the
// yield stress may read); recovery adds the strain history; each runs every step.
TEST(Pipeline, BinghamAndRecoveryAddTheirModules) {
  CaseSpec c = inviscid_box();
  RheologySpec r;
  r.model = "bingham";
  r.parameters.set("plastic_viscosity", 0.1);
  r.yield_stress.constant = 10.0;
  c.materials[0].rheology = r;
  c.materials[0].dynamic_viscosity = 0.1;
  c.viscosity = ViscosityForm::Morris;
  {
    Simulation<2> sim(c);
    for (int k = 0; k < 3; ++k) ASSERT_FALSE(sim.step().has_value());
    const auto names = sim.module_names();
    const auto at = [&](const std::string& p) {
      return std::find_if(names.begin(), names.end(), [&](const std::string& n) { return n.rfind(p, 0) == 0; }) -
             names.begin();
    };
    EXPECT_TRUE(has(names, "rheology.bingham[bilinear,yield=constant]"));
    EXPECT_LT(at("strain_rate"), at("eos.tait"));
    EXPECT_LT(at("eos.tait"), at("rheology.bingham"));
    EXPECT_LT(at("rheology.bingham"), at("pair_forces"));
    EXPECT_FALSE(has(names, "rheology.strain_history"));
    EXPECT_TRUE(sim.particles().strain.empty());
    for (const auto& m : sim.module_timings()) EXPECT_GE(m.calls, 3) << m.name;
  }
  c.materials[0].rheology->recovery = RecoverySpec{0.1, 0.1, 1.1e4, -1.1e3, false};
  {
    Simulation<2> sim(c);
    ASSERT_FALSE(sim.step().has_value());
    EXPECT_TRUE(has(sim.module_names(), "rheology.strain_history"));
    EXPECT_EQ(sim.particles().strain.size(), sim.particles().size());
  }
}

// Asking for a rheology output switches on just the module that computes it.
TEST(Pipeline, RequestedShearRateAddsOnlyTheStrainRatePass) {
  CaseSpec c = inviscid_box();
  c.output.snapshot_fields = {"shear_rate"};
  Simulation<2> sim(c);
  EXPECT_TRUE(has(sim.module_names(), "strain_rate"));
  EXPECT_FALSE(has(sim.module_names(), "rheology"));
  EXPECT_FALSE(has(sim.module_names(), "rheology.strain_history"));
  EXPECT_TRUE(sim.computes_field("shear_rate"));
  EXPECT_FALSE(sim.computes_field("strain_invariant"));
}

}  // namespace
}  // namespace liqsph

namespace liqsph {
namespace {

// The implicit viscosity solve exists only when a case names it: an explicit viscous case
// has no such module and its pair loop keeps the Morris term; an implicit one moves the
// term (with its wall and pair-viscosity variants) out of the loop into the solve; an
// inviscid case asking for it has nothing to solve and builds nothing.
TEST(Pipeline, ImplicitViscosityIsAbsentUnlessNamed) {
  CaseSpec c = inviscid_box();
  c.materials[0].dynamic_viscosity = 1e-3;
  c.viscosity = ViscosityForm::Morris;
  {
    Simulation<2> sim(c);
    for (int k = 0; k < 3; ++k) ASSERT_FALSE(sim.step().has_value());
    EXPECT_FALSE(sim.implicit_viscosity());
    EXPECT_FALSE(has(sim.module_names(), "viscosity.implicit"));
    EXPECT_EQ(sim.executed_pair_mask(), unsigned(kContinuity | kViscMorris));
    EXPECT_EQ(sim.implicit_viscosity_stats().solves, 0);
  }
  c.viscosity_solver = ViscositySolverSpec{ViscositySolver::Implicit, 1e-8, 100};
  {
    Simulation<2> sim(c);
    for (int k = 0; k < 3; ++k) ASSERT_FALSE(sim.step().has_value());
    EXPECT_TRUE(sim.implicit_viscosity());
    EXPECT_EQ(sim.executed_pair_mask(), unsigned(kContinuity));
    const auto names = sim.module_names();
    EXPECT_TRUE(has(names, "pair_forces[pressure,continuity]"));
    EXPECT_TRUE(has(names, "viscosity.implicit[morris,cg.jacobi]"));
    EXPECT_EQ(sim.implicit_viscosity_stats().solves, 6);  // one after each half kick
    for (const auto& m : sim.module_timings()) {
      if (has({m.name}, "integrator.")) {
        EXPECT_EQ(m.calls, 3) << m.name;
      }
      if (has({m.name}, "viscosity.implicit")) {
        EXPECT_EQ(m.calls, 6) << m.name;
      }
    }
    EXPECT_TRUE(std::isinf(sim.last_viscous_dt_bound()));
  }
  {  // the same in 3D (a still tank): the solve runs and holds still water still
    CaseSpec c3 = testing::column_3d(0.05, 0.05, 0.01, 0.05, true);
    c3.viscosity_solver = c.viscosity_solver;
    Simulation<3> sim(c3);
    for (int k = 0; k < 3; ++k) ASSERT_FALSE(sim.step().has_value());
    EXPECT_TRUE(has(sim.module_names(), "viscosity.implicit[morris,cg.jacobi]"));
    EXPECT_EQ(sim.implicit_viscosity_stats().solves, 6);
    EXPECT_EQ(sim.implicit_viscosity_stats().unconverged, 0);
  }
  c.materials[0].dynamic_viscosity = 0.0;
  c.viscosity.reset();
  {
    Simulation<2> sim(c);
    EXPECT_FALSE(sim.implicit_viscosity());
    EXPECT_FALSE(has(sim.module_names(), "viscosity.implicit"));
  }
}

// delta-SPH and particle shifting exist only when a case names them (issue 9): absent,
// the pair loop that runs has no density-diffusion bit and there is no shifting pass;
// named, the loop is the one compiled with the bit and the pass runs once a step.
TEST(Pipeline, DensityDiffusionAndShiftingCostNothingWhenAbsent) {
  Simulation<2> plain(inviscid_box());
  ASSERT_FALSE(plain.step().has_value());
  EXPECT_EQ(plain.executed_pair_mask() & kDensityDiffusion, 0u);
  for (const auto& n : plain.module_names()) {
    EXPECT_EQ(n.find("density_diffusion"), std::string::npos) << n;
    EXPECT_EQ(n.find("shifting"), std::string::npos) << n;
  }
  CaseSpec c = inviscid_box();
  c.density_diffusion = DensityDiffusionSpec{DensityDiffusionForm::Molteni, 0.1};
  c.shifting = ShiftingSpec{};
  Simulation<2> sim(c);
  for (int k = 0; k < 3; ++k) ASSERT_FALSE(sim.step().has_value());
  EXPECT_EQ(sim.executed_pair_mask(), unsigned(kContinuity | kDensityDiffusion));
  const std::vector<std::string> expected = {"integrator.kick_drift", "neighbour_search", "eos.tait",
                                             "pair_forces[pressure,continuity,density_diffusion]",
                                             "integrator.kick", "particle_shifting", "monitors"};
  EXPECT_EQ(sim.module_names(), expected);
  for (const auto& m : sim.module_timings()) {
    if (m.name == "particle_shifting") {
      EXPECT_EQ(m.calls, 3) << m.name;
    }
  }
}

// Density diffusion acts on the continuity equation: with summation density it is refused.
TEST(Pipeline, DensityDiffusionNeedsContinuity) {
  CaseSpec c = inviscid_box();
  c.density = DensityMethod::Summation;
  c.density_diffusion = DensityDiffusionSpec{};
  EXPECT_THROW(Simulation<2>{c}, CaseError);
}

}  // namespace
}  // namespace liqsph

namespace liqsph {
namespace {

// Base shaking (issue 13 §2) is a module only when a case names it, and then the body force
// is g - a(t) at the time the forces are evaluated: the pressure forces of a closed set of
// particles cancel in pairs (m_i a_ij = -m_j a_ji), so the fluid's mass-weighted mean
// acceleration is that body force alone.
TEST(Pipeline, BaseShakingIsAModuleOnlyWhenNamedAndActsAtTheForceTime) {
  Simulation<2> plain(inviscid_box());
  ASSERT_FALSE(plain.step().has_value());
  EXPECT_FALSE(has(plain.module_names(), "body_force.base_shaking"));

  CaseSpec c = inviscid_box();
  BaseShakingSpec s;
  s.sinusoid.amplitude = {0.7, -0.2, 0};
  s.sinusoid.frequency = 20.0;
  s.sinusoid.duration = 1.0;
  s.sinusoid.ramp = 0.0;
  s.sinusoid.phase = 1.5;  // near the crest at the first steps
  c.base_shaking = s;
  c.gravity = {0, -9.81, 0};
  Simulation<2> sim(c);
  for (int k = 0; k < 4; ++k) ASSERT_FALSE(sim.step().has_value());
  const auto names = sim.module_names();
  EXPECT_TRUE(has(names, "body_force.base_shaking[sinusoid]"));
  EXPECT_TRUE(has(names, "pair_forces[pressure,continuity,body_force]"));
  for (const auto& m : sim.module_timings()) {
    if (m.name.rfind("body_force.base_shaking", 0) == 0) {
      EXPECT_EQ(m.calls, 5);  // t = 0 and 4 steps
    }
  }
  const auto& P = sim.particles();
  Vec<2> mean = Vec<2>::Zero();
  double mass = 0.0;
  for (auto i : sim.fluid_slots()) mean += P.m[i] * P.a[i], mass += P.m[i];
  mean /= mass;
  const ShakePoint a = base_acceleration(s, sim.time());
  EXPECT_NEAR(mean[0], -a[0], 1e-9);
  EXPECT_NEAR(mean[1], -9.81 - a[1], 1e-9);
  EXPECT_GT(std::abs(a[0]), 0.1);  // the check is not at a zero of the sine
}

}  // namespace
}  // namespace liqsph

namespace liqsph {
namespace {

// The wall seam (core/boundary/): a treatment's passes are modules only when they have work.
TEST(Pipeline, WallTreatmentsCompileOnlyThePassesTheyNeed) {
  auto walled = [](WallTreatmentKind kind, double mu) {
    CaseSpec c = inviscid_box();
    c.gravity = {0, -9.81, 0};
    c.materials[0].dynamic_viscosity = mu;
    if (mu > 0) c.viscosity = ViscosityForm::Morris;
    c.bodies.push_back(testing::box_body("floor", BodyKind::Wall, {-0.04, -0.04, 0}, {0.14, 0, 0}));
    c.walls.treatment = kind;
    Simulation<2> sim(c);
    EXPECT_FALSE(sim.step().has_value());
    return sim.module_names();
  };
  EXPECT_TRUE(has(walled(WallTreatmentKind::Adami, 0), "walls.pressure[adami]"));
  EXPECT_FALSE(has(walled(WallTreatmentKind::ZeroPressure, 0), "walls.pressure"));
  // an inviscid fluid has no viscous term to give a wall velocity to
  auto inviscid = walled(WallTreatmentKind::GeneralizedAdami, 0);
  EXPECT_TRUE(has(inviscid, "walls.pressure[generalized_adami]"));
  EXPECT_FALSE(has(inviscid, "walls.velocity"));
  auto viscous = walled(WallTreatmentKind::Mdbc, 1e-3);
  EXPECT_TRUE(has(viscous, "walls.pressure[mdbc]"));
  EXPECT_TRUE(has(viscous, "walls.velocity[mdbc]"));
  EXPECT_FALSE(has(walled(WallTreatmentKind::Adami, 1e-3), "walls.velocity"));
}

}  // namespace
}  // namespace liqsph
