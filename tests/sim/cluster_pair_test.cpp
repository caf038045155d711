// The pair loop in SIMD lanes over cluster pairs (core/physics/pair_forces_clusters.hpp)
// against the loop over every (i, j) (pair_reference.hpp), on the stirred states of
// pair_symmetry_test.cpp: shipped cases with walls, periodic images in one and in two
// directions, and 3D. Term combinations the cluster loop takes (the Morris viscosity with
// its harmonic and no-slip variants and a wall treatment's velocities, XSPH with and
// without the walls), with each kernel it takes, 1 and 2 threads and both delta-SPH forms,
// must agree to 1e-10 of each field's largest value; a pair lost or taken twice shows at
// 1e-3 or more.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>

#include "core/kernels/kernels.hpp"
#include "core/physics/pair_forces_clusters.hpp"
#include "core/sim/simulation.hpp"
#include "tests/sim/pair_reference.hpp"
#include "tests/sim/stirred_state.hpp"
#include "tests/validation/case_files.hpp"

namespace liqsph {
namespace {

template <int D>
PairContext<D> context_for(const Simulation<D>& sim, ParticleSet<D>& P, double support, bool fourtakas,
                           bool over_walls = false, const std::vector<Vec<D>>* viscous_velocity = nullptr) {
  PairContext<D> c;
  c.particles = &P;
  c.grid = &sim.grid();
  c.fluid = &sim.fluid_slots();
  c.h = sim.smoothing_length();
  c.support = support;
  c.gravity = Vec<D>::Zero();
  c.gravity[D - 1] = -9.81;
  c.av_alpha = 0.05, c.av_beta = 0.5, c.av_phi2 = std::pow(0.1 * c.h, 2);
  c.ddt_2delta_h = 0.2 * c.h, c.ddt_fourtakas = fourtakas, c.ddt_gravity = c.gravity;
  c.xsph_epsilon = 0.3, c.xsph_over_walls = over_walls;
  c.beta_max = 1.5, c.eta2 = std::pow(0.1 * c.h, 2);
  c.viscous_velocity = viscous_velocity ? viscous_velocity->data() : nullptr;
  return c;
}

struct Agreement {
  double a = 0, drho = 0, xsph = 0;  // largest difference / largest reference value
  bool took_clusters = false;
};

template <int D, class K, unsigned Mask, int I>
Agreement compare(const Simulation<D>& sim, const ParticleSet<D>& state, bool fourtakas, int threads,
                  bool over_walls = false) {
  ParticleSet<D> fast = state, slow = state;
  // a wall treatment's velocities at the wall particles (the viscous terms see them), the
  // fluid's own elsewhere
  std::vector<Vec<D>> visc = state.v_eval;
  for (std::size_t i = 0; i < visc.size(); ++i)
    if (state.kind[i] != ParticleKind::Fluid) visc[i] = -0.5 * state.v_eval[i] + Vec<D>::Constant(0.01 * (i % 7));
  PairContext<D> cf = context_for(sim, fast, K::support(), fourtakas, over_walls, &visc);
  PairContext<D> cs = context_for(sim, slow, K::support(), fourtakas, over_walls, &visc);
  const auto& fluid = sim.fluid_slots();
  std::vector<std::uint8_t> near_fast(state.size(), 0), near_slow(state.size(), 0);
  cf.near_wall = near_fast.data();
  omp_set_num_threads(threads);
  cluster_pair_forces<D, K, Mask, I>(cf);
  testing::reference_pair_forces<D, K, Mask>(cs);
  // the scalar loop, for the wall flags the crossing monitor reads
  ParticleSet<D> scalar = state;
  PairContext<D> cscalar = context_for(sim, scalar, K::support(), fourtakas, over_walls, &visc);
  cscalar.near_wall = near_slow.data();
  pair_forces<D, K, Mask>(cscalar);
  Agreement g;
  g.took_clusters = cf.p_over_rho2.empty() && cf.clusters_scratch.pairs.clusters() > 0;
  double da = 0, dr = 0, dx = 0, sa = 0, sr = 0, sx = 0;
  for (auto i : fluid) {
    da = std::max(da, (fast.a[i] - slow.a[i]).norm());
    dr = std::max(dr, std::abs(fast.drho[i] - slow.drho[i]));
    dx = std::max(dx, (fast.xsph[i] - slow.xsph[i]).norm());
    sa = std::max(sa, slow.a[i].norm());
    sr = std::max(sr, std::abs(slow.drho[i]));
    sx = std::max(sx, slow.xsph[i].norm());
    // a superset of the fluid particles with a wall in reach
    EXPECT_TRUE(near_fast[i] || !near_slow[i]) << "slot " << i << " has a wall in reach";
  }
  g.a = sa > 0 ? da / sa : da;
  g.drho = sr > 0 ? dr / sr : dr;
  g.xsph = sx > 0 ? dx / sx : dx;
  // A second call on the same state gives the same bits: the partial sums are left cleared.
  ParticleSet<D> again = state;
  cf.particles = &again;
  cluster_pair_forces<D, K, Mask, I>(cf);
  // A grid built without the wall marks: the clusters and lists follow the positions
  // alone (ClusterPairs::form), so the same bits.
  CellGrid<D> unmarked = sim.grid();
  unmarked.build(state.x);
  ParticleSet<D> plain = state;
  cf.grid = &unmarked;
  cf.particles = &plain;
  cluster_pair_forces<D, K, Mask, I>(cf);
  for (auto i : fluid)
    for (const ParticleSet<D>* other : {&again, &plain}) {
      EXPECT_EQ(other->a[i], fast.a[i]) << "slot " << i;
      EXPECT_EQ(other->drho[i], fast.drho[i]) << "slot " << i;
      EXPECT_EQ(other->xsph[i], fast.xsph[i]) << "slot " << i;
    }
  omp_set_num_threads(1);
  return g;
}

constexpr unsigned kMasks[] = {
    0u,
    kContinuity,
    kArtificialViscosity,
    kContinuity | kArtificialViscosity,
    kContinuity | kDensityDiffusion,
    kContinuity | kArtificialViscosity | kDensityDiffusion,
    kViscMorris,
    kXsph,
    kContinuity | kViscMorris | kMorrisNoSlip | kHarmonicMean | kXsph,
    kContinuity | kViscMorris | kArtificialViscosity | kXsph | kDensityDiffusion,
    kContinuity | kViscMorris | kHarmonicMean | kArtificialViscosity,
    kViscMorris | kMorrisNoSlip | kXsph,
};

// I: the particles i the loop takes at once (simd_lanes.hpp), 1 or 2 on every build
template <int D, class K, int I, std::size_t... Ms>
void compare_all(const Simulation<D>& sim, const ParticleSet<D>& state, const std::string& label, bool expect_clusters,
                 std::index_sequence<Ms...>) {
  auto one = [&](auto mask_constant) {
    constexpr unsigned mask = decltype(mask_constant)::value;
    static_assert(cluster_loop_covers<K>(mask));
    for (int threads : {1, 2})
      for (bool fourtakas : {false, true}) {
        if (fourtakas && !(mask & kDensityDiffusion)) continue;
        const bool over_walls = threads == 2;
        const Agreement g = compare<D, K, mask, I>(sim, state, fourtakas, threads, over_walls);
        const std::string where = label + " I " + std::to_string(I) + " mask " + std::to_string(mask) + " threads " +
                                  std::to_string(threads) + (fourtakas ? " fourtakas" : "");
        EXPECT_LT(g.a, 1e-10) << where;
        EXPECT_LT(g.drho, 1e-10) << where;
        EXPECT_LT(g.xsph, 1e-10) << where;
        EXPECT_EQ(g.took_clusters, expect_clusters) << where;
      }
  };
  (one(std::integral_constant<unsigned, kMasks[Ms]>{}), ...);
}

using testing::bare_case;

template <int D>
ParticleSet<D> stepped_and_stirred(Simulation<D>& sim, const std::string& file, int steps, double speed) {
  for (int k = 0; k < steps; ++k) EXPECT_FALSE(sim.step().has_value()) << file << " step " << k;
  return testing::stirred(sim, speed, 0.01);
}

template <int D>
void check_case(const std::string& file, int steps, double speed, bool expect_clusters = true) {
  const CaseSpec spec = bare_case(file);
  Simulation<D> sim(spec);
  const ParticleSet<D> state = stepped_and_stirred(sim, file, steps, speed);
  constexpr auto masks = std::make_index_sequence<std::size(kMasks)>{};
  // the build's width with each kernel, and the other width (one particle i at a time, or
  // two in 8 lanes) with one, so that both are tried whatever the machine has
  constexpr int other = simd::kIPerWide == 1 ? 2 : 1;
  compare_all<D, kernels::WendlandC2<D>, simd::kIPerWide>(sim, state, file + " wendland_c2", expect_clusters, masks);
  compare_all<D, kernels::WendlandC2<D>, other>(sim, state, file + " wendland_c2", expect_clusters, masks);
  compare_all<D, kernels::CubicSpline<D>, simd::kIPerWide>(sim, state, file + " cubic_spline", expect_clusters, masks);
  if (kernels::kernel_support(spec.kernel) >= 3.0)
    compare_all<D, kernels::Quintic<D>, simd::kIPerWide>(sim, state, file + " quintic", expect_clusters, masks);
}

TEST(ClusterPairs, MatchesEveryPairLoopWithWalls) { check_case<2>("gravity-flow-bingham.json", 60, 0.2); }

TEST(ClusterPairs, MatchesEveryPairLoopAcrossPeriodicImages) { check_case<2>("poiseuille.json", 40, 0.01); }

TEST(ClusterPairs, MatchesEveryPairLoopOnTheDoublyPeriodicVortex) { check_case<2>("taylor-green.json", 20, 0.05); }

TEST(ClusterPairs, MatchesEveryPairLoopIn3D) { check_case<3>("still-water-tank-3d.json", 20, 0.05); }

// Sound speeds a tenth of the case's put the Fourtakas argument y = s g.x_ij past the
// series' range on most pairs: those lanes take the closed form, and still agree.
TEST(ClusterPairs, FourtakasPastTheSeriesTakesTheClosedForm) {
  Simulation<2> sim(bare_case("gravity-flow-bingham.json"));
  ParticleSet<2> state = stepped_and_stirred(sim, "gravity-flow-bingham.json", 30, 0.2);
  for (auto& c0 : state.c0) c0 *= 0.1;
  using K = kernels::WendlandC2<2>;
  const double h = sim.smoothing_length(),
               slope = 1.0 / (state.c0[sim.fluid_slots().front()] * state.c0[sim.fluid_slots().front()]);
  ASSERT_GT(slope * 9.81 * h, HydrostaticSeries(state.gamma[sim.fluid_slots().front()] - 1.0).limit());
  constexpr unsigned mask = kContinuity | kDensityDiffusion;
  for (int threads : {1, 2})
    for (const Agreement& g :
         {compare<2, K, mask, 1>(sim, state, true, threads), compare<2, K, mask, 2>(sim, state, true, threads)}) {
      EXPECT_LT(g.a, 1e-10) << threads;
      EXPECT_LT(g.drho, 1e-10) << threads;
      EXPECT_TRUE(g.took_clusters);
    }
}

// The reduction reads a thread's partial sums only over the clusters its lists reach
// (ClusterPairs::ThreadList::reaches). On 2 threads each thread's band must leave out part of
// the clusters, so that the skip is taken, and still cover every cluster its pair loop wrote:
// every partial is zero after the call (one left out would also show in the rates, above).
TEST(ClusterPairs, EachThreadsSumsAreReadOverItsBandAndLeftZero) {
  Simulation<2> sim(bare_case("gravity-flow-bingham.json"));
  const ParticleSet<2> state = stepped_and_stirred(sim, "gravity-flow-bingham.json", 30, 0.2);
  using K = kernels::WendlandC2<2>;
  constexpr unsigned mask = kContinuity | kArtificialViscosity | kDensityDiffusion | kXsph;
  ParticleSet<2> fast = state;
  PairContext<2> c = context_for(sim, fast, K::support(), false);
  omp_set_num_threads(2);
  cluster_pair_forces<2, K, mask>(c);
  omp_set_num_threads(1);
  const ClusterPairs<2>& cp = c.clusters_scratch.pairs;
  ASSERT_EQ(cp.formed_threads, 2);
  const std::uint32_t clusters = static_cast<std::uint32_t>(cp.clusters());
  for (int t = 0; t < 2; ++t) {
    const auto& band = cp.lists[t];
    std::printf("  thread %d reaches clusters %u to %u of %u\n", t, band.reach_lo, band.reach_hi, clusters);
    EXPECT_LE(band.reach_lo, band.reach_hi);
    EXPECT_LT(band.reach_hi - band.reach_lo + 1, clusters) << "thread " << t << " reaches every cluster";
    for (const auto& e : band.entries) EXPECT_TRUE(band.reaches(e.cluster)) << "thread " << t;
  }
  for (const auto& p : c.clusters_scratch.partial)
    EXPECT_EQ(std::count_if(p.begin(), p.end(), [](double v) { return v != 0.0; }), 0);
}

// The loop declines what it does not cover, and the scalar loop runs instead: a Fourtakas
// diffusion across two values of gamma, and a case that asks for the scalar loop.
TEST(ClusterPairs, DeclinesWhatItDoesNotCover) {
  Simulation<2> sim(bare_case("gravity-flow-bingham.json"));
  ParticleSet<2> state = stepped_and_stirred(sim, "gravity-flow-bingham.json", 10, 0.2);
  state.gamma[sim.fluid_slots().back()] = 5.0;
  using K = kernels::WendlandC2<2>;
  constexpr unsigned mask = kContinuity | kDensityDiffusion;
  const Agreement g = compare<2, K, mask, simd::kIPerWide>(sim, state, true, 1);
  EXPECT_FALSE(g.took_clusters);
  EXPECT_LT(g.drho, 1e-10);

  ParticleSet<2> fast = state, slow = state;
  PairContext<2> cf = context_for(sim, fast, K::support(), false), cs = context_for(sim, slow, K::support(), false);
  cf.clusters = false;
  cluster_pair_forces<2, K, mask>(cf);
  pair_forces<2, K, mask>(cs);
  EXPECT_EQ(cf.clusters_scratch.pairs.clusters(), 0u);
  for (auto i : sim.fluid_slots()) EXPECT_EQ(fast.drho[i], slow.drho[i]) << i;
}

// numerics.pair_loop through a whole Simulation: the shipped dam break (quintic kernel,
// artificial viscosity, Lennard-Jones walls) runs on the cluster loop by default and on the
// scalar loop when the case asks, and 40 steps of each agree to round-off.
TEST(ClusterPairs, ThePairLoopOptionPicksTheLoopAndBothAgree) {
  CaseSpec spec = bare_case("dam-break.json");
  Simulation<2> clusters(spec);
  spec.cluster_pair_loop = false;
  Simulation<2> scalar(spec);
  EXPECT_TRUE(clusters.uses_cluster_pair_loop());
  EXPECT_FALSE(scalar.uses_cluster_pair_loop());
  for (int k = 0; k < 40; ++k) {
    ASSERT_FALSE(clusters.step().has_value()) << k;
    ASSERT_FALSE(scalar.step().has_value()) << k;
  }
  const auto& a = clusters.particles();
  const auto& b = scalar.particles();
  std::vector<std::uint32_t> slot_in_b(b.size());  // by particle id: the two may sort apart
  for (std::uint32_t j = 0; j < b.size(); ++j) slot_in_b[static_cast<std::size_t>(b.id[j])] = j;
  double dx = 0, dv = 0, vmax = 0;
  for (auto i : clusters.fluid_slots()) {
    const auto j = slot_in_b[static_cast<std::size_t>(a.id[i])];
    dx = std::max(dx, (a.x[i] - b.x[j]).norm());
    dv = std::max(dv, (a.v[i] - b.v[j]).norm());
    vmax = std::max(vmax, b.v[j].norm());
  }
  EXPECT_GT(vmax, 0.05);  // the column is falling
  EXPECT_LT(dx, 1e-12 * spec.spacing * 1e3);
  EXPECT_LT(dv, 1e-9 * vmax);
}

// The clusters are cut square from strips (ClusterPairs::form): on the lattice of the dam
// break's column at rest, a cluster of W = 4 is a 2 x 2 block of neighbours, and one of 2 a
// pair; each spans one spacing along each axis. A cluster of W particles along a row (the
// layout before, 3 spacings for W = 4) lists more cluster pairs within a support.
TEST(ClusterPairs, ClustersAreSquareBlocksOfTheLattice) {
  CaseSpec spec = bare_case("dam-break.json");
  Simulation<2> sim(spec);
  ParticleSet<2> P = sim.particles();
  using K = kernels::WendlandC2<2>;
  PairContext<2> c = context_for(sim, P, K::support(), false);
  cluster_pair_forces<2, K, kContinuity>(c);
  const ClusterPairs<2>& cp = c.clusters_scratch.pairs;
  ASSERT_GT(cp.clusters(), 0u);
  const double dp = spec.spacing;
  constexpr int W = ClusterPairs<2>::W;
  // the side of a square of W mean particle volumes m / rho0 (the masses hold the column's
  // hydrostatic compression, a few parts in 10^3)
  EXPECT_NEAR(cp.width, std::sqrt(double(W)) * dp, 0.01 * dp);
  std::size_t full = 0, square = 0;
  double widest = 0;
  for (std::size_t k = 0; k < cp.clusters(); ++k) {
    if (cp.count[k] != W || cp.has_wall[k]) continue;
    ++full;
    const Vec<2> extent = cp.hi[k] - cp.lo[k];
    widest = std::max(widest, extent.maxCoeff());
    if (extent.maxCoeff() < 1.01 * dp) ++square;
  }
  ASSERT_GT(full, 100u);
  // every fluid cluster no wider than its strip; nearly all one spacing on a side (a strip
  // whose border falls on a row to round-off may hold one row more)
  EXPECT_LT(widest, cp.width + 1e-9 * dp);
  EXPECT_GT(static_cast<double>(square), 0.95 * static_cast<double>(full)) << square << " of " << full;
  // the fluid particles fill their clusters: few slots of padding
  std::size_t fluid_slots = 0, fluid_particles = 0;
  for (std::size_t k = 0; k < cp.clusters(); ++k)
    if (cp.has_fluid[k] && !cp.has_wall[k]) fluid_slots += W, fluid_particles += cp.count[k];
  EXPECT_LT(static_cast<double>(fluid_slots), 1.1 * static_cast<double>(fluid_particles));
}

}  // namespace
}  // namespace liqsph
