#pragma once
// States from real runs for the tests that hold a rewritten loop to the one it replaced
// (pair_symmetry_test.cpp, strain_symmetry_test.cpp): a shipped case stepped a while, then
// its velocities, densities, pressures, viscosities and strain rates stirred so that every
// term is far from zero.
#include <cmath>
#include <cstdint>
#include <string>

#include "core/sim/simulation.hpp"
#include "tests/validation/case_files.hpp"

namespace liqsph::testing {

// A shipped case with no snapshots and no settling (the stirring replaces the settled state)
inline CaseSpec bare_case(const std::string& file) {
  CaseSpec spec = load_case(file);
  spec.output.snapshot_times.clear();
  spec.initial_settling.reset();
  return spec;
}

// Deterministic stirring: values that vary from particle to particle.
inline double wobble(std::uint32_t i, int salt) { return std::sin(0.7 * i + 1.3 * salt); }

template <int D>
ParticleSet<D> stirred(const Simulation<D>& sim, double speed, double rho_spread) {
  ParticleSet<D> P = sim.particles();
  const std::size_t n = P.size();
  P.strain_rate.assign(n, Mat<D>::Zero());
  for (std::uint32_t i = 0; i < n; ++i) {
    if (P.kind[i] == ParticleKind::Fluid) {
      for (int d = 0; d < D; ++d) P.v_eval[i][d] += speed * wobble(i, d);
      P.rho_eval[i] *= 1.0 + rho_spread * wobble(i, 5);
      P.p[i] += 0.5 * P.B[i] * rho_spread * wobble(i, 6);
    }
    P.mu[i] = 1e-3 * (1.5 + wobble(i, 7));  // walls too: the loops must both ignore it
    for (int a = 0; a < D; ++a)
      for (int b = 0; b <= a; ++b) P.strain_rate[i](a, b) = P.strain_rate[i](b, a) = wobble(i, 10 + 3 * a + b);
  }
  return P;
}

}  // namespace liqsph::testing
