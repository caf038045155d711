// The modified dynamic boundary condition, mDBC (English, Dominguez, Vacondio, Crespo,
// Stansby, Lind, Chiapponi & Gomez-Gesteira 2022, Comput. Part. Mech. 9:911), as DualSPHysics
// has it: each wall particle b takes its density from a ghost node mirrored across the wall
// surface into the fluid, x_g = x_b + 2 d_b n_b (d_b its depth behind the surface, n_b the
// normal into the fluid). At the ghost node a first-order corrected interpolation over the
// fluid (Liu & Liu 2006) solves, with V_j = m_j / rho_j and grad W = grad_g W(x_g - x_j),
//   [ sum V_j W_gj          sum V_j (x_j - x_g)^T W_gj         ] [ rho_g      ]   [ sum m_j W_gj      ]
//   [ sum V_j grad W_gj     sum V_j grad W_gj (x_j - x_g)^T    ] [ grad rho_g ] = [ sum m_j grad W_gj ]
// and the density is extrapolated back, rho_b = rho_g + (x_b - x_g) . grad rho_g. Where the
// system is ill-conditioned (|det| < 1e-3, DualSPHysics's limit: a ghost with few fluid
// neighbours) the Shepard value rho_g = sum m_j W / sum V_j W is used without a gradient, and
// a ghost with no fluid at all leaves rho0. The pressure follows from the Tait EOS and the
// mass from m_b = rho_b V_b, as for adami.cpp's walls; rho_b is kept >= rho0 (p >= 0), the
// same choice as there, so that a wall under a free surface does not pull on it (English et
// al. leave it unclamped).
// No-slip (the paper's section 2.4, DualSPHysics's SlipMode "no-slip"): the viscous terms see
// the tangential part of the velocity mirrored about the ghost node's, v_b = P_t (2 v_wall -
// v_g), v_g the Shepard-smoothed fluid velocity at the ghost; the normal part stays the
// wall's own, so the wall is impermeable by its pressure alone.
#include <cmath>

#include <Eigen/Dense>

#include "core/boundary/wall_treatment.hpp"
#include "core/kernels/kernels.hpp"

namespace liqsph {

namespace {

constexpr double kDeterminantLimit = 1e-3;  // DualSPHysics's MdbcCorrection determlimit

template <int D>
class Mdbc : public WallTreatment<D> {
 public:
  bool has_field_pass() const override { return true; }
  void field_pass(WallFieldContext<D>& c) const override {
    kernels::with_kernel<D>(c.kernel, [&](auto kernel) {
      using K = decltype(kernel);
      using A = Eigen::Matrix<double, D + 1, D + 1>;
      using B = Eigen::Matrix<double, D + 1, 1>;
      ParticleSet<D>& P = *c.particles;
      const auto& walls = *c.walls;
      const double h = c.h, radius2 = std::pow(K::support() * h, 2), inv_h = 1.0 / h;
      const double wn = K::norm(h), gn = wn * inv_h;
      const double volume = c.wall_volume;
      const std::int64_t n = static_cast<std::int64_t>(walls.size());
#pragma omp parallel for schedule(static)
      for (std::int64_t k = 0; k < n; ++k) {
        const std::uint32_t b = walls[k];
        const Vec<D> xg = ghost_node<D>(P, b);
        A a = A::Zero();
        B rhs = B::Zero();
        c.grid->for_each_neighbour(xg, radius2, P.x, [&](std::uint32_t j, const Vec<D>& xgj, double r2) {
          if (P.kind[j] != ParticleKind::Fluid) return;
          const double r = std::sqrt(r2), q = r * inv_h;
          const double W = wn * K::shape(q);
          // grad_g W(x_g - x_j) = (x_g - x_j)/r dW/dr; zero at r = 0
          const Vec<D> gw = r > 0.0 ? Vec<D>(xgj * (gn * K::dshape(q) / r)) : Vec<D>::Zero();
          const double Vj = P.m[j] / P.rho_eval[j];
          const Vec<D> d = -xgj;  // x_j - x_g
          a(0, 0) += Vj * W;
          for (int e = 0; e < D; ++e) {
            a(0, 1 + e) += Vj * d[e] * W;
            a(1 + e, 0) += Vj * gw[e];
            for (int f = 0; f < D; ++f) a(1 + e, 1 + f) += Vj * gw[e] * d[f];
            rhs(1 + e) += P.m[j] * gw[e];
          }
          rhs(0) += P.m[j] * W;
        });
        double rho = P.rho0[b];
        if (std::abs(a.determinant()) >= kDeterminantLimit) {
          const B sol = a.partialPivLu().solve(rhs);  // (rho_g, grad rho_g)
          rho = sol(0);
          for (int e = 0; e < D; ++e) rho += (P.x[b][e] - xg[e]) * sol(1 + e);
        } else if (a(0, 0) > 0.0) {
          rho = rhs(0) / a(0, 0);  // Shepard at the ghost
        }
        if (!std::isfinite(rho)) rho = P.rho0[b];
        set_wall_density<D>(P, b, rho, volume);
      }
    });
  }

  bool has_velocity_pass() const override { return true; }
  void velocity_pass(WallFieldContext<D>& c) const override {
    mirrored_wall_velocity<D>(c, MirrorRule::TangentialAtGhostNode);
  }
};

}  // namespace

template <int D>
std::unique_ptr<WallTreatment<D>> make_mdbc() {
  return std::make_unique<Mdbc<D>>();
}

template std::unique_ptr<WallTreatment<2>> make_mdbc<2>();
template std::unique_ptr<WallTreatment<3>> make_mdbc<3>();

}  // namespace liqsph
