#pragma once
// The fused pair loop: one traversal of the neighbour lists evaluates every pairwise term a
// case asks for. The active terms are a compile-time bit mask, so an absent term is not
// even a branch in the hot loop; physics/pair_forces_registry.cpp instantiates each valid
// mask for each kernel and dimension, and the Simulation picks one when it compiles a case.
//
// For a fluid particle i and each neighbour j (fluid or SPH-interacting wall), with
// x_ij = x_i - x_j, v_ij = v_i - v_j and grad W = x_ij/r dW/dr:
//   pressure        a_i -= m_j (p_i/rho_i^2 + p_j/rho_j^2) grad W                 eq. 3.22
//   continuity      drho_i += m_j v_ij . grad W                                    eq. 3.20
//   viscosity.morris  a_i += m_j (mu_i + mu_j) (x_ij . grad W) v_ij   (walls: mu_j = mu_i)
//                          / (rho_i rho_j (r^2 + eta^2))              Morris et al. 1997 eq. 8
//     +harmonic: mu_i + mu_j becomes 4 mu_i mu_j / (mu_i + mu_j), twice the harmonic mean
//       (the inter-particle viscosity of Hu & Adams 2006, as for conduction across a
//       jump in Cleary & Monaghan 1999): equal for equal mu, but across a Bingham yield
//       surface the stiff plug no longer drags the sheared zone (bench/RESULTS.md)
//     +no_slip: for a wall neighbour B, v_AB = beta (v_A - v_B) with
//       beta = min(beta_max, 1 + d_B/d_A), d = distance to the wall surface: Morris et al.
//       1997's extrapolated boundary velocity, which puts the no-slip plane on the surface
//   viscosity.stress  a_i += m_j (mu_i e_i/rho_i^2 + mu_j e_j/rho_j^2) . grad W   eq. 3.22
//     +no_slip: e_i is computed with the extrapolated wall velocities, and a wall
//       neighbour carries the fluid particle's own e_i (the shear stress is continuous
//       across the no-slip surface), since a wall particle's own gradient sees fluid on
//       one side only
//   artificial_viscosity  a_i -= m_j Pi_ij grad W, Pi_ij from eqs. 3.30-3.32
//   xsph            dx_i/dt correction  -eps sum m_j v_ij W_ij / rho_bar_ij        eq. 4.1
//                   over fluid neighbours (walls too with physics.xsph.walls 'include')
//   density_diffusion (delta-SPH, with continuity only; fluid neighbours only, as
//     DualSPHysics applies its DDT to fluid-fluid pairs):
//       drho_i += delta h c0_i sum_j 2 psi_ij (x_ij . grad W) / (r^2 + 0.01 h^2) m_j/rho_j
//     molteni   psi_ij = rho_i - rho_j  (Molteni & Colagrossi 2009, Comput. Phys. Commun.
//               180:861, their psi_ij = 2 (rho_j - rho_i) x_ji / r^2 dotted with grad W:
//               a Brookshaw-type Laplacian of rho, so the term is delta h c0 lap(rho))
//     fourtakas psi_ij = rho_i - rho_j - (rho_i - rho^H_j|i), the dynamic part only
//               (Fourtakas et al. 2019, Comput. Fluids 190:346, DualSPHysics's DDT; their
//               rho^H_ij = rho0 ((1 + rho0 g z_ij / B)^(1/gamma) - 1), a linear p = rho0 g z):
//               here rho^H_j|i is the density at j on the exact Tait hydrostatic profile
//               dp/dd = rho g through i (core/scene/hydrostatic.hpp), with gamma != 1
//                 rho^H_j|i = rho0 ((rho_i/rho0)^(gamma-1) - (gamma-1) g.x_ij / c0^2)^(1/(gamma-1))
//               (gamma = 1: rho_i exp(-g.x_ij / c0^2)), i.e. psi_ij = rho^H_j|i - rho_j, and
//               g is the start's g / M; on the start's lattice every psi_ij is zero to
//               round-off, so the term leaves still water alone
//   body_force      the accumulator starts at g
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "core/case_spec.hpp"
#include "core/neighbours/cell_grid.hpp"
#include "core/particles/particle_set.hpp"
#include "core/physics/cluster_pairs.hpp"
#include "core/physics/density_diffusion.hpp"
#include "core/boundary/morris_no_slip.hpp"
#include "core/physics/pair_viscosity.hpp"

