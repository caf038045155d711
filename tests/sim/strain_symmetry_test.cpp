// The strain-rate pass (core/physics/pre_pass.cpp: each pair of targets once, per-thread
// partial sums; issue 15), and its form in SIMD lanes over cluster pairs at both widths
// (core/physics/strain_rate_clusters.hpp), against the gather it replaced, kept below: every target sums
// over all of its neighbours. On stirred states of shipped cases (walls with a free
// surface, periodic images, 3D), with walls as targets or not, with and without Morris et
// al. 1997's extrapolated wall velocity and a wall treatment's viscous velocity, with every
// kernel the grid covers and 1 and 2 threads, the two must agree to 1e-10 of the largest
// component: they add the same dyads in another order, where a lost or doubled pair would
// show at 1e-3 or more.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/boundary/morris_no_slip.hpp"
#include "core/kernels/kernels.hpp"
#include "core/physics/pre_pass.hpp"
#include "core/physics/simd_lanes.hpp"
#include "core/sim/simulation.hpp"
#include "tests/sim/stirred_state.hpp"
#include "tests/validation/case_files.hpp"

namespace liqsph {
namespace {

// The pass as it was: grad v_i = (1/rho_i) sum_j m_j (v_j - v_i) (x) grad_i W_ij over
// every neighbour j of every target i, serially (eq. 3.18), then e (eq. 3.16).
template <int D>
void reference_strain_rate(PrePassContext<D>& c) {
  kernels::with_kernel<D>(c.kernel, [&](auto kernel) {
    using K = decltype(kernel);
    using M = Mat<D>;
    ParticleSet<D>& P = *c.particles;
    const double h = c.h, radius2 = std::pow(K::support() * h, 2), inv_h = 1.0 / h;
    const double gn = K::norm(h) * inv_h;
    const Vec<D>* vel = c.viscous_velocity ? c.viscous_velocity : P.v_eval.data();
    for (const std::uint32_t i : *c.strained) {
      M grad = M::Zero();
      c.grid->for_each_neighbour(P.x[i], radius2, P.x, [&](std::uint32_t j, const Vec<D>& xij, double r2) {
        if (j == i) return;
        const double r = std::sqrt(r2);
        const Vec<D> gw = xij * (gn * K::dshape(r * inv_h) / r);
        double beta = 1.0;
        if (c.wall_extrapolation && P.kind[j] == ParticleKind::Wall)
          beta = no_slip_beta<D>(P.wall_normal[j], P.wall_depth[j], xij, c.beta_max);
        grad += (beta * P.m[j] * (vel[j] - vel[i])) * gw.transpose();
      });
      grad /= P.rho_eval[i];
      P.strain_rate[i] = grad + grad.transpose() - (2.0 / 3.0) * grad.trace() * M::Identity();
      if (!P.shear_rate.empty()) P.shear_rate[i] = std::sqrt(0.5 * P.strain_rate[i].squaredNorm());
    }
  });
}

template <int D>
void check_case(const std::string& file, int steps, double speed) {
  CaseSpec spec = testing::load_case(file);
  spec.output.snapshot_times.clear();
  spec.initial_settling.reset();
  Simulation<D> sim(spec);
  for (int k = 0; k < steps; ++k) ASSERT_FALSE(sim.step().has_value()) << file << " step " << k;
  ParticleSet<D> state = testing::stirred(sim, speed, 0.01);
  state.shear_rate.assign(state.size(), 0.0);
  std::vector<std::uint32_t> fluid, all;
  std::vector<Vec<D>> wall_velocity(state.size());
  int walls = 0;
  for (std::uint32_t i = 0; i < state.size(); ++i) {
    all.push_back(i);
    if (state.kind[i] == ParticleKind::Fluid)
      fluid.push_back(i);
    else
      ++walls;
    for (int d = 0; d < D; ++d) wall_velocity[i][d] = state.v_eval[i][d] + 0.1 * speed * testing::wobble(i, 20 + d);
  }
  CellGrid<D> unmarked = sim.grid();
  unmarked.build(state.x);

  for (KernelKind kernel :
       {KernelKind::WendlandC2, KernelKind::CubicSpline, KernelKind::Quintic, KernelKind::Gaussian}) {
    if (kernels::kernel_support(kernel) > kernels::kernel_support(spec.kernel)) continue;  // the grid's reach
    for (bool walls_too : {false, true})
      for (bool extrapolate : {false, true})
        for (bool own_velocity : {false, true})
          for (int threads : {1, 2})
            for (int lanes : {0, simd::kIPerWide, 1}) {  // 0: the scalar pass; else the clusters, I at once
              if (lanes > 0 && kernel == KernelKind::Gaussian) continue;  // no lanes: the scalar pass
              if (lanes == 1 && (simd::kIPerWide == 1 || threads == 2 || own_velocity))
                continue;  // the other width, once
              const std::string where = file + " kernel " + std::to_string(static_cast<int>(kernel)) +
                                        (walls_too ? " walls" : "") + (extrapolate ? " extrapolated" : "") +
                                        (own_velocity ? " wall velocity" : "") + " threads " + std::to_string(threads) +
                                        (lanes ? " clusters of " + std::to_string(lanes) : " scalar");
              auto context = [&](ParticleSet<D>& P, const CellGrid<D>& grid) {
                PrePassContext<D> c;
                c.particles = &P;
                c.grid = &grid;
                c.fluid = &fluid;
                c.strained = walls_too ? &all : &fluid;
                c.walls_strained = walls_too;
                c.kernel = kernel;
                c.h = sim.smoothing_length();
                c.wall_extrapolation = extrapolate;
                c.beta_max = 1.5;
                c.viscous_velocity = own_velocity ? wall_velocity.data() : nullptr;
                c.clusters = lanes > 0;
                c.cluster_i = std::max(lanes, 1);
                return c;
              };
              ParticleSet<D> fast = state, slow = state, plain = state;
              PrePassContext<D> cf = context(fast, sim.grid()), cs = context(slow, sim.grid());
              omp_set_num_threads(threads);
              strain_rate<D>(cf);
              reference_strain_rate<D>(cs);
              double worst = 0, scale = 0;
              for (auto i : *cs.strained) {
                worst = std::max(worst, (fast.strain_rate[i] - slow.strain_rate[i]).cwiseAbs().maxCoeff());
                worst = std::max(worst, std::abs(fast.shear_rate[i] - slow.shear_rate[i]));
                scale = std::max(scale, slow.strain_rate[i].cwiseAbs().maxCoeff());
              }
              ASSERT_GT(scale, 0.1) << where;  // the stirring made gradients of order speed / h
              EXPECT_LT(worst / scale, 1e-10) << where;
              // Again on the same state, and on a grid that does not know the walls (every
              // candidate below i's rank read, none skipped): the same pairs in the same
              // order, so the same bits; the partial sums were left cleared.
              ParticleSet<D> again = state;
              cf.particles = &again;
              strain_rate<D>(cf);
              PrePassContext<D> cp = context(plain, unmarked);
              strain_rate<D>(cp);
              for (auto i : *cs.strained) {
                ASSERT_EQ(again.strain_rate[i], fast.strain_rate[i]) << where << " slot " << i;
                ASSERT_EQ(plain.strain_rate[i], fast.strain_rate[i]) << where << " slot " << i;
              }
              omp_set_num_threads(1);
            }
  }
  if (file != "taylor-green.json") {
    EXPECT_GT(walls, 0) << file;
  }
}

// Walls with a free surface, moving.
TEST(StrainSymmetry, MatchesTheGatherOnAGravityFlow) { check_case<2>("gravity-flow-bingham.json", 60, 0.2); }

// Periodic along x, walls top and bottom: pairs across the periodic seam are taken once.
TEST(StrainSymmetry, MatchesTheGatherAcrossPeriodicImages) { check_case<2>("poiseuille.json", 40, 0.01); }

// Periodic in both directions, no walls.
TEST(StrainSymmetry, MatchesTheGatherOnTheDoublyPeriodicVortex) { check_case<2>("taylor-green.json", 20, 0.05); }

// 3D: a tank, stirred.
TEST(StrainSymmetry, MatchesTheGatherIn3D) { check_case<3>("still-water-tank-3d.json", 20, 0.05); }

}  // namespace
}  // namespace liqsph
