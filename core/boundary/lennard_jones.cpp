#include "core/boundary/lennard_jones.hpp"

#include <algorithm>
#include <cmath>

#include "core/parallel_loops.hpp"

namespace liqsph {

namespace {
double ipow(double x, int n) {
  double r = 1.0;
  for (; n > 0; --n) r *= x;
  return r;
}

// Eq. 3.27's force per unit mass on a fluid particle at x_ij from a wall particle, r2 = |x_ij|^2
// within the cut-off r0.
template <int D>
Vec<D> lennard_jones(const LennardJonesSpec& lj, const Vec<D>& xij, double r2) {
  const double s = lj.cutoff / std::sqrt(r2);
  return (lj.strength * (ipow(s, lj.n1) - ipow(s, lj.n2)) / r2) * xij;
}
}  // namespace

template <int D>
WallCrossing wall_pass(WallPassContext<D>& c) {
  ParticleSet<D>& P = *c.particles;
  const WallSet<D>& W = *c.walls;
  const auto& fluid = *c.fluid;
  const bool has_lj = c.lj.has_value();
  const double r0 = has_lj ? c.lj->cutoff : 0.0;
  const double reach = std::max(r0, kWallPassReach * c.spacing);
  const double reach2 = reach * reach, r02 = r0 * r0;
  const double half2 = 0.25 * c.spacing * c.spacing;
  long crossings = 0;
  std::int32_t first = -1;
  const std::int64_t n = static_cast<std::int64_t>(fluid.size());

  // with near_wall, most particles are skipped and the loop is light (core/parallel_loops.hpp)
#pragma omp parallel for schedule(static) if (!c.near_wall || n >= kLightLoopMinParallel) reduction(+ : crossings)
  for (std::int64_t k = 0; k < n; ++k) {
    const std::uint32_t i = fluid[k];
    if (c.near_wall && !c.near_wall[i]) continue;
    Vec<D> f = Vec<D>::Zero();
    double nearest2 = reach2;
    std::int64_t nearest = -1;
    W.grid.for_each_neighbour(P.x[i], reach2, W.x, [&](std::uint32_t j, const Vec<D>& xij, double r2) {
      if (r2 < nearest2) { nearest2 = r2; nearest = j; }
      if (has_lj && r2 <= r02 && r2 > 0.0) f += lennard_jones<D>(*c.lj, xij, r2);
    });
    if (has_lj) P.a[i] += f;
    if (nearest >= 0) {
      const Vec<D> d = P.x[i] - W.x[nearest];
      const double along = d.dot(W.normal[nearest]);
      const double across2 = d.squaredNorm() - along * along;
      if (along < 0.0 && across2 < half2) {
        ++crossings;
#pragma omp critical(liqsph_wall_crossing)
        if (first < 0) first = P.id[i];
      }
    }
  }
  return {first, crossings};
}

template <int D>
Vec<D> lennard_jones_body_force(const WallPassContext<D>& c, std::int32_t body) {
  Vec<D> total = Vec<D>::Zero();
  if (!c.lj) return total;
  const ParticleSet<D>& P = *c.particles;
  const WallSet<D>& W = *c.walls;
  const double r0 = c.lj->cutoff, r02 = r0 * r0;
  const double reach2 = std::pow(std::max(r0, kWallPassReach * c.spacing), 2);
  for (const std::uint32_t i : *c.fluid) {
    Vec<D> f = Vec<D>::Zero();
    W.grid.for_each_neighbour(P.x[i], reach2, W.x, [&](std::uint32_t j, const Vec<D>& xij, double r2) {
      if (W.body[j] == body && r2 <= r02 && r2 > 0.0) f += lennard_jones<D>(*c.lj, xij, r2);
    });
    total += P.m[i] * f;
  }
  return total;
}

template WallCrossing wall_pass<2>(WallPassContext<2>&);
template Vec<2> lennard_jones_body_force<2>(const WallPassContext<2>&, std::int32_t);
template Vec<3> lennard_jones_body_force<3>(const WallPassContext<3>&, std::int32_t);
template WallCrossing wall_pass<3>(WallPassContext<3>&);

}  // namespace liqsph
