// The analytic references the studies compare against (core/studies/analytic_references.hpp,
// core/studies/reference_errors.hpp): each solves its equation and its boundary conditions,
// and the error a snapshot gets against it is the L_inf the reference names.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "core/studies/analytic_references.hpp"
#include "core/studies/reference_errors.hpp"

namespace liqsph {
namespace {

using studies::Reference;

// du/dt - nu d2u/dy2 by central differences, relative to the steady scale
template <class U>
double heat_residual(U&& u, double y, double t, double nu, double dy, double dt) {
  const double dudt = (u(y, t + dt) - u(y, t - dt)) / (2 * dt);
  const double d2u = (u(y + dy, t) - 2 * u(y, t) + u(y - dy, t)) / (dy * dy);
  return dudt - nu * d2u;
}

TEST(AnalyticReferences, CouetteStartsAtRestSolvesTheDiffusionEquationAndEndsLinear) {
  const double V0 = 2.5e-5, nu = 1e-6, L = 1e-3;
  auto u = [&](double y, double t) { return reference::couette_velocity(y, t, V0, nu, L); };
  for (double y : {0.1 * L, 0.5 * L, 0.9 * L}) {
    EXPECT_NEAR(u(y, 1e-4), 0.0, 1e-3 * V0) << y;                  // from rest
    EXPECT_NEAR(u(y, 10.0), V0 * y / L, 1e-9 * V0) << y;           // the steady line
    EXPECT_NEAR(heat_residual(u, y, 0.05, nu, 1e-6, 1e-4) * L * L / (nu * V0), 0.0, 1e-3) << y;
  }
  EXPECT_NEAR(u(0.0, 0.2), 0.0, 1e-12);
  EXPECT_NEAR(u(L, 0.2), V0, 1e-3 * V0);  // the series converges slowly at the moving plate
}

TEST(AnalyticReferences, InfiniteSlopeHasNoSlipAtTheBedNoShearAtTheSurfaceAndMatchesEq22sFirstMode) {
  const double F = 9.81 * 0.042, nu = 333.5 / 1800, H = 0.25;
  auto u = [&](double y, double t) { return reference::infinite_slope_velocity(y, t, F, nu, H); };
  const double steady = F * H * H / (2 * nu);
  EXPECT_NEAR(u(H, 20.0), steady, 1e-9 * steady);
  EXPECT_NEAR(u(0.0, 0.1), 0.0, 1e-12);
  EXPECT_NEAR((u(H + 1e-5, 0.1) - u(H - 1e-5, 0.1)) / 2e-5, 0.0, 1e-6 * steady / H);  // du/dy = 0 at the surface
  EXPECT_NEAR(heat_residual(u, 0.1, 0.05, nu, 1e-4, 1e-5) / F, 1.0, 1e-3);          // du/dt = nu u'' + F
  // eq. 2.2 is the first Fourier mode: 32/pi^3 of the exact steady value; it overstates the
  // early start-up, where the higher modes still matter (1.107 at t = 0.05 s, a third of the
  // time constant (2H/pi)^2 / nu = 0.14 s, 1.042 at 0.2 s), and falls to 32/pi^3 from above
  const double pi = std::numbers::pi;
  EXPECT_NEAR(reference::hamada_surface_velocity(100.0, F, nu, H) / steady, 32 / (pi * pi * pi), 1e-12);
  EXPECT_NEAR(reference::hamada_surface_velocity(0.0, F, nu, H), 0.0, 1e-15);
  double previous = 2;
  for (double t : {0.05, 0.1, 0.2, 0.5, 1.0}) {
    const double ratio = reference::hamada_surface_velocity(t, F, nu, H) / u(H, t);
    EXPECT_LT(ratio, previous) << t;
    EXPECT_GT(ratio, 32 / (pi * pi * pi)) << t;
    previous = ratio;
  }
  EXPECT_NEAR(reference::hamada_surface_velocity(0.05, F, nu, H) / u(H, 0.05), 1.107, 0.001);
  EXPECT_NEAR(reference::hamada_surface_velocity(0.2, F, nu, H) / u(H, 0.2), 1.042, 0.001);
  // Table 4.1's EFM-3: mu = 3.4 gf s/cm^2 on a 4.2 % slope, H = 25 cm; with the thesis's
  // rho = 1800 the steady surface velocity is the measured 7.0 cm/s
  EXPECT_NEAR(steady, 0.070, 0.001);
}

TEST(AnalyticReferences, BinghamPoiseuilleIsFlatInThePlugAndZeroAtThePlates) {
  const double F = 2e-4, rho = 1000, mu = 1e-3, tau = 3e-5, W = 1e-3;
  auto u = [&](double y) { return reference::bingham_poiseuille_velocity(y, F, rho, mu, tau, W); };
  const double s0 = tau / (rho * F);
  EXPECT_NEAR(u(0.0), 0.0, 1e-15);
  EXPECT_NEAR(u(W), 0.0, 1e-15);
  EXPECT_DOUBLE_EQ(u(0.5 * W), u(0.5 * W + 0.9 * s0));
  // outside the plug mu u'' = -rho F
  const double y = 0.1 * W, dy = 1e-6;
  EXPECT_NEAR(mu * (u(y + dy) - 2 * u(y) + u(y - dy)) / (dy * dy) / (-rho * F), 1.0, 1e-6);
}

// A channel case whose snapshot is the reference itself, then one particle off by delta
struct Channel {
  CaseSpec spec;
  std::vector<double> pos, vel, kind;
  SnapshotView snap(double t) const {
    const std::size_t n = kind.size();
    return {t, 0, {{"position", "m", 3, n, pos.data()}, {"velocity", "m/s", 2, n, vel.data()}, {"kind", "", 1, n, kind.data()}}};
  }
};

Channel channel(double L) {
  Channel c;
  c.spec.dimension = 2;
  c.spec.spacing = L / 20;
  c.spec.periodic = {true, false, false};
  MaterialSpec m;
  m.name = "w";
  m.dynamic_viscosity = 1e-3;
  c.spec.materials = {m};
  BodySpec fluid;
  fluid.kind = BodyKind::Fluid;
  fluid.shape = BoxShape{{0, 0, 0}, {L, L, 0}};
  BodySpec lower, upper;
  lower.kind = upper.kind = BodyKind::Wall;
  lower.shape = BoxShape{{0, -0.2 * L, 0}, {L, 0, 0}};
  upper.shape = BoxShape{{0, L, 0}, {L, 1.2 * L, 0}};
  c.spec.bodies = {fluid, lower, upper};
  return c;
}

template <class U>
void fill(Channel& c, double L, U&& u) {
  for (int k = 0; k < 20; ++k) {
    const double y = (k + 0.5) * L / 20;
    c.pos.insert(c.pos.end(), {0.5 * L, y, 0});
    c.vel.insert(c.vel.end(), {u(y), 0});
    c.kind.push_back(0);
  }
  c.pos.insert(c.pos.end(), {0.5 * L, -0.1 * L, 0});  // a wall particle, never compared
  c.vel.insert(c.vel.end(), {1.0, 0});
  c.kind.push_back(1);
}

TEST(ReferenceErrors, ASnapshotOfTheReferenceHasNoErrorAndOneOffParticleIsTheLinf) {
  const double L = 1e-3, t = 0.1;
  {  // Couette: the upper plate moves
    Channel c = channel(L);
    c.spec.bodies[2].velocity = {2.5e-5, 0, 0};
    ASSERT_EQ(studies::reference_unavailable(Reference::Couette, c.spec), "");
    fill(c, L, [&](double y) { return reference::couette_velocity(y, t, 2.5e-5, 1e-6, L); });
    EXPECT_LT(studies::snapshot_reference_error(Reference::Couette, c.spec, c.snap(t)), 1e-12);
    c.vel[2 * 7] += 2.5e-7;  // 1 % of V0
    EXPECT_NEAR(studies::snapshot_reference_error(Reference::Couette, c.spec, c.snap(t)), 0.01, 1e-9);
  }
  {  // Couette with the lower plate moving: the profile is mirrored
    Channel c = channel(L);
    c.spec.bodies[1].velocity = {-1e-5, 0, 0};
    fill(c, L, [&](double y) { return reference::couette_velocity(L - y, t, -1e-5, 1e-6, L); });
    EXPECT_LT(studies::snapshot_reference_error(Reference::Couette, c.spec, c.snap(t)), 1e-12);
  }
  {  // infinite slope: a bed below, free surface at the box's top
    Channel c = channel(L);
    c.spec.bodies.pop_back();
    c.spec.gravity = {0.4, -9.8, 0};
    const double steady = 0.4 * L * L / (2 * 1e-6);
    fill(c, L, [&](double y) { return reference::infinite_slope_velocity(y, t, 0.4, 1e-6, L); });
    EXPECT_LT(studies::snapshot_reference_error(Reference::InfiniteSlope, c.spec, c.snap(t)), 1e-12);
    c.vel[2 * 19] -= 0.02 * steady;
    EXPECT_NEAR(studies::snapshot_reference_error(Reference::InfiniteSlope, c.spec, c.snap(t)), 0.02, 1e-9);
  }
  {  // Bingham: relative to the plug velocity
    Channel c = channel(L);
    c.spec.gravity = {2e-4, 0, 0};
    RheologySpec r;
    r.model = "bingham";
    r.parameters.set("plastic_viscosity", 1e-3);
    r.yield_stress.constant = 3e-5;
    c.spec.materials[0].dynamic_viscosity = 0;
    c.spec.materials[0].rheology = r;
    auto u = [&](double y) { return reference::bingham_poiseuille_velocity(y, 2e-4, 1000, 1e-3, 3e-5, L); };
    fill(c, L, u);
    EXPECT_LT(studies::snapshot_reference_error(Reference::BinghamPoiseuille, c.spec, c.snap(t)), 1e-12);
    c.vel[0] += 0.05 * u(0.5 * L);
    EXPECT_NEAR(studies::snapshot_reference_error(Reference::BinghamPoiseuille, c.spec, c.snap(t)), 0.05, 1e-9);
  }
}

TEST(ReferenceErrors, ACaseThatCannotHaveTheReferenceSaysWhy) {
  Channel c = channel(1e-3);
  EXPECT_NE(studies::reference_unavailable(Reference::Couette, c.spec).find("moves along x"), std::string::npos);
  EXPECT_NE(studies::reference_unavailable(Reference::BinghamPoiseuille, c.spec).find("Bingham"), std::string::npos);
  c.spec.gravity = {0.4, -9.8, 0};
  c.spec.periodic = {false, false, false};
  EXPECT_NE(studies::reference_unavailable(Reference::InfiniteSlope, c.spec).find("periodic"), std::string::npos);
  for (const char* name : {"poiseuille", "hydrostatic", "martin_moyce", "bingham_poiseuille", "couette", "infinite_slope"})
    EXPECT_EQ(studies::reference_name(*studies::reference_from_name(name)), std::string(name));
  EXPECT_FALSE(studies::reference_from_name("Poiseuille"));
}

}  // namespace
}  // namespace liqsph
