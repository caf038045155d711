#pragma once
// The pair loop as it was before it took each pair once (issue 15): every fluid particle
// sums over all of its neighbours, serially, with the closed-form Fourtakas density. It is
// kept here, in the tests only, as the reference that core/physics/pair_terms.hpp's
// symmetric loop must reproduce to round-off (pair_symmetry_test.cpp).
#include <algorithm>
#include <cmath>

#include "core/physics/pair_terms.hpp"

namespace liqsph::testing {

// psi_ij of delta-SPH for particle i (pair_terms.hpp's header gives the forms)
class ReferenceDiffusion {
 public:
  ReferenceDiffusion(bool fourtakas, double rhoi, double rho0, double gamma, double c0)
      : fourtakas_(fourtakas), rhoi_(rhoi), rho0_(rho0) {
    if (!fourtakas) return;
    const double gm1 = gamma - 1.0;
    k_ = -(gm1 != 0.0 ? gm1 : 1.0) / (c0 * c0);
    if (gm1 != 0.0) {
      u_ = std::pow(rhoi / rho0, gm1);
      e_ = 1.0 / gm1;
    }
  }
  double psi(double rhoj, double gx) const {
    if (!fourtakas_) return rhoi_ - rhoj;
    const double rho_h = e_ != 0.0 ? rho0_ * std::pow(std::max(0.0, u_ + k_ * gx), e_) : rhoi_ * std::exp(k_ * gx);
    return rho_h - rhoj;
  }

 private:
  bool fourtakas_;
  double rhoi_, rho0_, u_ = 0.0, k_ = 0.0, e_ = 0.0;
};

template <int D, class K, unsigned Mask>
void reference_pair_forces(PairContext<D>& c) {
  using V = Vec<D>;
  using M = Mat<D>;
  ParticleSet<D>& P = *c.particles;
  const double h = c.h, radius2 = (c.support * h) * (c.support * h), inv_h = 1.0 / h;
  const double wn = K::norm(h), gn = wn * inv_h;
  const V* VelVisc = c.viscous_velocity ? c.viscous_velocity : P.v_eval.data();
  for (const std::uint32_t i : *c.fluid) {
    const V xi = P.x[i], vi = P.v_eval[i];
    const double rhoi = P.rho_eval[i], pi_r2 = P.p[i] / (rhoi * rhoi), mui = P.mu[i], ci = P.c0[i];
    M si = M::Zero();
    if constexpr ((Mask & kViscStress) != 0) si = P.strain_rate[i] * (mui / (rhoi * rhoi));
    V acc = c.gravity, xs = V::Zero();
    double drho = 0.0, diff = 0.0;
    const ReferenceDiffusion ddt((Mask & kDensityDiffusion) != 0 && c.ddt_fourtakas, rhoi, P.rho0[i], P.gamma[i], ci);
    c.grid->for_each_neighbour(xi, radius2, P.x, [&](std::uint32_t j, const V& xij, double r2) {
      if (j == i) return;
      const bool wall = P.kind[j] == ParticleKind::Wall;
      const double r = std::sqrt(r2), q = r * inv_h;
      const V gw = xij * (gn * K::dshape(q) / r);
      const double mj = P.m[j], rhoj = P.rho_eval[j];
      acc -= (mj * (pi_r2 + P.p[j] / (rhoj * rhoj))) * gw;
      const V vij = vi - P.v_eval[j];
      if constexpr ((Mask & kContinuity) != 0) drho += mj * vij.dot(gw);
      if constexpr ((Mask & kDensityDiffusion) != 0)
        if (!wall) diff += ddt.psi(rhoj, c.ddt_gravity.dot(xij)) * (mj / rhoj) * xij.dot(gw) / (r2 + 0.01 * h * h);
      if constexpr ((Mask & kViscMorris) != 0) {
        double beta = 1.0;
        if constexpr ((Mask & kMorrisNoSlip) != 0)
          if (wall) beta = no_slip_beta<D>(P.wall_normal[j], P.wall_depth[j], xij, c.beta_max);
        const double muj = neighbour_viscosity(mui, P.mu[j], wall);
        const double mu_pair = morris_pair_viscosity<(Mask & kHarmonicMean) != 0>(mui, muj);
        acc += (beta * mj * mu_pair * xij.dot(gw) / (rhoi * rhoj * (r2 + c.eta2))) * (vi - VelVisc[j]);
      }
      if constexpr ((Mask & kArtificialViscosity) != 0) {
        const double vx = vij.dot(xij);
        if (vx < 0.0) {
          const double phi = h * vx / (r2 + c.av_phi2);
          const double pi_ij =
              (-c.av_alpha * 0.5 * (ci + P.c0[j]) * phi + c.av_beta * phi * phi) / (0.5 * (rhoi + rhoj));
          acc -= (mj * pi_ij) * gw;
        }
      }
      if constexpr ((Mask & kXsph) != 0)
        if (c.xsph_over_walls || !wall) xs -= (mj * wn * K::shape(q) / (0.5 * (rhoi + rhoj))) * vij;
      if constexpr ((Mask & kViscStress) != 0) {
        const double muj = neighbour_viscosity(mui, P.mu[j], wall);
        M sj = P.strain_rate[j] * (muj / (rhoj * rhoj));
        if constexpr ((Mask & kMorrisNoSlip) != 0)
          if (wall) sj = P.strain_rate[i] * (muj / (rhoj * rhoj));
        acc += mj * ((si + sj) * gw);
      }
    });
    P.a[i] = acc;
    if constexpr ((Mask & kDensityDiffusion) != 0) drho += c.ddt_2delta_h * ci * diff;
    if constexpr ((Mask & kContinuity) != 0) P.drho[i] = drho;
    if constexpr ((Mask & kXsph) != 0) P.xsph[i] = c.xsph_epsilon * xs;
  }
}

}  // namespace liqsph::testing
