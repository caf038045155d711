// The no-slip velocity that a wall particle shows the viscous terms, mirrored about the
// wall's own velocity from the fluid's Shepard-smoothed velocity at a sample point: the
// wall particle itself (Adami, Hu & Adams 2012, eqs. 22-23: v~ = sum_f v_f W / sum_f W,
// all of it mirrored), or its ghost node (English et al. 2022: volume-weighted, the
// tangential part mirrored and the normal part the wall's own). A wall particle with no fluid
// in reach keeps the wall's velocity.
#include <cmath>

#include "core/boundary/wall_treatment.hpp"
#include "core/kernels/kernels.hpp"

namespace liqsph {

template <int D>
void mirrored_wall_velocity(WallFieldContext<D>& c, MirrorRule rule) {
  copy_fluid_viscous_velocity<D>(c);
  kernels::with_kernel<D>(c.kernel, [&](auto kernel) {
    using K = decltype(kernel);
    const ParticleSet<D>& P = *c.particles;
    auto& out = *c.viscous_velocity;
    const auto& walls = *c.walls;
    const double h = c.h, radius2 = std::pow(K::support() * h, 2), inv_h = 1.0 / h;
    const bool ghost = rule == MirrorRule::TangentialAtGhostNode;
    const std::int64_t n = static_cast<std::int64_t>(walls.size());
#pragma omp parallel for schedule(static)
    for (std::int64_t k = 0; k < n; ++k) {
      const std::uint32_t b = walls[k];
      const Vec<D> at = ghost ? ghost_node<D>(P, b) : P.x[b];
      double sum_w = 0.0;
      Vec<D> sum_v = Vec<D>::Zero();
      c.grid->for_each_neighbour(at, radius2, P.x, [&](std::uint32_t j, const Vec<D>&, double r2) {
        if (P.kind[j] != ParticleKind::Fluid) return;
        // the kernel's norm cancels in the ratio
        const double W = K::shape(std::sqrt(r2) * inv_h) * (ghost ? P.m[j] / P.rho_eval[j] : 1.0);
        sum_w += W;
        sum_v += W * P.v_eval[j];
      });
      const Vec<D> wall_velocity = P.v_eval[b];  // fixed walls: zero
      if (!(sum_w > 0.0)) {
        out[b] = wall_velocity;
        continue;
      }
      const Vec<D> mirror = 2.0 * wall_velocity - sum_v / sum_w;
      if (!ghost) {
        out[b] = mirror;
        continue;
      }
      const Vec<D>& nb = P.wall_normal[b];
      out[b] = mirror - mirror.dot(nb) * nb + wall_velocity.dot(nb) * nb;
    }
  });
}

template void mirrored_wall_velocity<2>(WallFieldContext<2>&, MirrorRule);
template void mirrored_wall_velocity<3>(WallFieldContext<3>&, MirrorRule);

}  // namespace liqsph
