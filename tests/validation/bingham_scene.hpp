#pragma once
// Plane Bingham Poiseuille at any resolution and Bingham number, from the shipped case
// cases/bingham-poiseuille.json (W = 1 mm, F = 2e-4 m/s^2, rho = 1000, mu_B = 1e-3 Pa s):
// n particles across the channel, plates 4 dx thick (a full kernel support), the plug
// half-width s0 = tau_y / (rho F) at `plug_fraction` of L = W/2, the bilinear cap at
// `cap_ratio` mu_B, and the explicit (adaptive dt) or implicit (CFL dt) viscosity solve.
// Shared by tests/validation/bingham_poiseuille_test.cpp and bench/bingham_plug.cpp.
#include <algorithm>
#include <cmath>

#include "core/sim/simulation.hpp"
#include "core/studies/analytic_references.hpp"
#include "tests/validation/case_files.hpp"

namespace liqsph::testing {

inline constexpr double kChannelWidth = 1e-3;

inline CaseSpec bingham_channel(int n, double plug_fraction, double cap_ratio, bool implicit) {
  CaseSpec spec = load_case("bingham-poiseuille.json");
  const double W = kChannelWidth, dx = W / n, wall = 4 * dx;
  const double length = std::max(5e-4, 8 * dx);  // a periodic axis needs 2.5 kernel supports
  RheologySpec& r = *spec.materials[0].rheology;
  r.yield_stress.constant = plug_fraction * 0.5 * W * spec.materials[0].density * spec.gravity[0];
  r.max_viscosity = cap_ratio * r.parameters["plastic_viscosity"];
  spec.spacing = dx;
  spec.domain_min = {0, -wall - dx, 0};
  spec.domain_max = {length, W + wall + dx, 0};
  spec.bodies[0].shape = BoxShape{{0, 0, 0}, {length, W, 0}};
  spec.bodies[1].shape = BoxShape{{0, -wall, 0}, {length, 0, 0}};
  spec.bodies[2].shape = BoxShape{{0, W, 0}, {length, W + wall, 0}};
  spec.probes.clear();
  spec.output.snapshot_fields.clear();
  if (implicit) spec.viscosity_solver = ViscositySolverSpec{ViscositySolver::Implicit, 1e-10, 5000};
  return spec;
}

struct PlugErrors {
  double linf = 0;      // max |u - u_ref| over the fluid / u_plug
  double plug = 0;      // (mean u inside the analytic plug - u_plug) / u_plug, signed
  double rigidity = 0;  // (max u - min u) / u_plug over the plug core, |s| < s0 - 3h (one
                        // kernel support inside the yield surface, which the smoothed
                        // strain rate reaches)
};

inline PlugErrors plug_errors(const Simulation<2>& sim, const CaseSpec& spec) {
  const auto& r = *spec.materials[0].rheology;
  const double F = spec.gravity[0], rho = spec.materials[0].density, W = kChannelWidth;
  const double mu = r.parameters["plastic_viscosity"], tau = r.yield_stress.constant, s0 = tau / (rho * F);
  const double u_plug = reference::bingham_poiseuille_velocity(0.5 * W, F, rho, mu, tau, W);
  const auto& P = sim.particles();
  PlugErrors e;
  double sum = 0, lo = 1e300, hi = -1e300;
  long count = 0;
  for (auto i : sim.fluid_slots()) {
    const double y = P.x[i][1], u = P.v[i][0], s = std::abs(y - 0.5 * W);
    e.linf = std::max(e.linf, std::abs(u - reference::bingham_poiseuille_velocity(y, F, rho, mu, tau, W)));
    if (s < s0) sum += u, ++count;
    if (s < s0 - 3 * sim.smoothing_length()) lo = std::min(lo, u), hi = std::max(hi, u);
  }
  e.linf /= u_plug;
  e.plug = count ? (sum / count - u_plug) / u_plug : 0.0;
  e.rigidity = hi >= lo ? (hi - lo) / u_plug : 0.0;
  return e;
}

}  // namespace liqsph::testing
