// The symmetric pair loop (core/physics/pair_terms.hpp: each pair once, Newton's third law,
// per-thread partial sums) against the loop over every (i, j) it replaced
// (pair_reference.hpp), on states from real runs: shipped cases stepped a while, then their
// velocities, densities, pressures, viscosities and strain rates stirred so that every term
// is far from zero. Every valid combination of terms that the cases compile, in 2D and 3D,
// with walls, with periodic images, with every kernel whose support the grid covers, and
// with 1 and 2 threads, must agree to 1e-10 of each field's largest value: the two loops
// add the same terms in another order, so they differ by round-off only, where a lost or
// doubled pair would show at 1e-3 or more.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "core/boundary/wall_treatment.hpp"
#include "core/kernels/kernels.hpp"
#include "core/sim/simulation.hpp"
#include "tests/sim/pair_reference.hpp"
#include "tests/sim/stirred_state.hpp"
#include "tests/validation/case_files.hpp"

namespace liqsph {
namespace {

template <int D>
PairContext<D> context_for(const Simulation<D>& sim, ParticleSet<D>& P, double support, bool fourtakas,
                           bool xsph_over_walls) {
  PairContext<D> c;
  c.particles = &P;
  c.grid = &sim.grid();
  c.fluid = &sim.fluid_slots();
  c.h = sim.smoothing_length();
  c.support = support;
  c.gravity = Vec<D>::Zero();
  c.gravity[D - 1] = -9.81;
  c.av_alpha = 0.05, c.av_beta = 0.5, c.av_phi2 = std::pow(0.1 * c.h, 2);
  c.xsph_epsilon = 0.3, c.xsph_over_walls = xsph_over_walls;
  c.beta_max = 1.5, c.eta2 = std::pow(0.1 * c.h, 2);
  c.ddt_2delta_h = 0.2 * c.h, c.ddt_fourtakas = fourtakas, c.ddt_gravity = c.gravity;
  return c;
}

template <int D>
double max_norm(const std::vector<Vec<D>>& f, const std::vector<std::uint32_t>& slots) {
  double m = 0;
  for (auto i : slots) m = std::max(m, f[i].norm());
  return m;
}
double max_abs(const std::vector<double>& f, const std::vector<std::uint32_t>& slots) {
  double m = 0;
  for (auto i : slots) m = std::max(m, std::abs(f[i]));
  return m;
}

struct Agreement {
  double a = 0, drho = 0, xsph = 0;  // largest difference / largest reference value
};

template <int D, class K, unsigned Mask>
Agreement compare(const Simulation<D>& sim, const ParticleSet<D>& state, bool fourtakas, bool over_walls, int threads) {
  ParticleSet<D> fast = state, slow = state;
  PairContext<D> cf = context_for(sim, fast, K::support(), fourtakas, over_walls);
  PairContext<D> cs = context_for(sim, slow, K::support(), fourtakas, over_walls);
  omp_set_num_threads(threads);
  pair_forces<D, K, Mask>(cf);
  testing::reference_pair_forces<D, K, Mask>(cs);
  const auto& fluid = sim.fluid_slots();
  Agreement g;
  auto worst = [&](auto diff, double scale) { return scale > 0 ? diff / scale : diff; };
  double da = 0, dr = 0, dx = 0;
  for (auto i : fluid) {
    da = std::max(da, (fast.a[i] - slow.a[i]).norm());
    dr = std::max(dr, std::abs(fast.drho[i] - slow.drho[i]));
    dx = std::max(dx, (fast.xsph[i] - slow.xsph[i]).norm());
  }
  g.a = worst(da, max_norm<D>(slow.a, fluid));
  g.drho = worst(dr, max_abs(slow.drho, fluid));
  g.xsph = worst(dx, max_norm<D>(slow.xsph, fluid));
  // A second call on the same state gives the same bits: the loop leaves its partial sums
  // cleared for the next step.
  ParticleSet<D> again = state;
  cf.particles = &again;
  pair_forces<D, K, Mask>(cf);
  for (auto i : fluid) {
    EXPECT_EQ(again.a[i], fast.a[i]) << "slot " << i;
    EXPECT_EQ(again.drho[i], fast.drho[i]) << "slot " << i;
  }
  // A grid built without the wall marks makes the loop visit every candidate below i's rank
  // instead of skipping the runs with no wall: the same pairs in the same order, so the
  // same bits.
  CellGrid<D> unmarked = sim.grid();
  unmarked.build(state.x);
  EXPECT_TRUE(unmarked.marked_before().empty());
  ParticleSet<D> plain = state;
  cf.particles = &plain;
  cf.grid = &unmarked;
  pair_forces<D, K, Mask>(cf);
  for (auto i : fluid) {
    EXPECT_EQ(plain.a[i], fast.a[i]) << "slot " << i;
    EXPECT_EQ(plain.drho[i], fast.drho[i]) << "slot " << i;
    EXPECT_EQ(plain.xsph[i], fast.xsph[i]) << "slot " << i;
  }
  omp_set_num_threads(1);
  return g;
}

constexpr unsigned kMasks[] = {
    0u,
    kContinuity,
    kContinuity | kArtificialViscosity | kDensityDiffusion,
    kContinuity | kViscMorris | kMorrisNoSlip | kHarmonicMean | kXsph,
    kContinuity | kViscMorris | kArtificialViscosity | kXsph | kDensityDiffusion,
    kContinuity | kViscStress | kMorrisNoSlip,
    kViscStress | kXsph,
};

template <int D, class K, std::size_t... I>
void compare_all(const Simulation<D>& sim, const ParticleSet<D>& state, const std::string& label,
                 std::index_sequence<I...>) {
  auto one = [&](auto mask_constant) {
    constexpr unsigned mask = decltype(mask_constant)::value;
    static_assert(valid_pair_mask(mask));
    for (int threads : {1, 2})
      for (bool fourtakas : {false, true}) {
        if (fourtakas && !(mask & kDensityDiffusion)) continue;
        const bool over_walls = threads == 2;
        const Agreement g = compare<D, K, mask>(sim, state, fourtakas, over_walls, threads);
        const std::string where = label + " mask " + std::to_string(mask) + " threads " + std::to_string(threads) +
                                  (fourtakas ? " fourtakas" : "");
        EXPECT_LT(g.a, 1e-10) << where;
        EXPECT_LT(g.drho, 1e-10) << where;
        EXPECT_LT(g.xsph, 1e-10) << where;
      }
  };
  (one(std::integral_constant<unsigned, kMasks[I]>{}), ...);
}

template <int D>
void check_case(const std::string& file, int steps, double speed) {
  CaseSpec spec = testing::load_case(file);
  spec.output.snapshot_times.clear();
  spec.initial_settling.reset();  // the stirring below replaces the settled state anyway
  Simulation<D> sim(spec);
  for (int k = 0; k < steps; ++k) ASSERT_FALSE(sim.step().has_value()) << file << " step " << k;
  const ParticleSet<D> state = testing::stirred(sim, speed, 0.01);
  constexpr auto masks = std::make_index_sequence<std::size(kMasks)>{};
  // every kernel whose support fits in the grid the case was built for
  compare_all<D, kernels::WendlandC2<D>>(sim, state, file + " wendland_c2", masks);
  compare_all<D, kernels::CubicSpline<D>>(sim, state, file + " cubic_spline", masks);
  if (kernels::kernel_support(spec.kernel) >= 3.0) {
    compare_all<D, kernels::Quintic<D>>(sim, state, file + " quintic", masks);
    compare_all<D, kernels::Gaussian<D>>(sim, state, file + " gaussian", masks);
  }
}

// Walls (adami, Morris no-slip) with a free surface, moving.
TEST(PairSymmetry, MatchesEveryPairLoopOnTheDamBreak) { check_case<2>("gravity-flow-bingham.json", 60, 0.2); }

// Periodic along x, walls top and bottom: pairs across the periodic seam are taken once.
TEST(PairSymmetry, MatchesEveryPairLoopAcrossPeriodicImages) { check_case<2>("poiseuille.json", 40, 0.01); }

// Periodic in both directions, no walls.
TEST(PairSymmetry, MatchesEveryPairLoopOnTheDoublyPeriodicVortex) { check_case<2>("taylor-green.json", 20, 0.05); }

// 3D: a tank, stirred.
TEST(PairSymmetry, MatchesEveryPairLoopIn3D) { check_case<3>("still-water-tank-3d.json", 20, 0.05); }

// The Adami wall pass skips the grid's runs that hold walls only (issue 15) where the grid
// counts the walls: the same fluid neighbours in the same order, so the same bits as the
// pass over every run.
TEST(PairSymmetry, AdamiWallPassSkipsWallOnlyRunsToTheBit) {
  CaseSpec spec = testing::load_case("gravity-flow-bingham.json");
  spec.output.snapshot_times.clear();
  Simulation<2> sim(spec);
  for (int k = 0; k < 60; ++k) ASSERT_FALSE(sim.step().has_value());
  const ParticleSet<2> state = testing::stirred(sim, 0.2, 0.01);
  std::vector<std::uint32_t> walls;
  for (std::uint32_t i = 0; i < state.size(); ++i)
    if (state.kind[i] == ParticleKind::Wall) walls.push_back(i);
  ASSERT_FALSE(walls.empty());
  ASSERT_FALSE(sim.grid().marked_before().empty());
  CellGrid<2> unmarked = sim.grid();
  unmarked.build(state.x);
  auto pass = [&](const CellGrid<2>& grid) {
    ParticleSet<2> P = state;
    WallFieldContext<2> c;
    c.particles = &P;
    c.grid = &grid;
    c.walls = &walls;
    c.fluid = &sim.fluid_slots();
    c.kernel = spec.kernel;
    c.h = sim.smoothing_length();
    c.gravity = Vec<2>(0, -9.81);
    c.wall_volume = spec.spacing * spec.spacing;
    adami_wall_pressure<2>(c);
    return P;
  };
  const ParticleSet<2> skipped = pass(sim.grid()), full = pass(unmarked);
  int pressed = 0;
  for (auto w : walls) {
    EXPECT_EQ(skipped.p[w], full.p[w]) << "wall slot " << w;
    EXPECT_EQ(skipped.rho_eval[w], full.rho_eval[w]) << "wall slot " << w;
    pressed += full.p[w] > 0;
  }
  EXPECT_GT(pressed, 20);  // the pass had fluid to extrapolate from (34 floor particles here)
}

// The Fourtakas hydrostatic ratio's series (density_diffusion.hpp) is its closed form to
// round-off where it is used, and the closed form beyond.
TEST(PairSymmetry, HydrostaticRatioSeriesIsTheClosedForm) {
  for (double g1 : {0.0, 0.4, 1.0, 6.0, 9.0})
    for (double y = -5e-3; y <= 5e-3; y += 1.7e-5) {
      const double exact = g1 == 0.0 ? std::exp(y) : std::pow(1.0 + g1 * y, 1.0 / g1);
      ASSERT_NEAR(hydrostatic_ratio(y, g1), exact, 1e-15) << "g1 " << g1 << " y " << y;
    }
  // where 1 + g1 y <= 0 the profile has no density: zero, as the closed form clamps
  EXPECT_EQ(hydrostatic_ratio(-0.2, 6.0), 0.0);
}

}  // namespace
}  // namespace liqsph
