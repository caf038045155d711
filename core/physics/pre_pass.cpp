#include "core/physics/pre_pass.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/boundary/morris_no_slip.hpp"
#include "core/kernels/kernels.hpp"
#include "core/physics/lane_kernels.hpp"
#include "core/physics/strain_rate_clusters.hpp"

namespace liqsph {

template <int D>
void summation_density(PrePassContext<D>& c) {
  kernels::with_kernel<D>(c.kernel, [&](auto kernel) {
    using K = decltype(kernel);
    ParticleSet<D>& P = *c.particles;
    const auto& targets = *c.fluid;
    const double h = c.h, radius2 = std::pow(K::support() * h, 2);
    const double inv_h = 1.0 / h, wn = K::norm(h);
    [[maybe_unused]] const double gn = wn * inv_h;
    const std::int64_t n = static_cast<std::int64_t>(targets.size());
#pragma omp parallel for schedule(static)
    for (std::int64_t k = 0; k < n; ++k) {
      const std::uint32_t i = targets[k];
      double rho = 0.0;
      c.grid->for_each_neighbour(P.x[i], radius2, P.x, [&](std::uint32_t j, const Vec<D>&, double r2) {
        rho += P.m[j] * wn * K::shape(std::sqrt(r2) * inv_h);
      });
      P.rho_eval[i] = rho;
    }
  });
}

namespace {

// One instantiation per kernel and per use of the no-slip extrapolation, which is then no
// branch in the loop over pairs.
template <int D, class K, bool Extrapolate>
void strain_rate_pass(PrePassContext<D>& c) {
  using M = Mat<D>;
  using V = Vec<D>;
  ParticleSet<D>& P = *c.particles;
  const auto& targets = *c.strained;
  const double h = c.h, radius2 = std::pow(K::support() * h, 2);
  const double inv_h = 1.0 / h;
  const double gq = K::norm(h) * inv_h * inv_h;  // grad W = x_ij gq dshape_over_q(q)
  const std::size_t N = P.size();
  const int max_threads = omp_get_max_threads();
  if (c.grad_partial.size() < N * static_cast<std::size_t>(max_threads))
    c.grad_partial.resize(N * max_threads, M::Zero());
  const bool walls_too = c.walls_strained;
  // The rank rule leaves a pair to the target of lower rank: it must know which neighbours
  // are targets, or pairs are lost (a wall taken for a target) or doubled.
  // (the targets are the fluid, and every wall where walls_strained is set)
  if (c.fluid && targets.size() != (walls_too ? P.size() : c.fluid->size()))
    throw std::logic_error("strain_rate: walls_strained does not match the target list");
  const V* __restrict X = P.x.data();
  const V* __restrict vel = c.viscous_velocity ? c.viscous_velocity : P.v_eval.data();
  const double* __restrict Mass = P.m.data();
  const ParticleKind* __restrict Kind = P.kind.data();
  const std::uint32_t* __restrict sorted = c.grid->sorted().data();
  const std::uint32_t* __restrict rank = c.grid->rank().data();
  M* __restrict partial = c.grad_partial.data();
  const std::int64_t n = static_cast<std::int64_t>(targets.size());
#pragma omp parallel
  {
    const int threads = omp_get_num_threads();
    M* __restrict mine = partial + N * static_cast<std::size_t>(omp_get_thread_num());
#pragma omp for schedule(static)
    for (std::int64_t k = 0; k < n; ++k) {
      const std::uint32_t i = targets[k], ri = rank[i];
      const V xi = X[i], vi = vel[i];
      const double mi = Mass[i];
      const bool i_wall = Kind[i] != ParticleKind::Fluid;
      M grad = M::Zero();
      typename CellGrid<D>::Range ranges[CellGrid<D>::kMaxRanges];
      const int nr = c.grid->neighbour_ranges(xi, ranges);
      for (int rr = 0; rr < nr; ++rr) {
        const V origin = xi - ranges[rr].shift;
        const std::uint32_t begin = ranges[rr].begin, end = ranges[rr].end;
        // [begin, split) ranks at or below i's: its targets take their pairs with i (and
        // i itself lies there), so only non-target walls are read there, if any
        const std::uint32_t split = std::min(std::max(ri + 1, begin), end);
        std::uint32_t kk = !walls_too && c.grid->may_hold_marked(begin, split) ? begin : split;
        for (; kk < end; ++kk) {
          const std::uint32_t j = sorted[kk];
          const bool j_wall = Kind[j] != ParticleKind::Fluid;
          const bool j_target = walls_too || !j_wall;
          if (kk < split && j_target) continue;
          const V xij = origin - X[j];
          const double r2 = xij.squaredNorm();
          if (r2 >= radius2) continue;
          const V gw = xij * (gq * K::dshape_over_q(std::sqrt(r2) * inv_h));
          const M dyad = (vel[j] - vi) * gw.transpose();
          // Morris et al. 1997's extrapolated wall velocity, seen from the other particle
          double beta_ij = 1.0, beta_ji = 1.0;
          if constexpr (Extrapolate) {
            if (j_wall) beta_ij = no_slip_beta<D>(P.wall_normal[j], P.wall_depth[j], xij, c.beta_max);
            if (i_wall) beta_ji = no_slip_beta<D>(P.wall_normal[i], P.wall_depth[i], V(-xij), c.beta_max);
          }
          grad.noalias() += (beta_ij * Mass[j]) * dyad;
          if (j_target) mine[j].noalias() += (beta_ji * mi) * dyad;
        }
      }
      mine[i] += grad;
    }
    // the partial sums of every thread, cleared as they are read
#pragma omp for schedule(static)
    for (std::int64_t k = 0; k < n; ++k) {
      const std::uint32_t i = targets[k];
      M grad = M::Zero();
      for (int t = 0; t < threads; ++t) {
        M& p = partial[N * static_cast<std::size_t>(t) + i];
        grad += p;
        p.setZero();
      }
      grad /= P.rho_eval[i];
      P.strain_rate[i] = grad + grad.transpose() - (2.0 / 3.0) * grad.trace() * M::Identity();
      if (!P.shear_rate.empty()) P.shear_rate[i] = std::sqrt(0.5 * P.strain_rate[i].squaredNorm());  // eq. 3.26
    }
  }
}

}  // namespace

template <int D>
void strain_rate(PrePassContext<D>& c) {
  kernels::with_kernel<D>(c.kernel, [&](auto kernel) {
    using K = decltype(kernel);
    if constexpr (LaneShape<K>::defined) {
      if (strain_clusters_apply<D, K>(c)) {
        const bool narrow = c.cluster_i == 1;
        if (c.wall_extrapolation)
          narrow ? cluster_strain_rate<D, K, true, 1>(c) : cluster_strain_rate<D, K, true>(c);
        else
          narrow ? cluster_strain_rate<D, K, false, 1>(c) : cluster_strain_rate<D, K, false>(c);
        return;
      }
    }
    if (c.wall_extrapolation)
      strain_rate_pass<D, K, true>(c);
    else
      strain_rate_pass<D, K, false>(c);
  });
}

template void summation_density<2>(PrePassContext<2>&);
template void summation_density<3>(PrePassContext<3>&);
template void strain_rate<2>(PrePassContext<2>&);
template void strain_rate<3>(PrePassContext<3>&);

}  // namespace liqsph
