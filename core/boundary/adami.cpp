// The dummy-particle wall of Adami, Hu & Adams 2012 (J. Comput. Phys. 231:7057), eq. 27 for
// fixed walls: each wall particle's pressure is extrapolated from the fluid around it,
//   p_w = ( sum_f p_f W_wf + g . sum_f rho_f (x_w - x_f) W_wf ) / sum_f W_wf,
// clamped at 0 so that walls do not pull on a free surface; rho_w follows from the Tait EOS
// so that the p_w/rho_w^2 of the pressure term is consistent, and the mass from the wall's
// fixed volume, m_w = rho_w V_w (Adami et al. 2012 weigh a wall particle by V_w): with
// m_w = rho0 V_w a floor under a water depth H would carry the volume V_w rho0/rho_w, and push
// the fluid rows above it by a fraction g H / c0^2 of p/(rho h), about 0.27 g in a tank at
// c0 = 10 sqrt(g H) (bench/RESULTS.md, still water at rest). Walls with no fluid within reach
// keep p = 0, rho = rho0, m = rho0 V_w. With base shaking g is g - a(t), as eq. 27 has it
// for an accelerating wall. The velocity is left to physics.walls.no_slip.
#include <algorithm>
#include <cmath>

#include "core/boundary/wall_treatment.hpp"
#include "core/parallel_loops.hpp"
#include "core/kernels/kernels.hpp"
#include "core/physics/tait.hpp"

namespace liqsph {

template <int D>
void set_wall_density(ParticleSet<D>& P, std::uint32_t w, double rho, double volume) {
  const double r = std::max(rho, P.rho0[w]);  // p >= 0
  P.rho_eval[w] = r;
  P.p[w] = tait_pressure(r, P.rho0[w], P.B[w], P.gamma[w]);
  P.m[w] = r * volume;
}

template <int D>
void adami_wall_pressure(WallFieldContext<D>& c) {
  kernels::with_kernel<D>(c.kernel, [&](auto kernel) {
    using K = decltype(kernel);
    ParticleSet<D>& P = *c.particles;
    const auto& walls = *c.walls;
    const double h = c.h, radius2 = std::pow(K::support() * h, 2);
    const double inv_h = 1.0 / h, wn = K::norm(h);
    // A copy local to this lambda: clang 14 refuses a reference to the enclosing function's
    // parameter from the lambda inside the OpenMP region (the fuzzing build, deploy/fuzz.sh).
    const Vec<D> g = c.gravity;
    const double volume = c.wall_volume;
    const std::int64_t n = static_cast<std::int64_t>(walls.size());
    const std::uint32_t* sorted = c.grid->sorted().data();
    // Dynamic: a wall particle with no fluid within reach costs a few skipped runs, one
    // under the fluid a full sum, and a static split gave one thread 1.7 times the other's
    // share on the dam break (perf, 2 threads). Each wall's sum is its own: the same bits.
#pragma omp parallel for schedule(dynamic, 64)
    for (std::int64_t k = 0; k < n; ++k) {
      const std::uint32_t w = walls[k];
      double sum_w = 0.0, sum_p = 0.0, sum_g = 0.0;
      // The runs of the grid in reach, in for_each_neighbour's order; where the grid counts
      // the walls (CellGrid::marked_before), a run of walls only is skipped unread (issue
      // 15: most of a wall's runs lie inside the wall), which leaves the sums' order as is.
      typename CellGrid<D>::Range ranges[CellGrid<D>::kMaxRanges];
      const int nr = c.grid->neighbour_ranges(P.x[w], ranges);
      for (int rr = 0; rr < nr; ++rr) {
        const auto& run = ranges[rr];
        if (!c.grid->may_hold_unmarked(run.begin, run.end)) continue;
        const Vec<D> origin = P.x[w] - run.shift;
        for (std::uint32_t kk = run.begin; kk < run.end; ++kk) {
          const std::uint32_t j = sorted[kk];
          if (P.kind[j] != ParticleKind::Fluid) continue;
          const Vec<D> xwj = origin - P.x[j];
          const double r2 = xwj.squaredNorm();
          if (r2 >= radius2) continue;
          const double W = wn * K::shape(std::sqrt(r2) * inv_h);
          sum_w += W;
          sum_p += P.p[j] * W;
          sum_g += P.rho_eval[j] * g.dot(xwj) * W;
        }
      }
      const double p = sum_w > 0.0 ? std::max(0.0, (sum_p + sum_g) / sum_w) : 0.0;
      P.p[w] = p;
      P.rho_eval[w] = tait_density(P.rho0[w], P.B[w], P.gamma[w], p);
      P.m[w] = P.rho_eval[w] * volume;
    }
  });
}

template <int D>
void copy_fluid_viscous_velocity(WallFieldContext<D>& c) {
  auto& out = *c.viscous_velocity;
  const auto& fluid = *c.fluid;
  const auto& v = c.particles->v_eval;
  const std::int64_t n = static_cast<std::int64_t>(fluid.size());
#pragma omp parallel for schedule(static) if (n >= kLightLoopMinParallel)
  for (std::int64_t k = 0; k < n; ++k) out[fluid[k]] = v[fluid[k]];
}

namespace {
template <int D>
class Adami : public WallTreatment<D> {
 public:
  bool has_field_pass() const override { return true; }
  void field_pass(WallFieldContext<D>& c) const override { adami_wall_pressure<D>(c); }
};
}  // namespace

template <int D>
std::unique_ptr<WallTreatment<D>> make_adami() {
  return std::make_unique<Adami<D>>();
}

#define LIQSPH_ADAMI(D)                                                                              \
  template void set_wall_density<D>(ParticleSet<D>&, std::uint32_t, double, double);                 \
  template void adami_wall_pressure<D>(WallFieldContext<D>&);                                        \
  template void copy_fluid_viscous_velocity<D>(WallFieldContext<D>&);                                \
  template std::unique_ptr<WallTreatment<D>> make_adami<D>();
LIQSPH_ADAMI(2)
LIQSPH_ADAMI(3)
#undef LIQSPH_ADAMI

}  // namespace liqsph
