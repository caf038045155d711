#pragma once
// The pair loop in SIMD lanes (issue 15): one particle i of a cluster (two at once with
// AVX-512, simd_lanes.hpp's Wide) against the kLanes particles of each cluster in its list
// (cluster_pairs.hpp), every pair once, with i's sums in registers across the list and the
// other cluster's sums added lane by lane into the thread's partials, in slot order, with no
// gather or scatter. The terms and their
// sources are pair_terms.hpp's, which this loop must equal to round-off
// (tests/sim/cluster_pair_test.cpp holds it to the every-pair loop to 1e-10):
//   pressure, continuity, artificial viscosity, delta-SPH (Molteni or Fourtakas), the Morris
//   viscosity (with the harmonic pair viscosity and the no-slip extrapolation) and XSPH.
// Cases with the stress form of the viscosity, the Gaussian kernel, a Fourtakas diffusion
// across materials of different gamma, or a periodic x too short for the clusters' blocks
// take the scalar loop (pair_forces): cluster_loop_covers says which masks compile here.
#include <omp.h>

#include <algorithm>
#include <cmath>

#include "core/kernels/kernels.hpp"
#include "core/physics/cluster_layout.hpp"
#include "core/physics/cluster_pairs.hpp"
#include "core/physics/lane_kernels.hpp"
#include "core/physics/pair_terms.hpp"
#include "core/physics/simd_lanes.hpp"

