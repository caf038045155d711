#pragma once
// The strain-rate pass (pre_pass.hpp: grad v_i = (1/rho_i) sum_j m_j (v_j - v_i) (x) grad_i W_ij,
// eq. 3.18, then e, eq. 3.16) in SIMD lanes over cluster pairs, as the pair loop does its
// forces (pair_forces_clusters.hpp): I particles i of a cluster at once against the kLanes
// particles of each cluster in its list, every pair once, i's sums in registers across the
// list and the other cluster's added lane by lane into the thread's partials. The dyad
// (v_j - v_i) (x) grad_i W_ij is the same seen from j (both factors change sign), so j takes
// m_i times it. It has its own layout: where the walls are targets, a cluster of walls owns
// its pairs too (ClusterPairs::walls_own), so pairs of wall particles are summed as well.
// tests/sim/strain_symmetry_test.cpp holds it, at both widths, to the every-neighbour gather
// to 1e-10.
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "core/kernels/kernels.hpp"
#include "core/physics/cluster_layout.hpp"
#include "core/physics/cluster_pairs.hpp"
#include "core/physics/lane_kernels.hpp"
#include "core/physics/pre_pass.hpp"
#include "core/physics/simd_lanes.hpp"

namespace liqsph {

// Whether the pass can take the clusters: a kernel with lanes, a grid the layout covers.
template <int D, class K>
bool strain_clusters_apply(const PrePassContext<D>& c) {
  return LaneShape<K>::defined && c.clusters && ClusterPairs<D>::fits(*c.grid) && !c.strained->empty();
}

template <int D, class K, bool Extrapolate, int I = simd::kIPerWide>
void cluster_strain_rate(PrePassContext<D>& c) {
  constexpr int W = simd::kLanes;
  using S = StrainClusterScratch<D>;
  constexpr int FS = Extrapolate ? S::kFields : S::kPlainFields;  // fields per slot
  constexpr int SS = S::kSums;                                    // sums per slot
  S& s = c.strain_clusters;
  ClusterPairs<D>& cp = s.pairs;
  cp.walls_own = c.walls_strained;
  ParticleSet<D>& P = *c.particles;
  const CellGrid<D>& grid = *c.grid;
  const auto& targets = *c.strained;
  const bool walls_too = c.walls_strained;
  const double h = c.h, radius2 = std::pow(K::support() * h, 2);
  const double inv_h = 1.0 / h, gq = K::norm(h) * inv_h * inv_h;  // grad W = x_ij gq dshape_over_q(q)
  [[maybe_unused]] const double beta_max = c.beta_max;
  const Vec<D>* vel = c.viscous_velocity ? c.viscous_velocity : P.v_eval.data();
  if (s.partial.size() < static_cast<std::size_t>(omp_get_max_threads())) s.partial.resize(omp_get_max_threads());
  prepare_cluster_layout(cp, c.list_epoch, P.size());
  const std::int64_t n = static_cast<std::int64_t>(targets.size());
  double* __restrict F = nullptr;
  // the clusters' arrays sized, and the partial sums with them
  auto sized = [&](std::size_t total) {
    const std::size_t slots = W * total;
    s.fields.resize(slots * FS);
    if (s.partial_slots < slots) {  // zero, as the pass leaves them
      s.partial_slots = slots + slots / 4;
      for (auto& p : s.partial) p.assign(s.partial_slots * SS, 0.0);
    }
    for (auto& p : s.partial)
      if (p.size() != s.partial_slots * SS) p.assign(s.partial_slots * SS, 0.0);
    F = s.fields.data();
  };
  if (cp.keep) sized(cp.clusters());  // here, not in the region: one barrier fewer

#pragma omp parallel
  {
    const int t = omp_get_thread_num(), threads = omp_get_num_threads();
    // a slot's field or sum f: cluster by cluster, each field's W lanes side by side
    auto at = [](std::size_t slot, int f, int count) { return (slot / W * count + f) * W + slot % W; };
    auto write = [&](std::size_t k, std::uint32_t i) {
      double* __restrict out = F + at(k, 0, FS);
      auto field = [&](int f) { return out + W * f; };
      if (i == ClusterPairs<D>::kPad) {  // far away, massless, no target
        for (int d = 0; d < D; ++d) *field(S::kX + d) = 1e30, *field(S::kV + d) = 0.0;
        for (int f = S::kMass; f < FS; ++f) *field(f) = 0.0;
        return;
      }
      const bool wall = P.kind[i] != ParticleKind::Fluid;
      for (int d = 0; d < D; ++d) *field(S::kX + d) = P.x[i][d], *field(S::kV + d) = vel[i][d];
      *field(S::kMass) = P.m[i];
      *field(S::kTarget) = walls_too || !wall ? 1.0 : 0.0;
      *field(S::kWall) = wall ? 1.0 : 0.0;
      if constexpr (Extrapolate) {  // the normals are a wall particle's
        for (int d = 0; d < D; ++d) *field(S::kNormal + d) = wall ? P.wall_normal[i][d] : 0.0;
        *field(S::kDepth) = wall ? P.wall_depth[i] : 0.0;
      }
    };
    const std::int64_t n_owners = form_cluster_layout(cp, grid, P, radius2, c.list_epoch, sized, write);
    double* __restrict mine = s.partial[t].data();
    const auto& list = cp.lists[t].entries;

    // the pairs; the same static schedule as the lists above, so each thread reads its own
    using V = simd::Wide<I>;
    using M = simd::WideMask<I>;
    const M lane_j = simd::wide_lane_index<I>();
#pragma omp for schedule(static)
    for (std::int64_t k = 0; k < n_owners; ++k) {
      const std::uint32_t a = cp.owners[k];
      const auto* e0 = list.data() + cp.begin[k];
      const auto* e1 = list.data() + cp.end[k];
      for (int li = 0; li < cp.count[a]; li += I) {
        const double* __restrict fa = F + static_cast<std::size_t>(a) * W * FS + li;
        auto field_i = [&](int f) { return simd::per_i<I>(fa + W * f); };
        bool target_k[I];  // particle i number k is a target
        for (int u = 0; u < I; ++u) target_k[u] = fa[W * S::kTarget + u] != 0.0;
        const M self = lane_j > simd::wide_i_index<I>(li);  // within a's own cluster, each pair once
        V xi[D], vi[D];
        for (int d = 0; d < D; ++d) xi[d] = field_i(S::kX + d), vi[d] = field_i(S::kV + d);
        const V mi = field_i(S::kMass);
        [[maybe_unused]] M wall_i{};
        [[maybe_unused]] V normal_i[D], depth_i{};
        if constexpr (Extrapolate) {
          wall_i = field_i(S::kWall) != 0.0;
          for (int d = 0; d < D; ++d) normal_i[d] = field_i(S::kNormal + d);
          depth_i = field_i(S::kDepth);
        }
        V grad[SS];
        for (int q = 0; q < SS; ++q) grad[q] = V{};
        for (const auto* e = e0; e < e1; ++e) {
          const std::uint32_t b = e->cluster;
          const double* __restrict fb = F + static_cast<std::size_t>(b) * W * FS;
          auto field = [&](int f) { return simd::per_j<I>(fb + W * f); };
          const Vec<D>& shift = cp.shifts[e->shift];
          V dx[D];
          V r2{};
          for (int d = 0; d < D; ++d) {
            dx[d] = (xi[d] - shift[d]) - field(S::kX + d);
            r2 += dx[d] * dx[d];
          }
          M act = r2 < radius2;
          if (b == a) act &= self;
          if (!simd::any(act)) continue;
          const M to_j = act & (field(S::kTarget) != 0.0);
          const V gs = gq * LaneShape<K>::dshape_over_q(simd::sqrt(r2) * inv_h);
          V beta_ij = simd::splat<V>(1.0), beta_ji = simd::splat<V>(1.0);
          if constexpr (Extrapolate) {  // Morris et al. 1997's extrapolated wall velocity, seen from the other
            V nb[D], x_ba[D];
            for (int d = 0; d < D; ++d) nb[d] = field(S::kNormal + d), x_ba[d] = -dx[d];
            const M wall_j = field(S::kWall) != 0.0;
            beta_ij = wall_j ? lane_no_slip_beta<D>(nb, field(S::kDepth), dx, beta_max) : beta_ij;
            beta_ji = wall_i ? lane_no_slip_beta<D>(normal_i, depth_i, x_ba, beta_max) : beta_ji;
          }
          const V fi = simd::zero_unless(act, beta_ij * field(S::kMass)), fj = simd::zero_unless(to_j, beta_ji * mi);
          const bool give = simd::any(to_j);
          double* __restrict pb = mine + static_cast<std::size_t>(b) * W * SS;
          for (int p = 0; p < D; ++p) {
            const V dv = field(S::kV + p) - vi[p];
            for (int q = 0; q < D; ++q) {
              const V dyad = dv * (dx[q] * gs);
              grad[p * D + q] += fi * dyad;
              if (give) {
                double* out = pb + W * (p * D + q);
                simd::store(out, simd::load(out) + simd::to_j(fj * dyad));
              }
            }
          }
        }
        for (int u = 0; u < I; ++u) {
          if (!target_k[u]) continue;
          double* pi = mine + static_cast<std::size_t>(a) * W * SS + li + u;
          for (int q = 0; q < SS; ++q) pi[W * q] += simd::i_sum(grad[q], u);
        }
      }
    }

    // the partial sums of the threads that reach the slot, cleared as they are read (the
    // others' are zero there)
#pragma omp for schedule(static)
    for (std::int64_t k = 0; k < n; ++k) {
      const std::uint32_t i = targets[k];
      const std::size_t si = cp.slot_of[i];
      Mat<D> grad = Mat<D>::Zero();
      for (int u = 0; u < threads; ++u) {
        if (!cp.lists[u].reaches(static_cast<std::uint32_t>(si / W))) continue;  // its sums are zero here
        double* p = s.partial[u].data() + at(si, 0, SS);
        for (int q = 0; q < SS; ++q) grad(q / D, q % D) += p[W * q], p[W * q] = 0.0;
      }
      grad /= P.rho_eval[i];
      P.strain_rate[i] = grad + grad.transpose() - (2.0 / 3.0) * grad.trace() * Mat<D>::Identity();
      if (!P.shear_rate.empty()) P.shear_rate[i] = std::sqrt(0.5 * P.strain_rate[i].squaredNorm());  // eq. 3.26
    }
  }
}

}  // namespace liqsph