namespace liqsph {

enum PairTerm : unsigned {
  kContinuity = 1u << 0,
  kViscMorris = 1u << 1,
  kViscStress = 1u << 2,
  kArtificialViscosity = 1u << 3,
  kXsph = 1u << 4,
  kMorrisNoSlip = 1u << 5,  // with a viscosity: no-slip by extrapolated wall velocities
  kHarmonicMean = 1u << 6,  // with the Morris form: pair viscosity from the harmonic mean
  kDensityDiffusion = 1u << 7,  // with continuity: delta-SPH (form chosen at run time)
};
inline constexpr unsigned kPairTermMaskCount = 1u << 8;
inline constexpr bool valid_pair_mask(unsigned m) {
  return !((m & kViscMorris) && (m & kViscStress)) && (!(m & kMorrisNoSlip) || (m & (kViscMorris | kViscStress))) &&
         (!(m & kHarmonicMean) || (m & kViscMorris)) && (!(m & kDensityDiffusion) || (m & kContinuity));
}

inline std::vector<std::string> pair_term_names(unsigned mask) {
  std::vector<std::string> names{"pressure"};
  if (mask & kContinuity) names.push_back("continuity");
  if (mask & kDensityDiffusion) names.push_back("density_diffusion");
  if (mask & kViscMorris)
    names.push_back(std::string("viscosity.morris") + (mask & kHarmonicMean ? "+harmonic" : "") +
                    (mask & kMorrisNoSlip ? "+no_slip" : ""));
  if (mask & kViscStress) names.push_back(mask & kMorrisNoSlip ? "viscosity.stress+no_slip" : "viscosity.stress");
  if (mask & kArtificialViscosity) names.push_back("artificial_viscosity");
  if (mask & kXsph) names.push_back("xsph");
  return names;
}

// What one thread adds to one fluid particle in the symmetric pair loop below.
template <int D>
struct PairPartial {
  Vec<D> a = Vec<D>::Zero(), xs = Vec<D>::Zero();
  double drho = 0.0, diff = 0.0;
};

template <int D>
struct PairContext {
  ParticleSet<D>* particles = nullptr;
  const CellGrid<D>* grid = nullptr;
  const std::vector<std::uint32_t>* fluid = nullptr;  // slots of fluid particles
  double h = 0.0, support = 3.0;                       // smoothing length, support in h
  Vec<D> gravity = Vec<D>::Zero();
  double av_alpha = 0.0, av_beta = 0.0, av_phi2 = 0.0;  // phi^2 = (phi_factor h)^2
  double xsph_epsilon = 0.0;
  bool xsph_over_walls = false;  // the XSPH sum takes wall neighbours too (physics.xsph.walls)
  double beta_max = 1.5;  // Morris et al. 1997 cap on the no-slip extrapolation
  double eta2 = 0.0;      // (eta_factor h)^2, keeps 1/r^2 finite in the Morris term
  // density diffusion: 2 delta h (c0_i is per particle); Fourtakas: hydrostatic gravity
  // (the vertical component the hydrostatic start uses), else Molteni
  double ddt_2delta_h = 0.0;
  bool ddt_fourtakas = false;
  Vec<D> ddt_gravity = Vec<D>::Zero();
  // The velocity the viscous terms see, by slot: a wall treatment's no-slip velocity at wall
  // particles (core/boundary/wall_treatment.hpp), v_eval elsewhere; null: v_eval.
  const Vec<D>* viscous_velocity = nullptr;
  unsigned executed_mask = ~0u;  // written by the loop that ran: the mask it was built with
  // Where set, the loop writes 1 at each fluid slot with a wall particle within the support
  // and 0 elsewhere: the wall-crossing monitor then visits those particles only.
  std::uint8_t* near_wall = nullptr;

