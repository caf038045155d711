// The generalized wall of Adami, Hu & Adams 2012 (J. Comput. Phys. 231:7057): the dummy
// particles of adami.cpp (eq. 27's extrapolated pressure), and a no-slip velocity for the
// viscous terms, eqs. 22-23: the fluid's Shepard-smoothed velocity at the wall particle,
//   v~_w = sum_f v_f W_wf / sum_f W_wf,
// mirrored about the wall's own (fixed: zero) velocity, v_w = 2 v_wall - v~_w, so that the
// velocity interpolated across the wall surface vanishes there. A wall particle with no fluid
// in reach keeps the wall's velocity. Unlike Morris et al. 1997 (morris_no_slip.hpp) the
// mirror is a per-wall field, independent of the fluid particle it meets.
#include <cmath>

#include "core/boundary/treatments.hpp"
#include "core/kernels/kernels.hpp"

namespace liqsph {

namespace {

template <int D>
class GeneralizedAdami : public WallTreatment<D> {
 public:
  bool has_field_pass() const override { return true; }
  void field_pass(WallFieldContext<D>& c) const override { adami_wall_pressure<D>(c); }
  bool has_velocity_pass() const override { return true; }
  void velocity_pass(WallFieldContext<D>& c) const override {
    copy_fluid_viscous_velocity<D>(c);
    kernels::with_kernel<D>(c.kernel, [&](auto kernel) {
      using K = decltype(kernel);
      const ParticleSet<D>& P = *c.particles;
      auto& out = *c.viscous_velocity;
      const auto& walls = *c.walls;
      const double h = c.h, radius2 = std::pow(K::support() * h, 2), inv_h = 1.0 / h;
      const std::int64_t n = static_cast<std::int64_t>(walls.size());
#pragma omp parallel for schedule(static)
      for (std::int64_t k = 0; k < n; ++k) {
        const std::uint32_t w = walls[k];
        double sum_w = 0.0;
        Vec<D> sum_v = Vec<D>::Zero();
        c.grid->for_each_neighbour(P.x[w], radius2, P.x, [&](std::uint32_t j, const Vec<D>&, double r2) {
          if (P.kind[j] != ParticleKind::Fluid) return;
          const double W = K::shape(std::sqrt(r2) * inv_h);  // the norm cancels in the ratio
          sum_w += W;
          sum_v += W * P.v_eval[j];
        });
        const Vec<D> wall_velocity = P.v_eval[w];  // fixed walls: zero
        out[w] = sum_w > 0.0 ? Vec<D>(2.0 * wall_velocity - sum_v / sum_w) : wall_velocity;
      }
    });
  }
};

}  // namespace

template <int D>
std::unique_ptr<WallTreatment<D>> make_generalized_adami() {
  return std::make_unique<GeneralizedAdami<D>>();
}

template std::unique_ptr<WallTreatment<2>> make_generalized_adami<2>();
template std::unique_ptr<WallTreatment<3>> make_generalized_adami<3>();

}  // namespace liqsph
