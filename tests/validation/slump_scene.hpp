#pragma once
// A Bingham slump: a column a wide and H tall of viscoplastic material collapsing on a
// floor in a box (walls left at x = 0 and right at x = L), released from rest. It flows
// while its weight beats its yield stress and then must stop: the arrest state of
// issue 9. Shared by tests/validation/slump_arrest_test.cpp and bench/slump_arrest.cpp.
#include <algorithm>
#include <cmath>

#include "core/sim/simulation.hpp"
#include "tests/validation/scenes.hpp"

namespace liqsph::testing {

struct SlumpParameters {
  double a = 0.1, H = 0.1, L = 0.4, dx = 0.005;  // m
  double rho = 1000, mu_b = 1.0, tau_y = 100.0;  // kg/m^3, Pa s, Pa
  double cap_ratio = 100;                        // bilinear cap / mu_B
  bool implicit = false;
};

inline CaseSpec slump(const SlumpParameters& s) {
  CaseSpec c;
  c.name = "bingham-slump";
  c.dimension = 2;
  c.spacing = s.dx;
  const double t = 4 * s.dx;
  c.domain_min = {-t - s.dx, -t - s.dx, 0};
  c.domain_max = {s.L + t + s.dx, 2.5 * s.H, 0};
  MaterialSpec m{"water", s.rho, 10.0 * std::sqrt(9.81 * s.H), 7.0, 0.0, {}};
  RheologySpec r;
  r.model = "bingham";
  r.parameters.set("plastic_viscosity", s.mu_b);
  r.yield_stress.constant = s.tau_y;
  r.regularisation = Regularisation::Bilinear;
  r.max_viscosity = s.cap_ratio * s.mu_b;
  r.json_pointer = "/materials/water/rheology";
  m.rheology = r;
  c.materials.push_back(m);
  c.bodies.push_back(box_body("column", BodyKind::Fluid, {0, 0, 0}, {s.a, s.H, 0}));
  c.bodies.push_back(box_body("floor", BodyKind::Wall, {-t, -t, 0}, {s.L + t, 0, 0}));
  c.bodies.push_back(box_body("left", BodyKind::Wall, {-t, 0, 0}, {0, 2 * s.H, 0}));
  c.bodies.push_back(box_body("right", BodyKind::Wall, {s.L, 0, 0}, {s.L + t, 2 * s.H, 0}));
  c.gravity = {0, -9.81, 0};
  c.viscosity = ViscosityForm::Morris;
  c.walls.lennard_jones = LennardJonesSpec{5 * 9.81 * s.H, s.dx, 12, 6};
  c.smoothing_ratio = 1.1;
  c.time_step.adaptive = true;
  c.limits.max_density_deviation = 0.1;
  c.end_time = 2.0;
  if (s.implicit) c.viscosity_solver = ViscositySolverSpec{ViscositySolver::Implicit, 1e-10, 5000};
  return c;
}

struct SlumpState {
  double kinetic = 0;    // J/m: 1/2 sum m v^2
  double max_speed = 0;  // m/s
  double front = 0;      // m: largest x of a fluid particle
  double height = 0;     // m: largest y of a fluid particle within 2 dx of the left wall
};

inline SlumpState slump_state(const Simulation<2>& sim) {
  const auto& P = sim.particles();
  const double dx = sim.spec().spacing;
  SlumpState s;
  for (auto i : sim.fluid_slots()) {
    s.kinetic += 0.5 * P.m[i] * P.v[i].squaredNorm();
    s.max_speed = std::max(s.max_speed, P.v[i].norm());
    s.front = std::max(s.front, P.x[i][0]);
    if (P.x[i][0] < 2 * dx) s.height = std::max(s.height, P.x[i][1]);
  }
  return s;
}

}  // namespace liqsph::testing
