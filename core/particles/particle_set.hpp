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
  std::vector<double> shear_rate; // gamma-dot = sqrt(1/2 e:e) (eq. 3.26); sized with strain_rate
  // history carried by each particle (sized only when the recovery-of-rigidity module runs)
  std::vector<M> strain;          // accumulated strain tensor eps^{ab} = integral of e^{ab} dt (eq. 4.3)
  // the positions the pair lists were formed from, at their epoch's first step (sized only
  // with a list skin: core/physics/cluster_pairs.hpp, PairListEpoch)
  std::vector<V> x_list;
  // constants per particle
  std::vector<double> m, rho0, B, gamma, c0;  // mass, EOS (eq. 3.23)
  std::vector<double> mu;         // dynamic viscosity; the rheology module updates it every step
  std::vector<double> yield_stress;  // tau_min, Pa; sized only for models with a yield stress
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

  // Visits every per-particle array as f(name, array), in a fixed order. Everything that
  // must follow a particle (reorder) or survive a restart (checkpoints) goes through here,
  // so a new array is added in one place. Arrays a case does not use are empty.
  template <class F>
  void for_each_array(F&& f) {
    f("x", x); f("v", v); f("disp", disp); f("rho", rho); f("v_eval", v_eval);
    f("rho_eval", rho_eval); f("a", a); f("xsph", xsph); f("drho", drho); f("p", p);
    f("strain_rate", strain_rate); f("shear_rate", shear_rate); f("strain", strain);
    f("x_list", x_list);
    f("m", m); f("rho0", rho0); f("B", B); f("gamma", gamma); f("c0", c0); f("mu", mu);
    f("yield_stress", yield_stress);
    f("wall_normal", wall_normal); f("wall_depth", wall_depth); f("kind", kind); f("id", id);
    f("material", material);
  }

  // Applies new[i] = old[order[i]] to every array, through one scratch buffer per
  // element type, so that the step loop stops allocating once the buffers have grown.
  void reorder(const std::vector<std::uint32_t>& order) {
    for_each_array([&](const char*, auto& f) {
      if (!f.empty()) permute(f, order);
    });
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