  // Scratch the loop keeps between steps (so that it does not allocate): per particle
  // p/rho^2, m/rho and the Fourtakas slope, and one PairPartial per thread and slot, zero
  // between calls (the loop clears what it reads).
  std::vector<double> p_over_rho2, volume, ddt_slope;
  std::vector<PairPartial<D>> partial;
  // The vectorised loop's layout (pair_forces_clusters.hpp), where the case's terms allow it;
  // false: the scalar loop below always (numerics.pair_loop 'scalar').
  bool clusters = true;
  ClusterScratch<D> clusters_scratch;
  // the epoch of its lists (cluster_pairs.hpp): by default formed on every call
  PairListEpoch<D> list_epoch;
};

// The pair loop takes each pair once (Newton's third law; issue 15): a fluid particle i
// visits its fluid neighbours j that come after it in the cell order (grid rank), and adds
// to j what the pair gives j, with i and j swapped in every term: the pressure, artificial
// viscosity, Morris and stress terms are antisymmetric in ij, continuity and the Molteni
// diffusion symmetric, and the Fourtakas psi_ji is computed on j's own hydrostatic profile.
// Wall neighbours are taken from the fluid side only, as walls carry no rates. Each thread
// adds into a partial sum of its own (no two threads write one slot), and the partials are
// summed per particle at the end, so a run is reproducible for a given thread count. The
// sums run in another order than a loop over every (i, j) would: they agree with it to
// round-off (tests/core/pair_symmetry_test.cpp holds them to 1e-10 of the largest term).
template <int D, class K, unsigned Mask>
void pair_forces(PairContext<D>& c) {
  using V = Vec<D>;
  using M = Mat<D>;
  using Range = typename CellGrid<D>::Range;
  ParticleSet<D>& P = *c.particles;
  const auto& fluid = *c.fluid;
  // the Fourtakas form of delta-SPH; false at compile time in a loop built without diffusion
  const bool fourtakas = (Mask & kDensityDiffusion) != 0 && c.ddt_fourtakas;
  const double h = c.h, radius2 = (c.support * h) * (c.support * h);
  const double eta2 = c.eta2;
  const double inv_h = 1.0 / h;
  // W = wn shape(q); grad W = x_ij dW/dr / r = x_ij (wn / h^2) dshape(q) / q
  const double wn = K::norm(h), gq = wn * inv_h * inv_h;
  const std::size_t N = P.size();
  const int max_threads = omp_get_max_threads();
  c.p_over_rho2.resize(N);
  if constexpr ((Mask & kDensityDiffusion) != 0) c.volume.resize(N);
  if (fourtakas) c.ddt_slope.resize(N);
  if (c.partial.size() < N * static_cast<std::size_t>(max_threads)) c.partial.resize(N * max_threads);
  // Raw pointers: the accumulators below stay in registers when the compiler can see
  // that nothing in the loop writes through these arrays.
  const V* __restrict X = P.x.data();
  const V* __restrict Vel = P.v_eval.data();
  [[maybe_unused]] const V* __restrict VelVisc = c.viscous_velocity ? c.viscous_velocity : Vel;
  const double* __restrict Rho = P.rho_eval.data();
  const double* __restrict Prs = P.p.data();
  const double* __restrict Mass = P.m.data();
  [[maybe_unused]] const double* __restrict Mu = P.mu.data();
  [[maybe_unused]] const double* __restrict C0 = P.c0.data();
  [[maybe_unused]] const M* __restrict E = P.strain_rate.data();
  const ParticleKind* __restrict Kind = P.kind.data();
  [[maybe_unused]] const V* __restrict WallN = P.wall_normal.data();
  [[maybe_unused]] const double* __restrict WallD = P.wall_depth.data();
  [[maybe_unused]] const double* __restrict Rho0 = P.rho0.data();
  [[maybe_unused]] const double* __restrict Gam = P.gamma.data();
  [[maybe_unused]] const double ddt_eta2 = 0.01 * h * h;
  double* __restrict Pr2 = c.p_over_rho2.data();
  [[maybe_unused]] double* __restrict Vol = c.volume.data();
  [[maybe_unused]] double* __restrict Slope = c.ddt_slope.data();
  PairPartial<D>* __restrict partial = c.partial.data();
  const std::uint32_t* __restrict sorted = c.grid->sorted().data();
  const std::uint32_t* __restrict rank = c.grid->rank().data();
  const std::int64_t n = static_cast<std::int64_t>(fluid.size()), n_all = static_cast<std::int64_t>(N);

#pragma omp parallel
  {
    const int threads = omp_get_num_threads();
    PairPartial<D>* __restrict mine = partial + N * static_cast<std::size_t>(omp_get_thread_num());
    // per particle, once: p/rho^2 (eq. 3.22), m/rho and the hydrostatic slope of delta-SPH
#pragma omp for schedule(static)
    for (std::int64_t j = 0; j < n_all; ++j) {
      Pr2[j] = Prs[j] / (Rho[j] * Rho[j]);
      if constexpr ((Mask & kDensityDiffusion) != 0) {
        Vol[j] = Mass[j] / Rho[j];
        if (fourtakas && Kind[j] == ParticleKind::Fluid) Slope[j] = hydrostatic_slope(Rho[j], Rho0[j], Gam[j], C0[j]);
      }
    }

    // one contiguous block per thread: round-robin chunks of 512 were 9 % slower (the
    // j-side sums of neighbouring chunks then land in both threads' partials)
#pragma omp for schedule(static)
    for (std::int64_t k = 0; k < n; ++k) {
      const std::uint32_t i = fluid[k], ri = rank[i];
      const V xi = X[i], vi = Vel[i];
      const double rhoi = Rho[i], mi = Mass[i];
      const double pr2_i = Pr2[i];
      [[maybe_unused]] const double mui = Mu[i], ci = C0[i];
      [[maybe_unused]] M si = M::Zero();
      if constexpr ((Mask & kViscStress) != 0) si = E[i] * (mui / (rhoi * rhoi));
      V acc = V::Zero();
      [[maybe_unused]] double drho = 0.0;
      [[maybe_unused]] V xs = V::Zero();
      [[maybe_unused]] double diff = 0.0;  // density diffusion sum, times 2 delta h c0_i at the end
      [[maybe_unused]] double slope_i = 0.0, vol_i = 0.0;
      [[maybe_unused]] HydrostaticSeries series_i;
      bool sees_wall = false;
      if constexpr ((Mask & kDensityDiffusion) != 0) {
        vol_i = Vol[i];
        if (fourtakas) slope_i = Slope[i], series_i = HydrostaticSeries(Gam[i] - 1.0);
      }

      Range ranges[CellGrid<D>::kMaxRanges];
      const int nr = c.grid->neighbour_ranges(xi, ranges);
      for (int rr = 0; rr < nr; ++rr) {
        const V origin = xi - ranges[rr].shift;
        const std::uint32_t end = ranges[rr].end;
        // [begin, split) ranks at or below i's: its fluid pairs are theirs to take (and i
        // itself), so it is visited for its walls only, and not at all where it has none
        const std::uint32_t split = std::min(std::max(ri + 1, ranges[rr].begin), end);
        std::uint32_t kk = c.grid->may_hold_marked(ranges[rr].begin, split) ? ranges[rr].begin : split;
        for (; kk < end; ++kk) {
          const std::uint32_t j = sorted[kk];
          const bool wall = Kind[j] != ParticleKind::Fluid;
          if (kk < split && !wall) continue;
          const V xij = origin - X[j];
          const double r2 = xij.squaredNorm();
          if (r2 >= radius2) continue;
          sees_wall |= wall;
          const double q = std::sqrt(r2) * inv_h;
          const V gw = xij * (gq * K::dshape_over_q(q));
          const double mj = Mass[j], rhoj = Rho[j];
          PairPartial<D>& pj = mine[j];  // written only when j is fluid
          {
            const V f = (pr2_i + Pr2[j]) * gw;
            acc -= mj * f;
            if (!wall) pj.a += mi * f;
          }
          if constexpr ((Mask & (kContinuity | kViscMorris | kArtificialViscosity | kXsph)) != 0) {
            const V vij = vi - Vel[j];
            if constexpr ((Mask & kContinuity) != 0) {
              const double vg = vij.dot(gw);
              drho += mj * vg;
              if (!wall) pj.drho += mi * vg;
            }
            if constexpr ((Mask & kDensityDiffusion) != 0) {
              if (!wall) {
                const double fw = xij.dot(gw) / (r2 + ddt_eta2);
                double psi_ij, psi_ji;
                if (fourtakas) {
                  const double gx = c.ddt_gravity.dot(xij);
                  psi_ij = rhoi * series_i.ratio(slope_i * gx) - rhoj;
                  // j's own profile; its exponent is i's but across two materials
                  const double g1_j = Gam[j] - 1.0, y_j = -Slope[j] * gx;
                  psi_ji = rhoj * (g1_j == series_i.g1() ? series_i.ratio(y_j) : hydrostatic_ratio(y_j, g1_j)) - rhoi;
                } else {
                  psi_ij = rhoi - rhoj;
                  psi_ji = -psi_ij;
                }
                diff += psi_ij * Vol[j] * fw;
                pj.diff += psi_ji * vol_i * fw;
              }
            }
            if constexpr ((Mask & kViscMorris) != 0) {
              double beta = 1.0;
              if constexpr ((Mask & kMorrisNoSlip) != 0) {
                if (wall) beta = no_slip_beta<D>(WallN[j], WallD[j], xij, c.beta_max);
              }
              const double muj = neighbour_viscosity(mui, Mu[j], wall);
              const double mu_pair = morris_pair_viscosity<(Mask & kHarmonicMean) != 0>(mui, muj);
              // a fluid neighbour's viscous velocity is its v_eval (wall_treatment.hpp)
              const V f = (mu_pair * xij.dot(gw) / (rhoi * rhoj * (r2 + eta2))) * (vi - VelVisc[j]);
              acc += (beta * mj) * f;
              if (!wall) pj.a -= mi * f;
            }
            if constexpr ((Mask & kArtificialViscosity) != 0) {
              const double vx = vij.dot(xij);
              if (vx < 0.0) {
                // Pi_ij = (-alpha c_ij phi + beta phi^2) / rho_ij, phi = h vx / (r^2 + phi^2),
                // eq. 3.30, with one division
                const double d1 = r2 + c.av_phi2, rho_ij = 0.5 * (rhoi + rhoj);
                const double inv = 1.0 / (d1 * rho_ij);
                const double phi = h * vx * rho_ij * inv;
                const double pi_ij = phi * (-c.av_alpha * 0.5 * (ci + C0[j]) + c.av_beta * phi) * d1 * inv;
                const V f = pi_ij * gw;
                acc -= mj * f;
                if (!wall) pj.a += mi * f;
              }
            }
            if constexpr ((Mask & kXsph) != 0) {
              if (c.xsph_over_walls || !wall) {
                const V f = (wn * K::shape(q) / (0.5 * (rhoi + rhoj))) * vij;
                xs -= mj * f;
                if (!wall) pj.xs += mi * f;
              }
            }
          }
          if constexpr ((Mask & kViscStress) != 0) {
            const double muj = neighbour_viscosity(mui, Mu[j], wall);
            M sj = E[j] * (muj / (rhoj * rhoj));
            if constexpr ((Mask & kMorrisNoSlip) != 0)
              if (wall) sj = E[i] * (muj / (rhoj * rhoj));
            const V f = (si + sj) * gw;
            acc += mj * f;
            if (!wall) pj.a -= mi * f;
          }
        }
      }
      if (c.near_wall) c.near_wall[i] = sees_wall;
      PairPartial<D>& pi = mine[i];
      pi.a += acc;
      if constexpr ((Mask & kContinuity) != 0) pi.drho += drho;
      if constexpr ((Mask & kDensityDiffusion) != 0) pi.diff += diff;
      if constexpr ((Mask & kXsph) != 0) pi.xs += xs;
    }

    // the partial sums of every thread, cleared as they are read
#pragma omp for schedule(static)
    for (std::int64_t k = 0; k < n; ++k) {
      const std::uint32_t i = fluid[k];
      PairPartial<D> sum;
      for (int t = 0; t < threads; ++t) {
        PairPartial<D>& p = partial[N * static_cast<std::size_t>(t) + i];
        sum.a += p.a;
        sum.drho += p.drho;
        sum.diff += p.diff;
        sum.xs += p.xs;
        p = PairPartial<D>{};
      }
      P.a[i] = c.gravity + sum.a;
      if constexpr ((Mask & kContinuity) != 0) {
        if constexpr ((Mask & kDensityDiffusion) != 0) P.drho[i] = sum.drho + c.ddt_2delta_h * C0[i] * sum.diff;
        else P.drho[i] = sum.drho;
      }
      if constexpr ((Mask & kXsph) != 0) P.xsph[i] = c.xsph_epsilon * sum.xs;
    }
  }
  c.executed_mask = Mask;
}

template <int D>
using PairForcesFn = void (*)(PairContext<D>&);

// The instantiation for (kernel, mask); throws std::invalid_argument for an invalid mask.
// Where the cluster loop covers the pair (cluster_pair_loop_covers), it is that loop.
template <int D>
PairForcesFn<D> find_pair_forces(KernelKind kernel, unsigned mask);
bool cluster_pair_loop_covers(KernelKind kernel, unsigned mask);

}  // namespace liqsph
