// Base shaking (issue 13 §2) against linear sloshing theory (core/studies/sloshing_reference):
// the shipped cases/sloshing-tank.json, a 1 m x 0.5 m tank of water shaken along x.
//   - Well below the first sloshing frequency the surface stays a plane normal to g - a(t):
//     the static tilt -(x - L/2) a / g, amplified by the first mode's 1 / (1 - (f / f1)^2).
//   - At resonance the first mode grows as linear theory says.
// The elevation is read from the particles' volumes V = m / rho, not from a surface
// tracker: sum_i V_i phi(x_i) over the fluid is the integral of phi over the wetted area, so
// its change from t = 0 is the integral of phi(x) eta(x) dx. With phi = cos(pi x / L) that is
// (L / 2) eta_1, the first mode's amplitude; with phi = x - L/2 it is the surface's first
// moment. Both are smooth in the particle positions, which a top-particle gauge is not.
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "core/sim/simulation.hpp"
#include "core/studies/sloshing_reference.hpp"
#include "tests/validation/case_files.hpp"

namespace liqsph {
namespace {

constexpr double pi = std::numbers::pi;
constexpr double kL = 1.0, kH = 0.5, kG = 9.81;

struct Moments {
  double mode1 = 0.0;   // sum V cos(pi x / L)
  double moment = 0.0;  // sum V (x - L/2)
  double mode3 = 0.0;   // sum V cos(3 pi x / L)
};

Moments moments(const Simulation<2>& sim) {
  const auto& P = sim.particles();
  Moments m;
  for (auto i : sim.fluid_slots()) {
    const double V = P.m[i] / P.rho[i], x = P.x[i][0];
    m.mode1 += V * std::cos(pi * x / kL);
    m.moment += V * (x - 0.5 * kL);
    m.mode3 += V * std::cos(3 * pi * x / kL);
  }
  return m;
}

struct History {
  std::vector<double> t, eta1, eta3, moment;  // eta_1, eta_3 (m), the first moment of eta (m^2)
};

History run_and_sample(const CaseSpec& spec, double every) {
  Simulation<2> sim(spec);
  const Moments m0 = moments(sim);
  History h;
  double next = every;
  while (sim.time() < spec.end_time - 1e-12) {
    sim.clamp_next_dt(next - sim.time());
    const auto stop = sim.step();
    EXPECT_FALSE(stop) << (stop ? stop->message : "");
    if (stop) break;
    if (sim.time() >= next - 1e-12) {
      const Moments m = moments(sim);
      h.t.push_back(sim.time());
      h.eta1.push_back(2.0 / kL * (m.mode1 - m0.mode1));
      h.eta3.push_back(2.0 / kL * (m.mode3 - m0.mode3));
      h.moment.push_back(m.moment - m0.moment);
      next += every;
    }
  }
  return h;
}

std::function<double(double)> shaking_of(const CaseSpec& spec) {
  return [s = *spec.base_shaking](double t) { return base_acceleration(s, t)[0]; };
}

// Below resonance the surface is the static plane normal to g - a(t), amplified, plus the
// small free sloshing the taper starts: linear theory holds all three.
TEST(Shaking, BelowResonanceTheSurfaceFollowsLinearTheory) {
  CaseSpec spec = testing::load_case("sloshing-tank.json");
  ASSERT_TRUE(spec.base_shaking);
  const reference::SloshingTank tank{kL, kH, kG};
  const double f1 = reference::sloshing_frequency(tank, 1) / (2 * pi);
  auto& s = spec.base_shaking->sinusoid;
  s.frequency = 0.4 * f1;
  s.amplitude = {0.5, 0, 0};  // a static tilt of 5 %: 2.5 cm at the walls
  s.duration = 1.5 / s.frequency;
  s.ramp = 0.25 / s.frequency;
  spec.end_time = s.duration;
  const History h = run_and_sample(spec, 0.05);
  ASSERT_FALSE(h.t.empty());

  // linear theory's first moment: sum_n eta_n int (x - L/2) cos(k_n x) dx = -sum_n eta_n beta_n L / 2
  std::vector<double> lin(h.t.size(), 0.0), lin1, lin3;
  for (int n = 1; n <= 31; n += 2) {
    const auto eta_n = reference::sloshing_mode_history(tank, n, shaking_of(spec), h.t);
    if (n == 1) lin1 = eta_n;
    if (n == 3) lin3 = eta_n;
    for (std::size_t k = 0; k < h.t.size(); ++k) lin[k] -= eta_n[k] * reference::sloshing_forcing_weight(tank, n) * kL / 2;
  }
  double peak = 0, worst = 0, peak1 = 0, worst1 = 0, peak3 = 0, worst3 = 0, static_peak = 0;
  for (std::size_t k = 0; k < h.t.size(); ++k) {
    peak = std::max(peak, std::abs(lin[k]));
    worst = std::max(worst, std::abs(h.moment[k] - lin[k]));
    peak1 = std::max(peak1, std::abs(lin1[k]));
    worst1 = std::max(worst1, std::abs(h.eta1[k] - lin1[k]));
    peak3 = std::max(peak3, std::abs(lin3[k]));
    worst3 = std::max(worst3, std::abs(h.eta3[k] - lin3[k]));
    // the plane normal to g - a: eta = -(x - L/2) a / g, first moment -a L^3 / (12 g)
    static_peak = std::max(static_peak, std::abs(shaking_of(spec)(h.t[k])) * kL * kL * kL / (12 * kG));
  }
  std::printf("slow shake (f = 0.4 f1): first moment peak %.4g (linear theory), %.4g (static plane); "
              "largest difference %.3g (%.1f %%); eta_1 peak %.4g m, largest difference %.3g m (%.1f %%)\n",
              peak, static_peak, worst, 100 * worst / peak, peak1, worst1, 100 * worst1 / peak1);
  std::printf("  eta_3 peak %.3g m (linear theory), largest difference %.3g m (%.1f %% of eta_1's peak)\n", peak3,
              worst3, 100 * worst3 / peak1);
  EXPECT_GT(peak, 1.1 * static_peak);  // the dynamic amplification 1 / (1 - 0.16) shows
  EXPECT_LT(worst, 0.1 * peak);
  EXPECT_LT(worst1, 0.1 * peak1);
  // the surface's shape, not only its tilt: the third mode (1/9 of the first in a plane)
  // follows linear theory to a tenth of the first mode's peak
  EXPECT_LT(worst3, 0.1 * peak1);
}

TEST(Shaking, AtResonanceTheFirstModeGrowsAsLinearTheorySays) {
  const CaseSpec spec = testing::load_case("sloshing-tank.json");
  ASSERT_TRUE(spec.base_shaking);
  const reference::SloshingTank tank{kL, kH, kG};
  const double f1 = reference::sloshing_frequency(tank, 1) / (2 * pi);
  EXPECT_NEAR(spec.base_shaking->sinusoid.frequency, f1, 1e-4);  // the case is at resonance
  const History h = run_and_sample(spec, 0.02);
  ASSERT_FALSE(h.t.empty());
  const auto lin = reference::sloshing_mode_history(tank, 1, shaking_of(spec), h.t);
  // the last period's peak, and the error over the whole run
  const double T1 = 1 / f1, t_end = h.t.back();
  double peak_lin = 0, peak_sph = 0, worst = 0;
  for (std::size_t k = 0; k < h.t.size(); ++k) {
    worst = std::max(worst, std::abs(h.eta1[k] - lin[k]));
    if (h.t[k] < t_end - T1) continue;
    peak_lin = std::max(peak_lin, std::abs(lin[k]));
    peak_sph = std::max(peak_sph, std::abs(h.eta1[k]));
  }
  std::printf("resonance: last period's first-mode peak %.4g m (SPH) against %.4g m (linear theory), %+.1f %%; "
              "largest difference over the run %.3g m (%.1f %% of the peak)\n",
              peak_sph, peak_lin, 100 * (peak_sph / peak_lin - 1), worst, 100 * worst / peak_lin);
  EXPECT_NEAR(peak_sph / peak_lin, 1.0, 0.1);
  EXPECT_LT(worst, 0.15 * peak_lin);
}

}  // namespace
}  // namespace liqsph
