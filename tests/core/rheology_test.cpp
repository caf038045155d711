// Rheology models against hand-computed values (thesis eqs. 2.4, 3.24-3.26, 4.1-4.4),
// including the gamma-dot -> 0 limit every run starts from.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "core/rheology/recovery_law.hpp"
#include "core/rheology/rheology.hpp"
#include "core/rheology/rheology_pass.hpp"
#include "core/rheology/yield_stress.hpp"

namespace liqsph::rheology {
namespace {

MaterialSpec bingham(double mu_b, double tau, Regularisation reg = Regularisation::Bilinear, double cap = 0,
                     double m = 0) {
  MaterialSpec mat;
  mat.name = "mud";
  mat.density = 1452;
  RheologySpec r;
  r.model = "bingham";
  r.parameters.set("plastic_viscosity", mu_b);
  r.yield_stress.constant = tau;
  r.regularisation = reg;
  r.max_viscosity = cap;
  r.papanastasiou_exponent = m;
  r.json_pointer = "/materials/mud/rheology";
  mat.rheology = r;
  return mat;
}

double mu(const RheologyModel& model, double gd, double p = 0, double strain = 0) {
  return model.viscosity({gd, p, strain});
}

TEST(Rheology, NewtonianIsConstant) {
  MaterialSpec mat;
  mat.dynamic_viscosity = 5.0;  // Table 3.5
  auto model = make_model(mat);
  EXPECT_DOUBLE_EQ(mu(*model, 0.0), 5.0);
  EXPECT_DOUBLE_EQ(mu(*model, 123.0), 5.0);
  EXPECT_FALSE(model->has_yield_stress());
}

// Water-clay mixture of Table 3.6: mu_B = 0.07 Pa s, tau_B = 15 Pa, cap 70 Pa s.
TEST(Rheology, BilinearBinghamFollowsEq325AboveTheKneeAndIsCappedBelow) {
  auto model = make_model(bingham(0.07, 15.0, Regularisation::Bilinear, 70.0));
  EXPECT_DOUBLE_EQ(mu(*model, 1.0), 0.07 + 15.0);       // eq. 3.25
  EXPECT_DOUBLE_EQ(mu(*model, 10.0), 0.07 + 1.5);
  EXPECT_DOUBLE_EQ(mu(*model, 0.1), 70.0);              // below the knee 15 / 69.93
  EXPECT_DOUBLE_EQ(mu(*model, 0.0), 70.0);              // at rest: finite, the cap
  const double knee = 15.0 / (70.0 - 0.07);
  EXPECT_DOUBLE_EQ(mu(*model, knee * 1.001), 0.07 + 15.0 / (knee * 1.001));
  EXPECT_DOUBLE_EQ(model->viscosity_cap(), 70.0);
  // shear stress mu gd is continuous across the knee and equals tau + mu_B gd above it
  EXPECT_NEAR(mu(*model, knee) * knee, 15.0 + 0.07 * knee, 1e-12);
}

TEST(Rheology, BilinearDefaultCapIsAThousandPlasticViscosities) {
  auto model = make_model(bingham(0.07, 15.0));
  EXPECT_DOUBLE_EQ(model->viscosity_cap(), 70.0);
  EXPECT_DOUBLE_EQ(mu(*model, 0.0), 70.0);
}

TEST(Rheology, PapanastasiouTendsToMuPlusMTauAtRest) {
  auto model = make_model(bingham(0.07, 15.0, Regularisation::Papanastasiou, 0, 100.0));
  EXPECT_NEAR(mu(*model, 0.0), 0.07 + 100.0 * 15.0, 1e-9);
  EXPECT_NEAR(mu(*model, 1e-12), 0.07 + 100.0 * 15.0, 1e-6);
  EXPECT_NEAR(mu(*model, 0.01), 0.07 + 15.0 * (1.0 - std::exp(-1.0)) / 0.01, 1e-9);
  EXPECT_NEAR(mu(*model, 1.0), 0.07 + 15.0, 1e-9);  // exp(-100) is nothing
  EXPECT_NEAR(model->viscosity_cap(), 1500.07, 1e-9);
}

TEST(Rheology, UnregularisedBinghamIsEq325WithAFlooredShearRate) {
  auto model = make_model(bingham(0.07, 15.0, Regularisation::None));
  EXPECT_DOUBLE_EQ(mu(*model, 2.0), 0.07 + 7.5);
  EXPECT_DOUBLE_EQ(mu(*model, 0.0), 0.07 + 15.0 / 1e-12);
  EXPECT_TRUE(std::isinf(model->viscosity_cap()));
}

TEST(Rheology, PressureProportionalYieldStress) {
  MaterialSpec mat = bingham(0.1, 0.0, Regularisation::Bilinear, 1000.0);
  mat.rheology->yield_stress = {0.0, 0.02};  // Case 3, Table 4.2
  auto model = make_model(mat);
  EXPECT_DOUBLE_EQ(model->yield_stress(5000.0), 100.0);
  EXPECT_DOUBLE_EQ(model->yield_stress(-300.0), 0.0);    // tension carries no strength
  EXPECT_DOUBLE_EQ(mu(*model, 1.0, 5000.0), 0.1 + 100.0);
  EXPECT_DOUBLE_EQ(mu(*model, 0.0, -300.0), 0.1);         // no yield stress: just mu_B
  EXPECT_DOUBLE_EQ(mu(*model, 0.0, 5000.0), 1000.0);
  EXPECT_DOUBLE_EQ(yield_stress_at({54.0, 0.02}, 1000.0), 74.0);
}

// Table 4.4: Model 1 (B = 1.1e4, C = -1.1e3) and Model 2 (B = 1.1e5, C = -1.1e4), A = 0.1.
TEST(Rheology, RecoveryLawOfEq44AndItsContinuousVariant) {
  RecoverySpec m1{0.1, 0.1, 1.1e4, -1.1e3, false};
  RecoverySpec m2{0.1, 0.1, 1.1e5, -1.1e4, false};
  EXPECT_DOUBLE_EQ(recovered_viscosity(m1, 0.0), 0.1);
  EXPECT_DOUBLE_EQ(recovered_viscosity(m1, 0.1), 0.1);  // gamma <= gamma_c
  EXPECT_NEAR(recovered_viscosity(m1, 0.2), 1100.0, 1e-9);
  EXPECT_NEAR(recovered_viscosity(m2, 0.2), 11000.0, 1e-8);
  // B gamma_c + C = 0: the thesis law dips below A just past gamma_c ...
  EXPECT_NEAR(recovered_viscosity(m1, 0.100001), 0.011, 1e-9);
  EXPECT_NEAR(recovered_viscosity(m1, 0.10001), 0.11, 1e-9);
  // ... the continuous variant never goes below A
  RecoverySpec m1c = m1;
  m1c.continuous = true;
  EXPECT_DOUBLE_EQ(recovered_viscosity(m1c, 0.100001), 0.1);
  EXPECT_NEAR(recovered_viscosity(m1c, 0.2), 1100.0, 1e-9);
  // an optional bound caps the line
  RecoverySpec bounded = m2;
  bounded.max_viscosity = 1000.0;
  EXPECT_DOUBLE_EQ(recovered_viscosity(bounded, 0.2), 1000.0);
  EXPECT_NEAR(recovered_viscosity(bounded, 0.105), 550.0, 1e-9);
  // a line that would go negative is floored at 0
  RecoverySpec neg{0.1, 0.1, 1.0, -1.0, false};
  EXPECT_DOUBLE_EQ(recovered_viscosity(neg, 0.5), 0.0);
}

TEST(Rheology, BinghamWithRecoveryUsesTheRecoveredPlasticViscosity) {
  MaterialSpec mat = bingham(0.1, 10.0, Regularisation::Bilinear, 1e3);  // the pile, §4.5
  mat.rheology->recovery = RecoverySpec{0.1, 0.1, 1.1e5, -1.1e4, false};
  auto model = make_model(mat);
  EXPECT_TRUE(model->needs_strain());
  EXPECT_DOUBLE_EQ(mu(*model, 1.0, 0.0, 0.05), 0.1 + 10.0);
  EXPECT_NEAR(mu(*model, 1.0, 0.0, 0.15), 1.1e5 * 0.15 - 1.1e4 + 10.0, 1e-7);
  // the cap bounds the yield term only: at rest eta_y + (mu_max - mu_B) ...
  EXPECT_NEAR(mu(*model, 0.0, 0.0, 0.05), 0.1 + (1e3 - 0.1), 1e-9);
  EXPECT_TRUE(model->on_rigid_branch({0.0, 0.0, 0.05}));
  EXPECT_FALSE(model->on_rigid_branch({1.0, 0.0, 0.05}));
  // ... and a recovered eta_y goes past it: the law is unbounded
  EXPECT_NEAR(mu(*model, 1.0, 0.0, 2.0), 1.1e5 * 2.0 - 1.1e4 + 10.0, 1e-6);
  EXPECT_TRUE(std::isinf(model->viscosity_cap()));
}

// Hamada & Wakamatsu's pseudo-plastic law, eq. 2.4.
TEST(Rheology, PseudoPlasticHalvesAtTheReferenceRate) {
  MaterialSpec mat;
  RheologySpec r;
  r.model = "pseudo_plastic";
  r.parameters.set("initial_viscosity", 10.0);
  r.parameters.set("reference_shear_rate", 0.5);
  mat.rheology = r;
  auto model = make_model(mat);
  EXPECT_DOUBLE_EQ(mu(*model, 0.0), 10.0);
  EXPECT_DOUBLE_EQ(mu(*model, 0.5), 5.0);
  EXPECT_DOUBLE_EQ(mu(*model, 1.5) * 1.5, 10.0 * 1.5 / (1.0 + 3.0));  // tau of eq. 2.4
}

// Herschel & Bulkley 1926: tau = tau_min + K gd^n. With n = 1 it is the Bingham law
// (eqs. 3.24-3.25, mu_B = K) on both sides of the bilinear knee; with n = 0.5 its value at
// gd = 4 1/s is K 4^-0.5 + tau / 4, and the cap bounds the shear-thinning term at rest too.
TEST(Rheology, HerschelBulkleyIsBinghamAtUnitFlowIndexAndItsClosedFormOtherwise) {
  auto hb = [](double k, double n, double tau, Regularisation reg, double cap, double m = 0) {
    MaterialSpec mat = bingham(0, tau, reg, cap, m);
    mat.rheology->model = "herschel_bulkley";
    mat.rheology->parameters = params::Values{{"consistency_index", k}, {"flow_index", n}};
    return mat;
  };
  const auto b = make_model(bingham(0.07, 15.0, Regularisation::Bilinear, 70.0));
  const auto h1 = make_model(hb(0.07, 1.0, 15.0, Regularisation::Bilinear, 70.0));
  for (double gd : {0.0, 0.1, 15.0 / (70.0 - 0.07), 0.5, 1.0, 10.0, 1e3}) {
    EXPECT_DOUBLE_EQ(mu(*h1, gd), mu(*b, gd)) << gd;
    EXPECT_EQ(h1->on_rigid_branch({gd, 0, 0}), b->on_rigid_branch({gd, 0, 0})) << gd;
  }
  EXPECT_DOUBLE_EQ(h1->viscosity_cap(), 70.0);
  EXPECT_DOUBLE_EQ(h1->initial_viscosity(), b->initial_viscosity());
  const auto bp = make_model(bingham(0.07, 15.0, Regularisation::Papanastasiou, 0, 100.0));
  const auto hp = make_model(hb(0.07, 1.0, 15.0, Regularisation::Papanastasiou, 0, 100.0));
  for (double gd : {0.0, 1e-12, 0.01, 1.0}) EXPECT_NEAR(mu(*hp, gd), mu(*bp, gd), 1e-9) << gd;

  const auto thin = make_model(hb(2.0, 0.5, 3.0, Regularisation::Bilinear, 1e3));
  EXPECT_DOUBLE_EQ(mu(*thin, 4.0), 2.0 / 2.0 + 3.0 / 4.0);      // K gd^(n-1) + tau/gd
  EXPECT_DOUBLE_EQ(mu(*thin, 4.0) * 4.0, 3.0 + 2.0 * 2.0);       // tau = tau_min + K gd^n
  EXPECT_DOUBLE_EQ(mu(*thin, 0.0), 1e3);                          // at rest: the cap
  EXPECT_TRUE(thin->on_rigid_branch({1e-4, 0, 0}));
  EXPECT_FALSE(thin->on_rigid_branch({4.0, 0, 0}));
  // no yield stress: a power law, capped at rest
  const auto power = make_model(hb(2.0, 0.5, 0.0, Regularisation::Bilinear, 1e3));
  EXPECT_DOUBLE_EQ(mu(*power, 0.25), 4.0);
  EXPECT_DOUBLE_EQ(mu(*power, 0.0), 1e3);
  EXPECT_FALSE(power->on_rigid_branch({0.0, 0, 0}));

  MaterialSpec no_cap = hb(2.0, 0.5, 3.0, Regularisation::Bilinear, 0);
  try {
    make_model(no_cap);
    FAIL() << "bilinear without max_viscosity accepted";
  } catch (const CaseError& e) {
    EXPECT_EQ(e.where(), "/materials/mud/rheology/regularisation/max_viscosity");
  }
  MaterialSpec thin_papa = hb(2.0, 0.5, 3.0, Regularisation::Papanastasiou, 0, 100.0);
  EXPECT_THROW(make_model(thin_papa), CaseError);
  MaterialSpec bad_n = hb(2.0, 0.0, 3.0, Regularisation::Bilinear, 1e3);
  try {
    make_model(bad_n);
    FAIL() << "flow_index 0 accepted";
  } catch (const CaseError& e) {
    EXPECT_EQ(e.where(), "/materials/mud/rheology/flow_index");
  }
}

// The viscosity at rest, which bounds the explicit viscous step before a run: the bilinear
// cap, or mu_B + m tau_min for Papanastasiou's law (it used to report the bilinear cap
// whatever the regularisation, so a Papanastasiou case passed validation with no advisory
// and stopped at its first step).
TEST(Rheology, BinghamViscosityAtRestFollowsTheRegularisation) {
  EXPECT_DOUBLE_EQ(make_model(bingham(0.07, 15.0, Regularisation::Bilinear, 70.0))->viscosity_at_rest(), 70.0);
  const auto p = make_model(bingham(0.07, 15.0, Regularisation::Papanastasiou, 0, 100.0));
  EXPECT_DOUBLE_EQ(p->viscosity_at_rest(), 0.07 + 100.0 * 15.0);
  EXPECT_NEAR(p->viscosity({1e-12, 0.0, 0.0}), p->viscosity_at_rest(), 1e-6);
}

TEST(Rheology, BadParametersNameTheirPointer) {
  MaterialSpec unknown = bingham(0.1, 1.0);
  unknown.rheology->model = "no_such_model";
  try {
    make_model(unknown);
    FAIL() << "unknown model accepted";
  } catch (const CaseError& e) {
    EXPECT_EQ(e.where(), "/materials/mud/rheology/model");
    EXPECT_NE(std::string(e.what()).find("bingham"), std::string::npos);  // lists the known ones
  }
  MaterialSpec papa = bingham(0.1, 1.0, Regularisation::Papanastasiou, 0, 0);
  try {
    make_model(papa);
    FAIL() << "papanastasiou without exponent accepted";
  } catch (const CaseError& e) {
    EXPECT_EQ(e.where(), "/materials/mud/rheology/regularisation/exponent");
  }
  MaterialSpec low_cap = bingham(1.0, 1.0, Regularisation::Bilinear, 0.5);
  EXPECT_THROW(make_model(low_cap), CaseError);
}

TEST(Rheology, TensorInvariantOfSimpleShearIsTheShearRate) {
  Mat<2> e;
  e << 0.0, 0.3, 0.3, 0.0;  // v_x = 0.3 y: e = grad v + grad v^T (eq. 3.16)
  EXPECT_NEAR(tensor_invariant(e), 0.3, 1e-15);
  Mat<3> e3 = Mat<3>::Zero();
  e3(0, 2) = e3(2, 0) = 2.0;
  EXPECT_NEAR(tensor_invariant(e3), 2.0, 1e-15);
}

TEST(Rheology, PassesUpdateViscosityAndIntegrateStrain) {
  ParticleSet<2> P;
  P.resize(2);
  P.material = {0, 0};
  P.strain_rate.assign(2, Mat<2>::Zero());
  P.shear_rate = {0.0, 2.0};
  P.strain.assign(2, Mat<2>::Zero());
  P.yield_stress.assign(2, 0.0);
  P.strain_rate[1] << 0.0, 2.0, 2.0, 0.0;
  std::vector<std::uint32_t> fluid{0, 1};
  auto model = make_model(bingham(0.07, 15.0, Regularisation::Bilinear, 70.0));
  RheologyPassContext<2> c{&P, &fluid, {model.get()}};
  const ViscosityRange range = update_viscosity<2>(c);
  EXPECT_DOUBLE_EQ(P.mu[0], 70.0);
  EXPECT_DOUBLE_EQ(P.mu[1], 0.07 + 7.5);
  EXPECT_DOUBLE_EQ(P.yield_stress[1], 15.0);
  EXPECT_DOUBLE_EQ(range.min, 7.57);
  EXPECT_DOUBLE_EQ(range.max, 70.0);
  EXPECT_EQ(range.capped, 1);
  for (int k = 0; k < 10; ++k) accumulate_strain<2>(c, 0.01);
  EXPECT_NEAR(P.strain[1](0, 1), 0.2, 1e-14);
  EXPECT_NEAR(tensor_invariant(P.strain[1]), 0.2, 1e-14);
  EXPECT_DOUBLE_EQ(tensor_invariant(P.strain[0]), 0.0);
}

}  // namespace
}  // namespace liqsph::rheology

namespace {

// Eqs. 4.1-4.2 (core/rheology/yield_stress.hpp) as Table 4.2 evaluates them: gamma = 18
// kN/m^3 at mid-depth h = 0.15 m on a 2 % slope gives 54 Pa (Cases 1-2, 53.98 by hand:
// theta = atan 0.02, cos sin = 0.019992), and R = 0.019992 (Case 3).
TEST(Rheology, SlopeYieldStressIsEqs41And42) {
  const double cs = std::cos(std::atan(0.02)) * std::sin(std::atan(0.02));
  EXPECT_NEAR(cs, 0.02 / 1.0004, 1e-12);  // cos sin = tan / (1 + tan^2)
  EXPECT_NEAR(liqsph::rheology::slope_yield_stress(0.02, 18000, 0.15), 53.978, 1e-3);
  EXPECT_NEAR(liqsph::rheology::slope_yield_ratio(0.02), 0.0199920, 1e-7);
  EXPECT_EQ(liqsph::rheology::slope_yield_ratio(0.0), 0.0);
}

}  // namespace
