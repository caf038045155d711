#pragma once
// Linear sloshing in a rectangular tank shaken along its length (issue 13 §2's reference):
// inviscid, irrotational, small-amplitude waves in a 2D tank of length L and still depth H,
// x from the left wall, the container accelerating by a(t) along +x from rest with a flat
// surface (Faltinsen & Timokha 2009, Sloshing, ch. 5; Ibrahim 2005, ch. 1).
//
// In the container's frame the forcing is the body force -a(t) along x. With the velocity
// potential phi = sum_n c_n(t) cos(k_n x) cosh(k_n (z + H)), k_n = n pi / L, the free-surface
// conditions eta_t = phi_z and phi_t + g eta + a(t) (x - L/2) = 0 give, for the elevation
// eta(x, t) = sum_n eta_n(t) cos(k_n x),
//   eta_n'' + w_n^2 eta_n = (w_n^2 / g) beta_n a(t),   w_n^2 = g k_n tanh(k_n H),
// with beta_n = 4 L / (n pi)^2 for odd n (the cosine series of -(x - L/2)) and 0 for even n:
// a horizontal shake excites only the antisymmetric modes. The static limit w << w_1 is the
// plane eta = -(x - L/2) a / g, normal to g - a. Each mode is a forced oscillator, integrated
// here by RK4 (exact to 1e-8 of its amplitude at 400 steps per period of the faster of w_n
// and the forcing), so any a(t) -- a tapered sinusoid, a record -- has a reference.
#include <functional>
#include <vector>

namespace liqsph::reference {

struct SloshingTank {
  double length = 1.0;  // L, m
  double depth = 0.5;   // H, m
  double g = 9.81;      // m/s^2
};

// w_n = sqrt(g k_n tanh(k_n H)), rad/s.
double sloshing_frequency(const SloshingTank& tank, int n);

// The cosine coefficient of the static tilt: eta_n = beta_n a / g (beta_n = 4 L / (n pi)^2,
// odd n; 0 for even n).
double sloshing_forcing_weight(const SloshingTank& tank, int n);

// eta_n(t) at each of `times` (ascending, >= 0) for the base acceleration a(t) (m/s^2 along
// +x) starting from rest at t = 0.
std::vector<double> sloshing_mode_history(const SloshingTank& tank, int n, const std::function<double(double)>& a,
                                          const std::vector<double>& times);

// eta(x, t) summed over the first `modes` modes (odd n <= modes).
std::vector<double> sloshing_elevation_history(const SloshingTank& tank, double x,
                                               const std::function<double(double)>& a,
                                               const std::vector<double>& times, int modes = 31);

}  // namespace liqsph::reference
