// EFM-3 read as a Bingham fluid (cases/efm3-hamada-bingham.json, issue 12 §2), shortened to
// 1 s at 10 particles deep. tau_min = 54 Pa (eq. 4.1, Table 4.2) and mu_B = 140.6 Pa s (the
// measured secant viscosity 333.5 Pa s at gamma-dot = 0.28 1/s, less tau_min / gamma-dot).
// The reference is the steady Bingham layer on an infinite slope: the top
// d0 = tau_min / (rho g sin(theta)) = 7.3 cm rides as a rigid plug, and below it
//   u(y) = (rho g sin(theta) (H y - y^2 / 2) - tau_min y) / mu_B   (y above the bed).
// The closed box levels the surface before the layer gets there, so the test holds the
// shape of the profile at the peak (u / u_top) to it, the plug to rigid, and the peak to
// below the steady plug speed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/sim/run.hpp"
#include "tests/validation/case_files.hpp"
#include "tests/validation/memory_sink.hpp"

namespace liqsph {
namespace {

constexpr double kH = 0.25, kEnd = 1.0;

TEST(HamadaBingham, APlugRidesTheShearedBaseWithTheSteadyBinghamProfile) {
  CaseSpec spec = testing::load_case("efm3-hamada-bingham.json");
  spec.spacing = 0.025;
  spec.end_time = kEnd;
  spec.output.snapshot_times = {kEnd};
  testing::MemorySink sink;
  const RunSummary s = run_case(spec, sink);
  ASSERT_EQ(s.outcome, RunOutcome::Completed) << s.reason;

  const auto& rh = *spec.materials.at(0).rheology;
  const double rho = spec.materials.at(0).density, F = spec.gravity[0];  // g sin(theta)
  const double tau = rh.yield_stress.constant, mu = rh.parameters["plastic_viscosity"];
  EXPECT_NEAR(tau, 54.0, 0.05);
  const double d0 = tau / (rho * F), y_plug = kH - d0;  // 7.3 cm
  auto steady = [&](double y) {
    y = std::min(y, y_plug);
    return (rho * F * (kH * y - 0.5 * y * y) - tau * y) / mu;
  };

  // the peak of the top of the central section
  const std::size_t k = sink.probe_index("section-x1.5m");
  const ProbeLayout& layout = sink.header.probes.at(k);
  const int n = layout.quantities.at(0).width;  // velocity_x: one value per sample point
  ASSERT_EQ(layout.quantities.at(0).name, "velocity_x");
  std::vector<double> y(n);
  for (int i = 0; i < n; ++i) y[i] = layout.coordinates.at(3 * i + 1);
  const auto top = sink.series("section-x1.5m", n - 1);
  ASSERT_GT(top.size(), 20u);
  std::size_t at_peak = 0;
  for (std::size_t j = 0; j < top.size(); ++j)
    if (top[j].second > top[at_peak].second) at_peak = j;
  const double peak = top[at_peak].second, t_peak = top[at_peak].first;
  std::printf("top of the central section: peak %.4f m/s at %.2f s; steady plug on an infinite slope %.4f m/s\n",
              peak, t_peak, steady(kH));
  EXPECT_LT(peak, steady(kH));
  EXPECT_GT(peak, 0.6 * steady(kH));
  EXPECT_GT(t_peak, 0.3);

  // at the peak: the plug is rigid, and the sheared base has the steady profile's shape
  const double h = spec.smoothing_ratio * spec.spacing;
  int plug = 0, sheared = 0;
  for (int i = 0; i < n; ++i) {
    const double u = sink.series("section-x1.5m", i).at(at_peak).second;
    if (y[i] > y_plug + h) {
      EXPECT_NEAR(u / peak, 1.0, 0.01) << "y = " << y[i];
      ++plug;
    } else if (y[i] > 2 * h) {
      EXPECT_NEAR(u / peak, steady(y[i]) / steady(kH), 0.05) << "y = " << y[i];
      ++sheared;
    }
  }
  EXPECT_GE(plug, 2);
  EXPECT_GE(sheared, 8);
}

}  // namespace
}  // namespace liqsph
