#pragma once
// A hydrostatic start that is in discrete balance (issue 9 §3): a tank of fluid at rest
// starts with zero net force on its interior particles to round-off.
//
// Two things put the naive start (rho from p = rho0 g d, m = rho0 dx^D) out of balance:
//  - mass and density disagree: the pressure term weighs p_j / rho_j^2 by m_j, so a
//    particle whose density is hydrostatic but whose mass is rho0 V carries the volume
//    m/rho = V rho0/rho instead of V; the error is a fraction g d / c0^2 of a term of size
//    p/(rho h), i.e. a few % of g in a tank at c0 = 10 sqrt(g H). So m = rho V.
//  - the lattice sum of the gradient moment, M = -sum_j V_j y_ij dW/dy, is not exactly 1
//    (quintic at h = 1.05 dx: 1.00023), so the discrete pressure gradient of an exact
//    profile is M grad p. The profile is built for g / M instead.
// The profile itself is the exact hydrostatic one of the Tait EOS (eq. 3.23),
// dp/dd = rho(p) g, rather than the linear p = rho0 g d, so that m = rho V holds the
// right weight of fluid over every depth.
#include "core/case_spec.hpp"
#include "core/physics/tait.hpp"  // tait_density, for the profile's densities

namespace liqsph {

// M = -sum over the lattice offsets o != 0 of dx^D o_v dW/dx_v(o), along one lattice axis
// v, for the kernel at h = ratio dx (independent of dx). 1 in the continuum limit.
double lattice_gradient_moment(KernelKind kernel, int dimension, double smoothing_ratio);

// Pressure at depth d below a free surface (p = 0) of a Tait fluid (eq. 3.23,
// p = B ((rho/rho0)^gamma - 1)) under gravity g: the solution of dp/dd = rho(p) g,
//   p = B ((1 + (gamma - 1)/gamma rho0 g d / B)^(gamma/(gamma - 1)) - 1)   (gamma > 1),
//   p = B (exp(rho0 g d / B) - 1)                                          (gamma = 1).
double tait_hydrostatic_pressure(double rho0, double B, double gamma, double g, double depth);


}  // namespace liqsph
