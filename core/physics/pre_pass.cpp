#include "core/physics/pre_pass.hpp"

#include <cmath>

#include "core/kernels/kernels.hpp"
#include "core/boundary/morris_no_slip.hpp"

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

template <int D>
void strain_rate(PrePassContext<D>& c) {
  kernels::with_kernel<D>(c.kernel, [&](auto kernel) {
    using K = decltype(kernel);
    using M = Mat<D>;
    ParticleSet<D>& P = *c.particles;
    const auto& targets = *c.strained;
    const double h = c.h, radius2 = std::pow(K::support() * h, 2);
    const double inv_h = 1.0 / h, wn = K::norm(h);
    [[maybe_unused]] const double gn = wn * inv_h;
    const std::int64_t n = static_cast<std::int64_t>(targets.size());
#pragma omp parallel for schedule(static)
    for (std::int64_t k = 0; k < n; ++k) {
      const std::uint32_t i = targets[k];
      const Vec<D>* vel = c.viscous_velocity ? c.viscous_velocity : P.v_eval.data();
      const Vec<D> vi = vel[i];
      M grad = M::Zero();
      c.grid->for_each_neighbour(P.x[i], radius2, P.x, [&](std::uint32_t j, const Vec<D>& xij, double r2) {
        if (j == i) return;
        const double r = std::sqrt(r2);
        const Vec<D> gw = xij * (gn * K::dshape(r * inv_h) / r);
        double beta = 1.0;
        if (c.wall_extrapolation && P.kind[j] == ParticleKind::Wall)
          beta = no_slip_beta<D>(P.wall_normal[j], P.wall_depth[j], xij, c.beta_max);
        grad.noalias() += (beta * P.m[j] * (vel[j] - vi)) * gw.transpose();
      });
      grad /= P.rho_eval[i];
      P.strain_rate[i] = grad + grad.transpose() - (2.0 / 3.0) * grad.trace() * M::Identity();
      if (!P.shear_rate.empty()) P.shear_rate[i] = std::sqrt(0.5 * P.strain_rate[i].squaredNorm());  // eq. 3.26
    }
  });
}

template void summation_density<2>(PrePassContext<2>&);
template void summation_density<3>(PrePassContext<3>&);
template void strain_rate<2>(PrePassContext<2>&);
template void strain_rate<3>(PrePassContext<3>&);

}  // namespace liqsph
