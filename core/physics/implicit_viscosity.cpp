// Implicit Morris viscosity: assembly of M + dt L and its Jacobi-preconditioned CG solve
// (see implicit_viscosity.hpp for the equations and the papers).
#include "core/physics/implicit_viscosity.hpp"

#include <algorithm>
#include <cmath>

#include "core/kernels/kernels.hpp"
#include "core/boundary/morris_no_slip.hpp"
#include "core/physics/pair_viscosity.hpp"

namespace liqsph {

template <int D>
void ImplicitViscosity<D>::assemble(const ImplicitViscosityContext<D>& c, double dt) {
  kernels::with_kernel<D>(c.kernel, [&](auto kernel) {
    using K = decltype(kernel);
    using V = Vec<D>;
    using Range = typename CellGrid<D>::Range;
    ParticleSet<D>& P = *c.particles;
    const auto& fluid = *c.fluid;
    const std::int64_t n = static_cast<std::int64_t>(fluid.size());
    const double h = c.h, radius2 = std::pow(K::support() * h, 2), inv_h = 1.0 / h;
    const double gn = K::norm(h) * inv_h;
    const std::uint32_t* sorted = c.grid->sorted().data();

    unknown_of_slot_.assign(P.size(), -1);
    for (std::int64_t k = 0; k < n; ++k) unknown_of_slot_[fluid[k]] = static_cast<std::int32_t>(k);
    row_.assign(static_cast<std::size_t>(n) + 1, 0);
    diag_.resize(static_cast<std::size_t>(n));
    b_.resize(static_cast<std::size_t>(n));

    // Visits every neighbour j of fluid particle i with dt K_ij and beta (the pair loop's
    // traversal, so the periodic images are the same).
    auto for_each_pair = [&](std::uint32_t i, auto&& f) {
      const V xi = P.x[i];
      const double rhoi = P.rho_eval[i], mi = P.m[i], mui = P.mu[i];
      Range ranges[CellGrid<D>::kMaxRanges];
      const int nr = c.grid->neighbour_ranges(xi, ranges);
      for (int rr = 0; rr < nr; ++rr) {
        const V origin = xi - ranges[rr].shift;
        for (std::uint32_t kk = ranges[rr].begin; kk < ranges[rr].end; ++kk) {
          const std::uint32_t j = sorted[kk];
          const V xij = origin - P.x[j];
          const double r2 = xij.squaredNorm();
          if (r2 >= radius2 || j == i) continue;
          const double r = std::sqrt(r2);
          // -x_ij . grad W = -r dW/dr >= 0
          const double xgw = -r * gn * K::dshape(r * inv_h);
          const bool wall = P.kind[j] == ParticleKind::Wall;
          const double mu_pair = morris_pair_viscosity(mui, neighbour_viscosity(mui, P.mu[j], wall), c.harmonic_mean);
          // products in a fixed pairing so that K_ij == K_ji bit for bit
          const double kij = dt * (mi * P.m[j]) * mu_pair * xgw / ((rhoi * P.rho_eval[j]) * (r2 + c.eta2));
          double beta = 1.0;
          if (wall && c.no_slip_extrapolation) beta = no_slip_beta<D>(P.wall_normal[j], P.wall_depth[j], xij, c.beta_max);
          f(j, wall, kij, beta);
        }
      }
    };

#pragma omp parallel for schedule(static)
    for (std::int64_t k = 0; k < n; ++k) {
      std::int64_t count = 0;
      for_each_pair(fluid[k], [&](std::uint32_t, bool wall, double, double) { count += wall ? 0 : 1; });
      row_[static_cast<std::size_t>(k) + 1] = count;
    }
    for (std::int64_t k = 0; k < n; ++k) row_[k + 1] += row_[k];
    col_.resize(static_cast<std::size_t>(row_[n]));
    off_.resize(static_cast<std::size_t>(row_[n]));

#pragma omp parallel for schedule(static)
    for (std::int64_t k = 0; k < n; ++k) {
      const std::uint32_t i = fluid[k];
      std::int64_t at = row_[k];
      double d = P.m[i];
      V b = P.m[i] * P.v[i];
      for_each_pair(i, [&](std::uint32_t j, bool wall, double kij, double beta) {
        if (wall) {
          // v_i - v_B = beta (v_i - v_w): beta K on the diagonal, beta K v_w on the right
          d += beta * kij;
          b += (beta * kij) * P.v[j];
        } else {
          d += kij;
          col_[static_cast<std::size_t>(at)] = static_cast<std::uint32_t>(unknown_of_slot_[j]);
          off_[static_cast<std::size_t>(at)] = kij;
          ++at;
        }
      });
      diag_[static_cast<std::size_t>(k)] = d;
      b_[static_cast<std::size_t>(k)] = b;
    }
  });
}

template <int D>
void ImplicitViscosity<D>::solve(const ImplicitViscosityContext<D>& c, double dt) {
  using V = Vec<D>;
  ParticleSet<D>& P = *c.particles;
  const auto& fluid = *c.fluid;
  const std::int64_t n = static_cast<std::int64_t>(fluid.size());
  if (n == 0) return;
  assemble(c, dt);
  x_.resize(static_cast<std::size_t>(n));
  r_.resize(x_.size());
  z_.resize(x_.size());
  p_.resize(x_.size());
  q_.resize(x_.size());
  const std::int64_t* row = row_.data();
  const std::uint32_t* col = col_.data();
  const double* off = off_.data();
  const double* diag = diag_.data();
  V* x = x_.data();
  V* r = r_.data();
  V* z = z_.data();
  V* p = p_.data();
  V* q = q_.data();
  const V* b = b_.data();

  // y = A v: the diagonal minus dt K_ij on the fluid neighbours
  auto apply = [&](const V* v, V* y) {
#pragma omp parallel for schedule(static)
    for (std::int64_t k = 0; k < n; ++k) {
      V s = diag[k] * v[k];
      for (std::int64_t e = row[k]; e < row[k + 1]; ++e) s -= off[e] * v[col[e]];
      y[k] = s;
    }
  };
  // per-component dot products
  auto dot = [&](const V* u, const V* w) {
    double out[D] = {};
#pragma omp parallel for schedule(static) reduction(+ : out[:D])
    for (std::int64_t k = 0; k < n; ++k)
      for (int d = 0; d < D; ++d) out[d] += u[k][d] * w[k][d];
    V res;
    for (int d = 0; d < D; ++d) res[d] = out[d];
    return res;
  };

  // warm start from the previous velocity, x0 = v^n = v* - dt a^n (Weiler et al. 2018 and
  // SPlisHSPlasH warm-start from the last solution): near a steady or arrested state it is
  // the answer to O(dt^2), where v* is off by the whole dt a^n that the viscosity cancels
#pragma omp parallel for schedule(static)
  for (std::int64_t k = 0; k < n; ++k) {
    const std::uint32_t i = fluid[k];
    x[k] = c.warm_start_previous ? Vec<D>(P.v[i] - dt * P.a[i]) : P.v[i];
  }
  apply(x, q);
#pragma omp parallel for schedule(static)
  for (std::int64_t k = 0; k < n; ++k) {
    r[k] = b[k] - q[k];
    z[k] = r[k] / diag[k];
    p[k] = z[k];
  }
  const double bnorm = std::sqrt(dot(b, b).sum());
  if (bnorm == 0.0) {  // A is SPD: b = 0 has the solution 0 (fluid at rest between still walls)
#pragma omp parallel for schedule(static)
    for (std::int64_t k = 0; k < n; ++k) x[k] = V::Zero(), r[k] = V::Zero(), z[k] = V::Zero();
  }
  const double goal = c.tolerance * bnorm;
  V rr = dot(r, r);
  V rz = dot(r, z);
  long it = 0;
  // A component whose residual already meets the goal is frozen (alpha = 0): with a
  // velocity that is zero along an axis its CG would otherwise divide 0 by 0.
  auto active = [&](int d) { return std::sqrt(rr[d]) > goal / std::sqrt(double(D)) && rz[d] > 0.0; };
  auto converged = [&] { return std::sqrt(rr.sum()) <= goal; };
  while (!converged() && it < c.max_iterations) {
    ++it;
    apply(p, q);
    const V pq = dot(p, q);
    V alpha = V::Zero();
    for (int d = 0; d < D; ++d) alpha[d] = active(d) && pq[d] > 0.0 ? rz[d] / pq[d] : 0.0;
#pragma omp parallel for schedule(static)
    for (std::int64_t k = 0; k < n; ++k) {
      x[k] += alpha.cwiseProduct(p[k]);
      r[k] -= alpha.cwiseProduct(q[k]);
      z[k] = r[k] / diag[k];
    }
    const V rz_new = dot(r, z);
    rr = dot(r, r);
    V beta = V::Zero();
    for (int d = 0; d < D; ++d) beta[d] = rz[d] > 0.0 ? rz_new[d] / rz[d] : 0.0;
    rz = rz_new;
#pragma omp parallel for schedule(static)
    for (std::int64_t k = 0; k < n; ++k) p[k] = z[k] + beta.cwiseProduct(p[k]);
  }

#pragma omp parallel for schedule(static)
  for (std::int64_t k = 0; k < n; ++k) P.v[fluid[k]] = x[k];
  ++stats_.solves;
  stats_.iterations += it;
  stats_.last_iterations = it;
  stats_.max_iterations = std::max(stats_.max_iterations, it);
  if (!converged()) ++stats_.unconverged;
  stats_.last_residual = bnorm > 0 ? std::sqrt(rr.sum()) / bnorm : 0.0;
}

template class ImplicitViscosity<2>;
template class ImplicitViscosity<3>;

}  // namespace liqsph
