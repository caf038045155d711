#pragma once
// Per-particle quantities that the pair loop reads from both particles of a pair, and so
// must be complete before it starts: the summation density (eq. 3.7) and the velocity
// gradient, from which the deviatoric strain-rate tensor e^{ab} (eq. 3.16) follows.
// Each is computed only when a module asks for it.
#include <cstdint>
#include <vector>

#include "core/case_spec.hpp"
#include "core/neighbours/cell_grid.hpp"
#include "core/particles/particle_set.hpp"
#include "core/physics/simd_lanes.hpp"
#include "core/physics/strain_cluster_scratch.hpp"

namespace liqsph {

template <int D>
struct PrePassContext {
  ParticleSet<D>* particles = nullptr;
  const CellGrid<D>* grid = nullptr;
  const std::vector<std::uint32_t>* fluid = nullptr;     // summation density targets
  const std::vector<std::uint32_t>* strained = nullptr;  // strain-rate targets (fluid + walls)
  KernelKind kernel = KernelKind::Quintic;
  double h = 0.0;
  // no-slip by extrapolated wall velocity (Morris et al. 1997) in the velocity gradient
  bool wall_extrapolation = false;
  double beta_max = 1.5;
  // the velocity the viscous terms see, by slot: a wall treatment's no-slip velocity
  // (core/boundary/wall_treatment.hpp); null: v_eval
  const Vec<D>* viscous_velocity = nullptr;
  // Whether `strained` holds the walls too (walls need their own e only where they do not
  // borrow the fluid's; core/sim/simulation_setup.cpp): it lists every fluid slot, and every
  // wall slot where this is set.
  bool walls_strained = true;
  // scratch of the strain-rate pass, zero between calls: one velocity-gradient sum per
  // thread and slot
  std::vector<Mat<D>> grad_partial;
  // The strain-rate pass in SIMD lanes over cluster pairs (strain_rate_clusters.hpp), where
  // the kernel has lanes and the grid fits (numerics.pair_loop, as the pair loop's), with I
  // = cluster_i particles at once (simd_lanes.hpp: the build's widest; tests take 1 too),
  // and its layout and sums kept between calls
  bool clusters = true;
  int cluster_i = simd::kIPerWide;
  StrainClusterScratch<D> strain_clusters;
  PairListEpoch<D> list_epoch;  // as PairContext's
};

// rho_eval_i = sum_j m_j W_ij over all neighbours, self included (eq. 3.7).
template <int D>
void summation_density(PrePassContext<D>& c);

// grad v_i = (1/rho_i) sum_j m_j (v_j - v_i) (x) grad_i W_ij  (eq. 3.18), then
// e = grad v + grad v^T - (2/3) (div v) I  (eq. 3.16). Each pair of targets is taken once
// (issue 15): the dyad (v_j - v_i) (x) grad_i W_ij is the same seen from j, since both of
// its factors change sign, so j gets m_i times it. Per-thread partial sums, as in the pair
// loop, make a run reproducible for a given thread count. With `clusters`, in SIMD lanes
// over cluster pairs (strain_rate_clusters.hpp), the same sums in another order.
template <int D>
void strain_rate(PrePassContext<D>& c);

}  // namespace liqsph