namespace liqsph {

inline constexpr unsigned kClusterTerms =
    kContinuity | kArtificialViscosity | kDensityDiffusion | kViscMorris | kHarmonicMean | kMorrisNoSlip | kXsph;

// the pair viscosity (core/physics/pair_viscosity.hpp) on lanes
template <bool Harmonic, class V>
V lane_pair_viscosity(V mu_i, V mu_j) {
  const V sum = mu_i + mu_j;
  if constexpr (Harmonic) return simd::zero_unless(sum > 0.0, 4.0 * mu_i * mu_j / sum);
  return sum;
}

template <class K>
constexpr bool cluster_loop_covers(unsigned mask) {
  return LaneShape<K>::defined && (mask & ~kClusterTerms) == 0;
}

namespace detail {

// Whether this call can take the clusters.
template <int D>
bool clusters_apply(const PairContext<D>& c, bool fourtakas) {
  const ParticleSet<D>& P = *c.particles;
  if (!c.clusters || !ClusterPairs<D>::fits(*c.grid) || c.fluid->empty()) return false;
  if (fourtakas) {  // one series for every pair: one gamma for every fluid particle
    const auto& fluid = *c.fluid;
    for (auto i : fluid)
      if (P.gamma[i] != P.gamma[fluid.front()]) return false;
  }
  return true;
}

}  // namespace detail

// I: the particles i the loop takes at once (simd_lanes.hpp's Wide), the build's widest by
// default
template <int D, class K, unsigned Mask, int I = simd::kIPerWide>
void cluster_pair_forces(PairContext<D>& c) {
  static_assert(cluster_loop_covers<K>(Mask));
  constexpr int W = simd::kLanes;
  using S = ClusterScratch<D>;
  constexpr bool morris = (Mask & kViscMorris) != 0, no_slip = (Mask & kMorrisNoSlip) != 0;
  constexpr bool xsph = (Mask & kXsph) != 0;
  constexpr int FS = morris ? S::kFields : S::kInviscidFields;  // fields per slot
  constexpr int SS = xsph ? S::kSums : S::kSumsWithoutXsph;     // sums per slot
  const bool fourtakas = (Mask & kDensityDiffusion) != 0 && c.ddt_fourtakas;
  if (!detail::clusters_apply(c, fourtakas)) {
    pair_forces<D, K, Mask>(c);
    return;
  }
  S& s = c.clusters_scratch;
  ClusterPairs<D>& cp = s.pairs;
  ParticleSet<D>& P = *c.particles;
  const CellGrid<D>& grid = *c.grid;
  const auto& fluid = *c.fluid;
  const double h = c.h, radius2 = (c.support * h) * (c.support * h);
  const double inv_h = 1.0 / h, gq = K::norm(h) * inv_h * inv_h;
  [[maybe_unused]] const double ddt_eta2 = 0.01 * h * h;
  if (s.partial.size() < static_cast<std::size_t>(omp_get_max_threads())) s.partial.resize(omp_get_max_threads());
  [[maybe_unused]] HydrostaticSeries series;
  if (fourtakas) series = HydrostaticSeries(P.gamma[fluid.front()] - 1.0);
  prepare_cluster_layout(cp, c.list_epoch, P.size());
  const std::int64_t n = static_cast<std::int64_t>(fluid.size());
  double* __restrict F = nullptr;
  // the clusters' arrays sized, and the partial sums with them
  auto sized = [&](std::size_t total) {
    const std::size_t slots = W * total;
    s.fields.resize(slots * FS);
    if (s.partial_slots < slots || s.partial_sums != SS) {  // zero, as the loop leaves them
      s.partial_slots = std::max(s.partial_slots, slots + slots / 4);
      s.partial_sums = SS;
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
    // the fields in slot order (the padding far away, massless and not fluid)
    auto write = [&](std::size_t k, std::uint32_t i) {
      double* __restrict out = F + at(k, 0, FS);
      auto field = [&](int f) { return out + W * f; };
      if (i == ClusterPairs<D>::kPad) {
        for (int d = 0; d < D; ++d) *field(S::kX + d) = 1e30, *field(S::kV + d) = 0.0;
        for (int f = S::kRho; f < FS; ++f) *field(f) = 0.0;
        *field(S::kRho) = 1.0;
        return;
      }
      for (int d = 0; d < D; ++d) *field(S::kX + d) = P.x[i][d], *field(S::kV + d) = P.v_eval[i][d];
      const double rho = P.rho_eval[i];
      *field(S::kRho) = rho;
      *field(S::kPr2) = P.p[i] / (rho * rho);
      *field(S::kMass) = P.m[i];
      *field(S::kSound) = P.c0[i];
      const bool is_fluid = P.kind[i] == ParticleKind::Fluid;
      *field(S::kFluid) = is_fluid ? 1.0 : 0.0;
      if constexpr ((Mask & kDensityDiffusion) != 0) {
        *field(S::kVolume) = P.m[i] / rho;
        *field(S::kSlope) = fourtakas && is_fluid ? hydrostatic_slope(rho, P.rho0[i], P.gamma[i], P.c0[i]) : 0.0;
      }
      if constexpr (morris) {
        *field(S::kMu) = P.mu[i];
        const Vec<D>& visc = c.viscous_velocity ? c.viscous_velocity[i] : P.v_eval[i];
        for (int d = 0; d < D; ++d) *field(S::kVisc + d) = visc[d];
        const bool wall_data = no_slip && !is_fluid;  // the normals are a wall particle's
        for (int d = 0; d < D; ++d) *field(S::kNormal + d) = wall_data ? P.wall_normal[i][d] : 0.0;
        *field(S::kDepth) = wall_data ? P.wall_depth[i] : 0.0;
      }
    };
    const std::int64_t n_owners = form_cluster_layout(cp, grid, P, radius2, c.list_epoch, sized, write);
    double* __restrict mine = s.partial[t].data();
    const std::vector<typename ClusterPairs<D>::Entry>& list = cp.lists[t].entries;

    // the pairs; the same static schedule as the lists above, so each thread reads its own.
    // The context's numbers are copied: the compiler cannot tell that the partial sums'
    // stores leave them alone.
    const double av_alpha = c.av_alpha, av_beta = c.av_beta, av_phi2 = c.av_phi2;
    [[maybe_unused]] const double eta2 = c.eta2, beta_max = c.beta_max, wn = K::norm(h);
    [[maybe_unused]] const bool xsph_over_walls = c.xsph_over_walls;
    double ddt_g[D];
    for (int d = 0; d < D; ++d) ddt_g[d] = c.ddt_gravity[d];
    // I particles i of a cluster at once, each against the W lanes of a listed cluster;
    // with I = 2, an odd cluster's last pass takes its padding as the second, which is out
    // of reach of everything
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
        bool fluid_k[I];  // particle i number k is fluid
        bool any_fluid = false, any_wall = false;  // and whether one of them is a wall particle
        for (int u = 0; u < I; ++u) {
          const bool real = li + u < cp.count[a];
          fluid_k[u] = fa[W * S::kFluid + u] != 0.0;
          any_fluid |= fluid_k[u], any_wall |= real && !fluid_k[u];
        }
        const M fluid_i = field_i(S::kFluid) != 0.0;
        const M self = lane_j > simd::wide_i_index<I>(li);  // within a's own cluster, each pair once
        V xi[D], vi[D];
        for (int d = 0; d < D; ++d) xi[d] = field_i(S::kX + d), vi[d] = field_i(S::kV + d);
        const V rhoi = field_i(S::kRho), pr2i = field_i(S::kPr2), mi = field_i(S::kMass);
        [[maybe_unused]] const V ci = field_i(S::kSound);
        [[maybe_unused]] V voli{}, slopei{};
        if constexpr ((Mask & kDensityDiffusion) != 0) voli = field_i(S::kVolume), slopei = field_i(S::kSlope);
        [[maybe_unused]] V mui{}, depth_i{}, visc_i[D], normal_i[D];
        if constexpr (morris) {
          mui = field_i(S::kMu), depth_i = field_i(S::kDepth);
          for (int d = 0; d < D; ++d) visc_i[d] = field_i(S::kVisc + d), normal_i[d] = field_i(S::kNormal + d);
        }
        V acc[D], xs[D];
        for (int d = 0; d < D; ++d) acc[d] = V{}, xs[d] = V{};
        V drho{}, diff{};
        for (const auto* e = e0; e < e1; ++e) {
          const std::uint32_t b = e->cluster;
          const bool fluid_b = cp.has_fluid[b] != 0;  // else no sums for b's lanes
          if (!any_fluid && !fluid_b) continue;
          const double* __restrict fb = F + static_cast<std::size_t>(b) * W * FS;
          auto field = [&](int f) { return simd::per_j<I>(fb + W * f); };
          double* __restrict pa = mine + static_cast<std::size_t>(b) * W * SS;
          // b's sum number f, plus the parts of every particle i
          auto give = [&](int f, V add) {
            double* p = pa + W * f;
            simd::store(p, simd::load(p) + simd::to_j(add));
          };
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
          const M fluid_j = field(S::kFluid) != 0.0;
          const M to_j = act & fluid_j;
          const V q = simd::sqrt(r2) * inv_h;
          const V gs = gq * LaneShape<K>::dshape_over_q(q);  // grad W = dx gs
          const V mb = field(S::kMass);
          V coef = pr2i + field(S::kPr2);
          [[maybe_unused]] V vx{};
          if constexpr ((Mask & (kContinuity | kArtificialViscosity)) != 0)
            for (int d = 0; d < D; ++d) vx += (vi[d] - field(S::kV + d)) * dx[d];
          [[maybe_unused]] V rhob{};
          if constexpr ((Mask & (kArtificialViscosity | kDensityDiffusion | kViscMorris | kXsph)) != 0)
            rhob = field(S::kRho);
          [[maybe_unused]] V inv_ddt{};  // 1 / (r2 + 0.01 h^2), from the division below
          if constexpr ((Mask & kArtificialViscosity) != 0) {
            // eq. 3.30, as pair_terms.hpp writes it; with delta-SPH, one division for both
            const V d1 = r2 + av_phi2, rho_ij = 0.5 * (rhoi + rhob);
            V inv;
            if constexpr ((Mask & kDensityDiffusion) != 0) {
              const V e = r2 + ddt_eta2, both = 1.0 / (d1 * rho_ij * e);
              inv = both * e, inv_ddt = both * (d1 * rho_ij);
            } else {
              inv = 1.0 / (d1 * rho_ij);
            }
            const V phi = h * vx * rho_ij * inv;
            const V cij = 0.5 * (ci + field(S::kSound));
            const V pi_ij = phi * (-av_alpha * cij + av_beta * phi) * d1 * inv;
            coef += simd::zero_unless(vx < 0.0, pi_ij);
          }
          const V fg = coef * gs;  // the pair's force is m fg dx
          const V fi = simd::zero_unless(act, mb * fg), fj = simd::zero_unless(to_j, mi * fg);
          for (int d = 0; d < D; ++d) {
            acc[d] -= fi * dx[d];
            if (fluid_b) give(S::kA + d, fj * dx[d]);
          }
          if constexpr ((Mask & kContinuity) != 0) {
            const V vg = vx * gs;
            drho += simd::zero_unless(act, mb * vg);
            if (fluid_b) give(S::kDrho, simd::zero_unless(to_j, mi * vg));
          }
          if constexpr ((Mask & kDensityDiffusion) != 0) {
            if (any_fluid && fluid_b) {  // fluid pairs only
              const M pair = to_j & fluid_i;
              V fw;
              if constexpr ((Mask & kArtificialViscosity) != 0)
                fw = r2 * gs * inv_ddt;
              else
                fw = r2 * gs / (r2 + ddt_eta2);
              V psi_ij, psi_ji;
              if (fourtakas) {
                V gx{};
                for (int d = 0; d < D; ++d) gx += ddt_g[d] * dx[d];
                const V y_i = slopei * gx, y_j = -field(S::kSlope) * gx;
                psi_ij = rhoi * series.series(y_i) - rhob;
                psi_ji = rhob * series.series(y_j) - rhoi;
                const double lim = series.limit();
                const M far = pair & ((y_i > lim) | (y_i < -lim) | (y_j > lim) | (y_j < -lim));
                if (simd::any(far)) {  // past the series: the closed form, lane by lane
                  for (int l = 0; l < W * I; ++l) {
                    if (!far[l]) continue;
                    psi_ij[l] = rhoi[l] * series.ratio(y_i[l]) - rhob[l];
                    psi_ji[l] = rhob[l] * series.ratio(y_j[l]) - rhoi[l];
                  }
                }
              } else {
                psi_ij = rhoi - rhob;
                psi_ji = -psi_ij;
              }
              diff += simd::zero_unless(pair, psi_ij * field(S::kVolume) * fw);
              give(S::kDiff, simd::zero_unless(pair, psi_ji * voli * fw));
            }
          }
          if constexpr (morris) {
            // Morris et al. 1997 eq. 8, as pair_terms.hpp writes it: a wall's viscosity is
            // the fluid particle's, its velocity the wall treatment's, and with no-slip
            // the fluid side takes beta from the wall's normal and depth
            const V mub = field(S::kMu);
            const V over = r2 * gs / (rhoi * rhob * (r2 + eta2));  // (x . grad W) / (rho rho (r^2 + eta^2))
            if (any_fluid) {                                       // the particles i that are fluid
              const M wall_b = ~fluid_j;
              const V coefm = lane_pair_viscosity<(Mask & kHarmonicMean) != 0>(mui, wall_b ? mui : mub) * over;
              V beta = simd::splat<V>(1.0);
              if constexpr (no_slip) {
                V nb[D];
                for (int d = 0; d < D; ++d) nb[d] = field(S::kNormal + d);
                beta = wall_b ? lane_no_slip_beta<D>(nb, field(S::kDepth), dx, beta_max) : beta;
              }
              const V fi_m = simd::zero_unless(act, beta * mb * coefm);
              const V fj_m = simd::zero_unless(to_j & fluid_i, mi * coefm);
              for (int d = 0; d < D; ++d) {
                const V dv = vi[d] - field(S::kVisc + d);
                acc[d] += fi_m * dv;
                if (fluid_b) give(S::kA + d, -(fj_m * dv));
              }
            }
            if (any_wall && fluid_b) {  // the wall particles i: their fluid neighbours' share, with their viscosity
              const V coefm = lane_pair_viscosity<(Mask & kHarmonicMean) != 0>(mub, mub) * over;
              V beta = simd::splat<V>(1.0);
              if constexpr (no_slip) {
                V x_ba[D];
                for (int d = 0; d < D; ++d) x_ba[d] = -dx[d];
                beta = lane_no_slip_beta<D>(normal_i, depth_i, x_ba, beta_max);
              }
              const V fj_m = simd::zero_unless(to_j & ~fluid_i, beta * mi * coefm);
              for (int d = 0; d < D; ++d) give(S::kA + d, fj_m * (field(S::kV + d) - visc_i[d]));
            }
          }
          if constexpr (xsph) {
            // eq. 4.1: -eps sum m_j v_ij W_ij / rho_bar_ij, over fluid neighbours (and walls
            // with physics.xsph.walls 'include')
            const V f = wn * LaneShape<K>::shape(q) / (0.5 * (rhoi + rhob));
            const M take_i = xsph_over_walls ? act : to_j;
            const M give_j = xsph_over_walls ? to_j : to_j & fluid_i;
            const V fi_x = simd::zero_unless(take_i, mb * f), fj_x = simd::zero_unless(give_j, mi * f);
            for (int d = 0; d < D; ++d) {
              const V vij = vi[d] - field(S::kV + d);
              xs[d] -= fi_x * vij;
              if (fluid_b) give(S::kXs + d, fj_x * vij);
            }
          }
        }
        for (int u = 0; u < I; ++u) {
          if (!fluid_k[u]) continue;
          double* pi = mine + static_cast<std::size_t>(a) * W * SS + li + u;
          for (int d = 0; d < D; ++d) pi[W * (S::kA + d)] += simd::i_sum(acc[d], u);
          if constexpr ((Mask & kContinuity) != 0) pi[W * S::kDrho] += simd::i_sum(drho, u);
          if constexpr ((Mask & kDensityDiffusion) != 0) pi[W * S::kDiff] += simd::i_sum(diff, u);
          if constexpr (xsph)
            for (int d = 0; d < D; ++d) pi[W * (S::kXs + d)] += simd::i_sum(xs[d], u);
        }
      }
    }

    // the partial sums of the threads that reach the slot, cleared as they are read (the
    // others' are zero there: skipping them leaves every sum's bits as they were)
#pragma omp for schedule(static)
    for (std::int64_t k = 0; k < n; ++k) {
      const std::uint32_t i = fluid[k];
      const std::size_t si = cp.slot_of[i];
      double sum[SS] = {};
      for (int u = 0; u < threads; ++u) {
        if (!cp.lists[u].reaches(static_cast<std::uint32_t>(si / W))) continue;  // its sums are zero here
        double* p = s.partial[u].data() + at(si, 0, SS);
        for (int q = 0; q < SS; ++q) sum[q] += p[W * q], p[W * q] = 0.0;
      }
      // component by component: a whole vector read back from the sums' scalar stores
      // would wait on them (a failed store forwarding, 4 % of this loop)
      for (int d = 0; d < D; ++d) P.a[i][d] = c.gravity[d] + sum[S::kA + d];
      if constexpr ((Mask & kContinuity) != 0) {
        if constexpr ((Mask & kDensityDiffusion) != 0)
          P.drho[i] = sum[S::kDrho] + c.ddt_2delta_h * P.c0[i] * sum[S::kDiff];
        else
          P.drho[i] = sum[S::kDrho];
      }
      if constexpr (xsph) {
        for (int d = 0; d < D; ++d) P.xsph[i][d] = c.xsph_epsilon * sum[S::kXs + d];
      }
      if (c.near_wall) c.near_wall[i] = cp.near_wall[si / W];
    }
  }
  c.executed_mask = Mask;
}

}  // namespace liqsph
