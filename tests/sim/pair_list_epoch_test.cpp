// The cluster loops' pair lists kept across steps (core/physics/cluster_pairs.hpp,
// PairListEpoch; numerics.pair_list_skin). Lists formed with a reach of the support plus a
// skin must still hold every pair within the support after each particle has moved up to
// half the skin: the pair loop and the strain-rate pass on the kept lists must then agree
// with the loops that search the moved positions afresh to 1e-10, as the cluster loops do
// on lists of their own step (cluster_pair_test.cpp, strain_symmetry_test.cpp). A run
// resumed inside an epoch forms the lists again from the epoch's first positions: the same
// lists, so the same bits. Without the skin, moves lose pairs, which these tests see.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "core/kernels/kernels.hpp"
#include "core/physics/pair_forces_clusters.hpp"
#include "core/physics/pre_pass.hpp"
#include "core/sim/checkpoint.hpp"
#include "core/sim/simulation.hpp"
#include "tests/sim/pair_reference.hpp"
#include "tests/sim/scratch_dir.hpp"
#include "tests/sim/stirred_state.hpp"
#include "tests/validation/case_files.hpp"

namespace liqsph {
namespace {

using testing::bare_case;

template <int D>
const std::uint8_t* marks_of(const ParticleSet<D>& P) {
  return reinterpret_cast<const std::uint8_t*>(P.kind.data());
}

// Every fluid particle moved by `fraction` of the skin, each in a direction of its own,
// without the periodic wrap (a wrap starts a new epoch in a run).
template <int D>
ParticleSet<D> moved_by(const ParticleSet<D>& state, double distance) {
  ParticleSet<D> P = state;
  for (std::uint32_t i = 0; i < P.size(); ++i) {
    if (P.kind[i] != ParticleKind::Fluid) continue;
    Vec<D> dir;
    for (int d = 0; d < D; ++d) dir[d] = testing::wobble(i, 30 + 7 * d) + 0.3;
    P.x[i] += distance * dir.normalized();
  }
  return P;
}

template <int D>
PairContext<D> pair_context(const Simulation<D>& sim, ParticleSet<D>& P, const CellGrid<D>& grid, double support) {
  PairContext<D> c;
  c.particles = &P;
  c.grid = &grid;
  c.fluid = &sim.fluid_slots();
  c.h = sim.smoothing_length();
  c.support = support;
  c.gravity[D - 1] = -9.81;
  c.av_alpha = 0.05, c.av_beta = 0.5, c.av_phi2 = std::pow(0.1 * c.h, 2);
  c.ddt_2delta_h = 0.2 * c.h, c.ddt_gravity = c.gravity;
  c.xsph_epsilon = 0.3;
  c.beta_max = 1.5, c.eta2 = std::pow(0.1 * c.h, 2);
  return c;
}

// The largest difference of a and drho between two states, over the largest reference value.
template <int D>
double pair_difference(const Simulation<D>& sim, const ParticleSet<D>& P, const ParticleSet<D>& ref) {
  double da = 0, dr = 0, sa = 0, sr = 0;
  for (auto i : sim.fluid_slots()) {
    da = std::max(da, (P.a[i] - ref.a[i]).norm()), sa = std::max(sa, ref.a[i].norm());
    dr = std::max(dr, std::abs(P.drho[i] - ref.drho[i])), sr = std::max(sr, std::abs(ref.drho[i]));
  }
  return std::max(da / sa, dr / sr);
}

constexpr unsigned kMask = kContinuity | kArtificialViscosity | kDensityDiffusion | kViscMorris | kXsph;

template <int D>
void check_pair_loop(const std::string& file, int steps, double speed, int threads) {
  using K = kernels::WendlandC2<D>;
  Simulation<D> sim(bare_case(file));
  for (int k = 0; k < steps; ++k) ASSERT_FALSE(sim.step().has_value()) << file << " step " << k;
  const ParticleSet<D> state = testing::stirred(sim, speed, 0.01);
  ASSERT_TRUE(ClusterPairs<D>::fits(sim.grid(), CellGrid<D>::kSub + 1)) << file;
  const double support = K::support() * sim.smoothing_length(), skin = 0.1 * support;
  const ParticleSet<D> moved = moved_by(state, 0.49 * skin);
  CellGrid<D> moved_grid = sim.grid();  // the search a step would make on the moved state
  moved_grid.build(moved.x, marks_of(moved));
  omp_set_num_threads(threads);

  std::vector<Vec<D>> first = state.x;
  PairListEpoch<D> epoch;
  epoch.x = &first, epoch.epoch = 1, epoch.skin = skin;
  // formed on the epoch's first step, then kept for the moved state
  ParticleSet<D> kept = state;
  PairContext<D> ck = pair_context(sim, kept, sim.grid(), K::support());
  ck.list_epoch = epoch;
  cluster_pair_forces<D, K, kMask>(ck);
  kept = moved;
  ck.grid = &moved_grid;
  cluster_pair_forces<D, K, kMask>(ck);
  EXPECT_EQ(ck.clusters_scratch.pairs.formed, 1) << file << ": the lists were kept";

  ParticleSet<D> ref = moved;
  PairContext<D> cr = pair_context(sim, ref, moved_grid, K::support());
  testing::reference_pair_forces<D, K, kMask>(cr);
  EXPECT_LT(pair_difference(sim, kept, ref), 1e-10) << file << " threads " << threads;

  // resumed inside the epoch: formed again from its first positions, the same bits
  ParticleSet<D> resumed = moved;
  PairContext<D> cs = pair_context(sim, resumed, moved_grid, K::support());
  cs.list_epoch = epoch;
  cluster_pair_forces<D, K, kMask>(cs);
  EXPECT_EQ(cs.clusters_scratch.pairs.formed, 1);
  for (auto i : sim.fluid_slots()) {
    ASSERT_EQ(resumed.a[i], kept.a[i]) << file << " slot " << i;
    ASSERT_EQ(resumed.drho[i], kept.drho[i]) << file << " slot " << i;
    ASSERT_EQ(resumed.xsph[i], kept.xsph[i]) << file << " slot " << i;
  }

  // The same lists kept without the skin lose the pairs that moves bring into reach. The
  // boxes' gap is a lower bound of their particles' distances, so that on a near lattice
  // (the vortex's) moves of half the skin may lose none; a quarter of the support does.
  const ParticleSet<D> far = moved_by(state, 0.25 * support);
  CellGrid<D> far_grid = sim.grid();
  far_grid.build(far.x, marks_of(far));
  ParticleSet<D> far_ref = far;
  PairContext<D> cf = pair_context(sim, far_ref, far_grid, K::support());
  testing::reference_pair_forces<D, K, kMask>(cf);
  ParticleSet<D> bare = state;
  PairContext<D> cb = pair_context(sim, bare, sim.grid(), K::support());
  cb.list_epoch = epoch;
  cb.list_epoch.skin = 0.0;
  cluster_pair_forces<D, K, kMask>(cb);
  bare = far;
  cluster_pair_forces<D, K, kMask>(cb);
  EXPECT_GT(pair_difference(sim, bare, far_ref), 1e-6) << file << ": a lost pair shows";
  omp_set_num_threads(1);
}

TEST(PairListEpoch, KeptListsHoldEveryPairWithWalls) {
  check_pair_loop<2>("gravity-flow-bingham.json", 60, 0.2, 1);
  check_pair_loop<2>("gravity-flow-bingham.json", 60, 0.2, 2);
}

TEST(PairListEpoch, KeptListsHoldEveryPairAcrossPeriodicImages) {
  check_pair_loop<2>("taylor-green.json", 20, 0.05, 2);
}

TEST(PairListEpoch, KeptListsHoldEveryPairIn3D) { check_pair_loop<3>("still-water-tank-3d.json", 20, 0.05, 2); }

// The strain-rate pass, with the walls as targets (a cluster of walls owns its pairs) and
// without: on the kept lists against the scalar pass on the moved state.
TEST(PairListEpoch, KeptListsHoldEveryPairOfTheStrainRatePass) {
  const std::string file = "gravity-flow-bingham.json";
  Simulation<2> sim(bare_case(file));
  for (int k = 0; k < 60; ++k) ASSERT_FALSE(sim.step().has_value()) << k;
  ParticleSet<2> state = testing::stirred(sim, 0.2, 0.01);
  state.shear_rate.assign(state.size(), 0.0);
  const double support = kernels::kernel_support(sim.spec().kernel) * sim.smoothing_length(), skin = 0.1 * support;
  const ParticleSet<2> moved = moved_by(state, 0.49 * skin);
  CellGrid<2> moved_grid = sim.grid();
  moved_grid.build(moved.x, marks_of(moved));
  std::vector<std::uint32_t> fluid, all;
  for (std::uint32_t i = 0; i < state.size(); ++i) {
    all.push_back(i);
    if (state.kind[i] == ParticleKind::Fluid) fluid.push_back(i);
  }
  std::vector<Vec<2>> first = state.x;
  for (bool walls_too : {false, true})
    for (int threads : {1, 2}) {
      omp_set_num_threads(threads);
      auto context = [&](ParticleSet<2>& P, const CellGrid<2>& grid, bool clusters) {
        PrePassContext<2> c;
        c.particles = &P, c.grid = &grid, c.fluid = &fluid;
        c.strained = walls_too ? &all : &fluid;
        c.walls_strained = walls_too;
        c.kernel = sim.spec().kernel;
        c.h = sim.smoothing_length();
        c.clusters = clusters;
        c.list_epoch.x = &first, c.list_epoch.epoch = 7, c.list_epoch.skin = skin;
        return c;
      };
      ParticleSet<2> kept = state, ref = moved;
      PrePassContext<2> ck = context(kept, sim.grid(), true);
      strain_rate<2>(ck);
      kept = moved;
      ck.grid = &moved_grid;
      strain_rate<2>(ck);
      EXPECT_EQ(ck.strain_clusters.pairs.formed, 1);
      PrePassContext<2> cr = context(ref, moved_grid, false);
      strain_rate<2>(cr);
      double worst = 0, scale = 0;
      for (auto i : *cr.strained) {
        worst = std::max(worst, (kept.strain_rate[i] - ref.strain_rate[i]).cwiseAbs().maxCoeff());
        scale = std::max(scale, ref.strain_rate[i].cwiseAbs().maxCoeff());
      }
      ASSERT_GT(scale, 0.1);
      EXPECT_LT(worst / scale, 1e-10) << (walls_too ? "walls " : "") << threads;
    }
  omp_set_num_threads(1);
}

// Through a whole Simulation: the shipped dam break (quintic, Lennard-Jones walls) keeps
// its lists for most steps with the default skin, forms them every step with
// numerics.pair_list_skin 0, and the two runs agree to round-off.
TEST(PairListEpoch, TheDefaultSkinKeepsTheListsAndAgreesWithNone) {
  CaseSpec spec = bare_case("dam-break.json");
  spec.threads = 1;
  Simulation<2> kept(spec);
  spec.pair_list_skin = 0.0;
  Simulation<2> every(spec);
  const long formed0 = kept.pair_lists_formed(), every0 = every.pair_lists_formed();
  constexpr int steps = 48;
  for (int k = 0; k < steps; ++k) {
    ASSERT_FALSE(kept.step().has_value()) << k;
    ASSERT_FALSE(every.step().has_value()) << k;
  }
  EXPECT_EQ(every.pair_lists_formed() - every0, steps);
  std::printf("lists formed on %ld of %d steps\n", kept.pair_lists_formed() - formed0, steps);
  // the column starts from rest, and the memory reorder waits for an epoch's end
  EXPECT_LE(kept.pair_lists_formed() - formed0, 6);
  const auto& a = kept.particles();
  const auto& b = every.particles();
  double dx = 0, dv = 0, vmax = 0;
  for (auto i : kept.fluid_slots()) {
    const auto j = every.slot_of(a.id[i]);
    dx = std::max(dx, (a.x[i] - b.x[j]).norm());
    dv = std::max(dv, (a.v[i] - b.v[j]).norm());
    vmax = std::max(vmax, b.v[j].norm());
  }
  EXPECT_GT(vmax, 0.05);  // the column is falling
  EXPECT_LT(dx, 1e-12);
  EXPECT_LT(dv, 1e-9 * vmax);
}

// The memory reorder by cell permutes the slots the lists name, so it comes only on a step
// whose epoch ends anyway, at least 16 steps after the last: it forms no list of its own.
// Without a skin the lists are formed every step and the reorder comes every 16th.
TEST(PairListEpoch, TheMemoryReorderComesOnlyWhereTheListsAreFormedAnyway) {
  CaseSpec spec = bare_case("dam-break.json");
  spec.threads = 1;
  Simulation<2> sim(spec);
  long reorders = 0, last = sim.last_reorder_step(), epochs = 0;
  constexpr int steps = 1500;
  for (int k = 0; k < steps; ++k) {
    const long formed = sim.pair_lists_formed();
    ASSERT_FALSE(sim.step().has_value()) << k;
    epochs += sim.pair_lists_formed() - formed;
    ASSERT_LE(sim.pair_lists_formed() - formed, 1) << k;
    if (sim.last_reorder_step() == last) continue;
    ++reorders;
    EXPECT_EQ(sim.last_reorder_step(), sim.steps());
    EXPECT_GE(sim.last_reorder_step() - last, 16) << "step " << sim.steps();
    EXPECT_EQ(sim.pair_lists_formed(), formed + 1) << "step " << sim.steps() << ": the reorder's step formed no list";
    last = sim.last_reorder_step();
  }
  std::printf("%ld reorders and %ld epochs in %d steps\n", reorders, epochs, steps);
  // the collapsing column keeps its memory order by cell; its epochs last about 4 steps,
  // and most of them end without a reorder
  EXPECT_GE(reorders, 5);
  EXPECT_LT(reorders, epochs);

  spec.pair_list_skin = 0.0;
  Simulation<2> every(spec);
  for (int k = 0; k < 48; ++k) {
    ASSERT_FALSE(every.step().has_value()) << k;
    EXPECT_EQ(every.last_reorder_step(), every.steps() - every.steps() % 16) << k;
  }
}

// A run resumed inside an epoch: a pair loop before its first step (the force probe's pass
// with and without a wall body) runs on the epoch's lists, formed again from x_list, as the
// uninterrupted run's are, and not on the lists of the state the constructor built.
TEST(PairListEpoch, AResumedRunsPairLoopBeforeItsFirstStepTakesTheEpochsLists) {
  CaseSpec spec = bare_case("dam-break.json");
  spec.threads = 1;
  spec.walls.sph_interaction = true;
  const testing::ScratchDir dir("epoch");
  Simulation<2> original(spec);
  // far enough for the column to have moved since the built state, inside an epoch
  const long formed_before = original.pair_lists_formed();
  for (int k = 0; k < 500; ++k) ASSERT_FALSE(original.step().has_value()) << k;
  ASSERT_LT(original.pair_lists_formed() - formed_before, 500);
  {
    CheckpointWriter w(dir / "s.ckpt", spec);
    original.save_state(w);
    w.commit();
  }
  Simulation<2> restored(spec);
  CheckpointReader r(dir / "s.ckpt");
  r.require_case(spec);
  restored.load_state(r);
  const Vec<2> a = original.wall_body_force(1), b = restored.wall_body_force(1);
  EXPECT_GT(a.norm(), 0.0);
  EXPECT_EQ(a, b);
}

}  // namespace
}  // namespace liqsph
