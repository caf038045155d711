// Gravity flow of a viscous fluid and of a water-clay Bingham mixture (thesis §3.5.3,
// Tables 3.5-3.6, Figs. 3.16-3.20): the same 0.2 m column released in a 1 m tank. The
// thesis: the viscous surface ends level; the Bingham one freezes with a slope, and the
// displacement of the particle at X = 60 cm, Y = 10 cm is half the viscous one.
// A frozen Bingham layer obeys rho g h |dh/dx| <= tau_y (the static limit of a yield-stress
// fluid, e.g. Liu & Mei 1989), so across half the tank its surface can differ by at most
// Delta(h^2)/2 = tau_y/(rho g) * 0.5 m: the test bounds the slope from both sides.
// The thesis also reports the Bingham peak velocity as half the viscous one; with eq. 3.25
// the mixture (mu_B = 0.07 Pa s, tau_y = 15 Pa against a 2.8 kPa column) yields at once and
// runs faster than the 5 Pa s fluid, as it does here: bench/RESULTS.md sets both side by
// side, and the test pins our reading. The cap a fixed dt of 1e-4 s carries here (50 Pa s)
// lets the unyielded mud creep at tau / 50 Pa s, so the frozen relief is modest; what marks
// the freeze is that most of the mud sits below its yield stress, which a fluid without
// one cannot do.
// The displacement compared is the median over the particles that start within 2.2 dx of
// X60-Y10 (the thesis's particle and its nearest neighbours), not the one particle: the
// particle starts on the column's free face, and its own end point is chaotic. A change
// of 0.25 % in the starting masses (issue 9's balanced start) moved the Bingham probe
// particle's displacement from 0.225 m to 0.061 m while the median of its 8 neighbours
// moved from 0.275 m to 0.288 m (the viscous one: 0.393 m to 0.397 m).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "core/sim/run.hpp"
#include "tests/validation/case_files.hpp"
#include "tests/validation/memory_sink.hpp"

