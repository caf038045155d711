#pragma once
// What a case will cost before it runs (issue 10 §4): the scene is built (particles placed,
// forces evaluated once, no settling and no step) and measured: particles, the first step's
// bounds (Morris et al. 1997 eqs. 9-11) and what sets it, the steps to end_time, the state's
// memory. The wall time comes from a cost model calibrated on finished runs
// (core/studies/cost_model.hpp), keyed by `cost_key`.
#include <cstddef>
#include <string>
#include <vector>

#include "core/case_spec.hpp"
#include "core/sim/time_step_report.hpp"

namespace liqsph::studies {

struct SceneEstimate {
  int dimension = 2;
  std::string kernel;
  std::size_t fluid_particles = 0, wall_particles = 0;
  double smoothing_length = 0.0;           // m
  double dt = 0.0;                         // s: the first step (the fixed dt, or the least bound)
  StepLimit dt_limit = StepLimit::Fixed;   // what sets it
  TimeStepBounds bounds;                   // s; infinite where a bound does not apply
  double settling_time = 0.0;              // s of simulated settling before t = 0 (counted)
  std::string settling;                    // "none", "always", "auto: settles (at rest)", "auto: skipped (why)"
  double steps = 0.0;                      // (settling + end_time) / dt
  double particle_steps = 0.0;             // fluid particles x steps
  std::size_t state_bytes = 0;             // particle arrays, cell grid, reorder scratch
  std::vector<std::string> modules;        // the pipeline as compiled
  std::string cost_key;                    // "<dimension>d/<kernel>/<modules>"
  double build_seconds = 0.0;              // what building the scene took here
  std::vector<std::string> caveats;        // in words: why the real run may differ
};

// Throws what the Simulation's constructor throws for a case it cannot build.
SceneEstimate estimate_scene(const CaseSpec& spec);

// Fluid particles x steps without building the scene, for ordering a study's members
// (cheapest first) on every request: the fluid boxes' and disks' volume over spacing^D, and
// the fixed dt or the least of the acoustic CFL on c0, the force bound on |g| and the
// explicit viscous bound on the largest mu / rho0 a material allows (a Bingham cap).
double rough_particle_steps(const CaseSpec& spec);
// The first factor of it: the fluid boxes' and disks' volume over spacing^D.
double rough_fluid_particles(const CaseSpec& spec);

// "<dimension>d/<kernel>/<module,module,...>", with "/clusters" where the pair loop runs in
// SIMD lanes over cluster pairs (numerics.pair_loop; about 1.5x faster): runs with the same
// key do the same work per particle-step (the same kernel support, pair terms and loop).
std::string cost_key(int dimension, const std::string& kernel, const std::vector<std::string>& modules,
                     bool cluster_pair_loop);

}  // namespace liqsph::studies
