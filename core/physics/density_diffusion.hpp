#pragma once
// delta-SPH density diffusion, the per-pair part of the fused pair loop (pair_terms.hpp,
// which describes the forms and their sources), kept apart so that another loop over
// pairs can share it.
#include <algorithm>
#include <cmath>

namespace liqsph {

// What psi_ij needs of particle i, set once per i.
class DiffusionAtParticle {
 public:
  // Fourtakas: rho^H_j|i = rho0 (u_i + k g.x_ij)^e, u_i = (rho_i/rho0)^(gamma-1),
  // k = -(gamma-1)/c0^2, e = 1/(gamma-1); gamma = 1 (e = 0 flags it): rho_i exp(-g.x_ij/c0^2).
  // Molteni has no hydrostatic part.
  DiffusionAtParticle(bool fourtakas, double rhoi, double rho0, double gamma, double c0)
      : fourtakas_(fourtakas), rhoi_(rhoi), rho0_(rho0) {
    if (!fourtakas) return;
    const double gm1 = gamma - 1.0;
    k_ = -(gm1 != 0.0 ? gm1 : 1.0) / (c0 * c0);
    if (gm1 != 0.0) {
      u_ = std::pow(rhoi / rho0, gm1);
      e_ = 1.0 / gm1;
    }
  }
  // psi_ij for a fluid neighbour j with density rhoj; gx = g.x_ij (Fourtakas only)
  double psi(double rhoj, double gx) const {
    if (!fourtakas_) return rhoi_ - rhoj;
    const double rho_h = e_ != 0.0 ? rho0_ * std::pow(std::max(0.0, u_ + k_ * gx), e_) : rhoi_ * std::exp(k_ * gx);
    return rho_h - rhoj;  // rho^H_j|i - rho_j, on the Tait hydrostatic profile through i
  }

 private:
  bool fourtakas_;
  double rhoi_, rho0_, u_ = 0.0, k_ = 0.0, e_ = 0.0;
};

}  // namespace liqsph
