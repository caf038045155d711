// Base shaking's acceleration history (core/physics/base_shaking.hpp) and the linear
// sloshing reference (core/studies/sloshing_reference.hpp), against closed forms.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "core/physics/base_shaking.hpp"
#include "core/studies/sloshing_reference.hpp"

namespace {

using liqsph::BaseShakingSpec;
using liqsph::base_acceleration;
constexpr double pi = std::numbers::pi;

BaseShakingSpec sinusoid(double A, double f, double duration, double ramp, double start = 0.0) {
  BaseShakingSpec s;
  s.form = BaseShakingSpec::Form::Sinusoid;
  s.start = start;
  s.sinusoid.amplitude = {A, 0.5 * A, 0};
  s.sinusoid.frequency = f;
  s.sinusoid.duration = duration;
  s.sinusoid.ramp = ramp;
  return s;
}

TEST(BaseShaking, SinusoidIsTheSineBetweenItsTapers) {
  const auto s = sinusoid(2.0, 5.0, 4.0, 0.2, 1.0);
  for (double t : {1.3, 2.05, 4.71}) {  // inside [start + ramp, start + duration - ramp]
    const double expect = 2.0 * std::sin(2 * pi * 5.0 * (t - 1.0));
    EXPECT_NEAR(base_acceleration(s, t)[0], expect, 1e-12) << t;
    EXPECT_NEAR(base_acceleration(s, t)[1], 0.5 * expect, 1e-12) << t;
  }
  EXPECT_EQ(base_acceleration(s, 0.99)[0], 0.0);  // before start
  EXPECT_EQ(base_acceleration(s, 5.01)[0], 0.0);  // after the end
  EXPECT_DOUBLE_EQ(liqsph::shaking_end_time(s), 5.0);
}

TEST(BaseShaking, TaperIsAHalfCosineAtBothEnds) {
  const auto s = sinusoid(1.0, 1.0, 10.0, 2.0);
  // t' = 0.25 s into the ramp: w = (1 - cos(pi 0.25 / 2)) / 2, sin(2 pi 0.25) = 1
  EXPECT_NEAR(base_acceleration(s, 0.25)[0], 0.5 * (1 - std::cos(pi * 0.125)), 1e-12);
  // halfway through the ramp w = 1/2; t' = 1.25: sin = 1
  EXPECT_NEAR(base_acceleration(s, 1.25)[0], 0.5 * (1 - std::cos(pi * 1.25 / 2.0)), 1e-12);
  // the closing taper mirrors the opening one: 0.25 s before the end, sin(2 pi 9.75) = -1
  EXPECT_NEAR(base_acceleration(s, 9.75)[0], -0.5 * (1 - std::cos(pi * 0.125)), 1e-12);
}

TEST(BaseShaking, RecordIsLinearBetweenSamplesAndZeroOutside) {
  BaseShakingSpec s;
  s.form = BaseShakingSpec::Form::Record;
  s.start = 0.5;
  s.record.time = {0.0, 0.01, 0.03};
  s.record.acceleration = {{0, 0, 0}, {1.0, -2.0, 0}, {-1.0, 0, 0}};
  EXPECT_NEAR(base_acceleration(s, 0.505)[0], 0.5, 1e-12);
  EXPECT_NEAR(base_acceleration(s, 0.505)[1], -1.0, 1e-12);
  EXPECT_NEAR(base_acceleration(s, 0.52)[0], 0.0, 1e-12);  // halfway from 1 to -1
  EXPECT_NEAR(base_acceleration(s, 0.53)[0], -1.0, 1e-12);  // the last sample itself
  EXPECT_EQ(base_acceleration(s, 0.4)[0], 0.0);
  EXPECT_EQ(base_acceleration(s, 0.6)[0], 0.0);
  EXPECT_NEAR(liqsph::shaking_time_scale(s), 0.01, 1e-15);
}

// The undamped oscillator from rest, eta'' + w^2 eta = F sin(W t): away from resonance
// eta = F / (w^2 - W^2) (sin W t - (W / w) sin w t); at resonance
// eta = F / (2 w^2) (sin w t - w t cos w t).
TEST(SloshingReference, ModeMatchesTheForcedOscillatorInClosedForm) {
  const liqsph::reference::SloshingTank tank{1.0, 0.5, 9.81};
  const double w = liqsph::reference::sloshing_frequency(tank, 1);
  EXPECT_NEAR(w, std::sqrt(9.81 * pi * std::tanh(pi * 0.5)), 1e-12);
  const double beta = liqsph::reference::sloshing_forcing_weight(tank, 1);
  EXPECT_NEAR(beta, 4.0 / (pi * pi), 1e-15);
  EXPECT_EQ(liqsph::reference::sloshing_forcing_weight(tank, 2), 0.0);
  const double A = 0.1, F = w * w / 9.81 * beta * A;
  std::vector<double> times;
  for (int k = 1; k <= 40; ++k) times.push_back(0.1 * k);
  for (double W : {0.4 * w, w}) {
    const auto eta = liqsph::reference::sloshing_mode_history(tank, 1, [&](double t) { return A * std::sin(W * t); }, times);
    double peak = 0.0, worst = 0.0;
    for (std::size_t k = 0; k < times.size(); ++k) {
      const double t = times[k];
      const double exact = W == w ? F / (2 * w * w) * (std::sin(w * t) - w * t * std::cos(w * t))
                                  : F / (w * w - W * W) * (std::sin(W * t) - W / w * std::sin(w * t));
      peak = std::max(peak, std::abs(exact));
      worst = std::max(worst, std::abs(eta[k] - exact));
    }
    EXPECT_LT(worst, 1e-7 * peak) << "W / w = " << W / w;
  }
}

TEST(SloshingReference, SlowShakeTiltsTheSurfaceByAOverG) {
  // The static limit: a constant a reached slowly gives the plane eta = -(x - L/2) a / g.
  const liqsph::reference::SloshingTank tank{2.0, 0.4, 9.81};
  const double a0 = 0.3, T = 50.0;  // a slow half-cosine rise to a0 over T
  auto a = [&](double t) { return t < T ? 0.5 * a0 * (1 - std::cos(pi * t / T)) : a0; };
  for (double x : {0.0, 0.5, 1.3, 2.0}) {
    const auto eta = liqsph::reference::sloshing_elevation_history(tank, x, a, {T}, 201);
    // the cosine series of the tilt converges as 1/n^2: 201 modes leave 0.1 % of L at a wall
    EXPECT_NEAR(eta[0], -(x - 1.0) * a0 / 9.81, 2e-3 * tank.length * a0 / 9.81) << x;
  }
}

}  // namespace
