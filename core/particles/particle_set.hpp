#pragma once
// Structure-of-arrays particle storage. One array per quantity, each indexed by the
// particle's current slot; slots are permuted by cell from time to time (reorder()) so
// that neighbours sit close in memory. `id` keeps each particle's original index.
#include <cstdint>
#include <numeric>
#include <vector>

#include "core/vec.hpp"

namespace liqsph {

enum class ParticleKind : std::uint8_t { Fluid = 0, Wall = 1 };

template <int D>
struct ParticleSet {
  using V = Vec<D>;
  using M = Mat<D>;

  // state integrated in time
  std::vector<V> x, v, disp;      // position, velocity (half-step inside a step), displacement
  std::vector<double> rho;        // density (half-step inside a step)
  // state at which forces are evaluated (predicted full-step values)
  std::vector<V> v_eval;
  std::vector<double> rho_eval;
  // rates and derived quantities
  std::vector<V> a, xsph;         // acceleration, XSPH velocity correction (eq. 4.1)
  std::vector<double> drho, p;    // density rate, pressure
  std::vector<M> strain_rate;     // e^{ab} (eq. 3.16); sized only when a module needs it
  // constants per particle
  std::vector<double> m, rho0, B, gamma, c0, mu;  // mass, EOS (eq. 3.23), viscosity
  std::vector<V> wall_normal;     // walls: unit surface normal into the fluid
  std::vector<double> wall_depth; // walls: distance behind the surface, m
  std::vector<ParticleKind> kind;
  std::vector<std::int32_t> id, material;

  std::size_t size() const { return x.size(); }

  void resize(std::size_t n) {
    for (auto* f : {&x, &v, &disp, &v_eval, &a, &xsph, &wall_normal}) f->assign(n, V::Zero());
    for (auto* f : {&rho, &rho_eval, &drho, &p, &m, &rho0, &B, &gamma, &c0, &mu, &wall_depth}) f->assign(n, 0.0);
    kind.assign(n, ParticleKind::Fluid);
    id.resize(n);
    std::iota(id.begin(), id.end(), 0);
    material.assign(n, 0);
  }

  // Applies new[i] = old[order[i]] to every array, through one scratch buffer per
  // element type, so that the step loop stops allocating once the buffers have grown.
  void reorder(const std::vector<std::uint32_t>& order) {
    permute(x, order); permute(v, order); permute(disp, order); permute(v_eval, order);
    permute(a, order); permute(xsph, order); permute(wall_normal, order); permute(wall_depth, order);
    permute(rho, order); permute(rho_eval, order); permute(drho, order); permute(p, order);
    permute(m, order); permute(rho0, order); permute(B, order); permute(gamma, order);
    permute(c0, order); permute(mu, order);
    permute(kind, order); permute(id, order); permute(material, order);
    if (!strain_rate.empty()) permute(strain_rate, order);
  }

 private:
  template <class T>
  static void permute(std::vector<T>& f, const std::vector<std::uint32_t>& order) {
    // One scratch vector per element type; swapping keeps both buffers allocated.
    thread_local std::vector<T> tmp;
    tmp.resize(f.size());
    for (std::size_t i = 0; i < f.size(); ++i) tmp[i] = f[order[i]];
    f.swap(tmp);
  }
};

}  // namespace liqsph