namespace liqsph {
namespace {

struct Outcome {
  double peak_speed = 0, final_disp = 0;   // probe X60-Y10, m/s and m
  double near_disp = 0;                    // median over X60-Y10's neighbourhood, m
  double surface_range = 0;                // max - min free-surface height over the tank, m
  double unyielded = 0;                    // fraction of fluid with shear stress < yield stress
  RunSummary summary;
};

// Free-surface height in 2 cm bins of the tank from the final snapshot's positions
// (fluid rows only: the walls sit at y <= 0 and x <= 0 or >= 1).
double surface_range(const std::vector<double>& xyz, double dx) {
  std::vector<double> top(50, -1.0);
  for (std::size_t k = 0; k + 2 < xyz.size(); k += 3) {
    const double x = xyz[k], y = xyz[k + 1];
    if (x <= 0 || x >= 1.0 || y <= 0) continue;
    const auto bin = static_cast<std::size_t>(x / 0.02);
    top[std::min<std::size_t>(bin, 49)] = std::max(top[std::min<std::size_t>(bin, 49)], y + 0.5 * dx);
  }
  // the bins at the walls see the wall corner; keep the inner ones
  const auto first = top.begin() + 2, last = top.end() - 2;
  return *std::max_element(first, last) - *std::min_element(first, last);
}

Outcome run(const std::string& file, double end) {
  CaseSpec spec = testing::load_case(file);
  spec.end_time = end;
  spec.output.snapshot_times = {end};
  testing::MemorySink sink;
  Outcome o;
  o.summary = run_case(spec, sink);
  const auto k = sink.probe_index("X60-Y10");
  const auto& q = sink.header.probes.at(k).quantities;  // displacement (2), velocity (2), ...
  for (const auto& s : sink.samples) {
    if (s.probe != k) continue;
    o.peak_speed = std::max(o.peak_speed, std::hypot(s.values[2], s.values[3]));
    o.final_disp = std::hypot(s.values[0], s.values[1]);
  }
  EXPECT_EQ(q.at(0).name, "displacement");
  EXPECT_EQ(q.at(1).name, "velocity");
  o.surface_range = surface_range(sink.snapshot_positions.back(), spec.spacing);
  {  // median displacement of the particles that start within 2.2 dx of X60-Y10
    const auto& x = sink.snapshot_positions.back();
    const auto& u = sink.last_fields.at("displacement");  // 2 components in a 2-D snapshot
    const auto& kind = sink.last_fields.at("kind");
    const double r = 2.2 * spec.spacing;
    std::vector<double> near;
    for (std::size_t i = 0; i < kind.size(); ++i) {
      if (kind[i] != 0) continue;
      const double x0 = x[3 * i] - u[2 * i], y0 = x[3 * i + 1] - u[2 * i + 1];
      if (std::hypot(x0 - 0.6, y0 - 0.1) < r) near.push_back(std::hypot(u[2 * i], u[2 * i + 1]));
    }
    EXPECT_GE(near.size(), 6u);
    std::sort(near.begin(), near.end());
    o.near_disp = near.empty() ? 0.0 : near[near.size() / 2];
  }
  if (sink.last_fields.count("yielded")) {
    const auto& y = sink.last_fields.at("yielded");
    const auto& kind = sink.last_fields.at("kind");
    double fluid = 0, below = 0;
    for (std::size_t i = 0; i < y.size(); ++i)
      if (kind[i] == 0) { fluid += 1; below += y[i] == 0 ? 1 : 0; }
    o.unyielded = below / fluid;
  }
  EXPECT_EQ(sink.non_finite_values, 0);
  return o;
}

TEST(GravityFlow, BinghamFreezesSlopedAtAboutHalfTheViscousSpeed) {
  const Outcome viscous = run("gravity-flow-viscous.json", 3.0);
  const Outcome bingham = run("gravity-flow-bingham.json", 3.0);
  std::printf("viscous: peak %.3f m/s, disp %.3f m (neighbourhood %.3f m), surface range %.4f m (%.1f s wall)\n",
              viscous.peak_speed, viscous.final_disp, viscous.near_disp, viscous.surface_range,
              viscous.summary.wall_seconds);
  std::printf("bingham: peak %.3f m/s, disp %.3f m (neighbourhood %.3f m), surface range %.4f m, unyielded %.2f (%.1f s "
              "wall), mu_eff %.3g..%.3g\n",
              bingham.peak_speed, bingham.final_disp, bingham.near_disp, bingham.surface_range, bingham.unyielded,
              bingham.summary.wall_seconds,
              bingham.summary.viscosity.min, bingham.summary.viscosity.max);
  ASSERT_EQ(viscous.summary.outcome, RunOutcome::Completed);
  ASSERT_EQ(bingham.summary.outcome, RunOutcome::Completed);
  // the wall impacts compress single particles by about v/c (the case's description)
  EXPECT_LT(bingham.summary.peak_density_deviation, 0.15);
  EXPECT_LT(viscous.surface_range, 0.006);  // level: within about one particle
  // Bingham: sloped, and no steeper than the yield stress can hold
  const double tau_over_rho_g = 15.0 / (1452.0 * 9.81);
  const double mean_depth = 0.04;  // 0.2 m x 0.2 m spread over 1 m
  const double frozen_bound = tau_over_rho_g * 0.5 / mean_depth;
  EXPECT_GT(bingham.surface_range, viscous.surface_range);
  EXPECT_LT(bingham.surface_range, 1.5 * frozen_bound);
  EXPECT_GT(bingham.unyielded, 0.5);  // frozen: most of the mud below its yield stress
  const double disp_ratio = bingham.near_disp / viscous.near_disp;
  EXPECT_GT(disp_ratio, 0.3);  // thesis: half
  EXPECT_LT(disp_ratio, 0.85);
  EXPECT_GT(bingham.peak_speed, viscous.peak_speed);  // see the header comment
}

}  // namespace
}  // namespace liqsph
