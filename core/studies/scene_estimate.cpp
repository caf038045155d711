#include "core/studies/scene_estimate.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/kernels/kernels.hpp"
#include "core/sim/simulation.hpp"
#include "core/rheology/rheology.hpp"

namespace liqsph::studies {

std::string cost_key(int dimension, const std::string& kernel, const std::vector<std::string>& modules,
                     bool cluster_pair_loop) {
  std::string key = std::to_string(dimension) + "d/" + kernel + "/";
  for (std::size_t k = 0; k < modules.size(); ++k) key += (k ? "," : "") + modules[k];
  if (cluster_pair_loop) key += "/clusters";
  return key;
}

double rough_fluid_particles(const CaseSpec& spec) {
  double volume = 0.0;
  for (const BodySpec& b : spec.bodies) {
    if (b.kind != BodyKind::Fluid) continue;
    if (const auto* box = std::get_if<BoxShape>(&b.shape)) {
      double v = 1.0;
      for (int d = 0; d < spec.dimension; ++d) v *= box->max[d] - box->min[d];
      volume += v;
    } else if (const auto* c = std::get_if<CircleShape>(&b.shape)) {
      volume += 3.14159265358979 * c->radius * c->radius;
    }
  }
  return volume / std::pow(spec.spacing, spec.dimension);
}

double rough_particle_steps(const CaseSpec& spec) {
  const double particles = rough_fluid_particles(spec);
  const TimeStepSpec& ts = spec.time_step;
  double dt = ts.fixed_dt;
  if (ts.adaptive) {
    const double h = spec.spacing * spec.smoothing_ratio;
    double c0 = 0.0, nu = 0.0, g = 0.0;
    for (int d = 0; d < 3; ++d) g += spec.gravity[d] * spec.gravity[d];
    for (const MaterialSpec& m : spec.materials) {
      c0 = std::max(c0, m.sound_speed);
      nu = std::max(nu, rheology::viscosity_at_rest(m) / m.density);
    }
    dt = ts.dt_max;
    if (c0 > 0) dt = std::min(dt, ts.cfl * h / c0);
    if (g > 0) dt = std::min(dt, ts.force * std::sqrt(h / std::sqrt(g)));
    const bool implicit = spec.viscosity_solver && spec.viscosity_solver->method == ViscositySolver::Implicit;
    if (nu > 0 && !implicit) dt = std::min(dt, ts.viscous * h * h / nu);
  }
  // a settling before t = 0 runs the same steps (an "auto" one only for a scene at rest,
  // which is not known before it is built: counted, as the dearer case)
  const double settle = spec.initial_settling ? spec.initial_settling->duration : 0.0;
  return particles * (spec.end_time + settle) / std::max(dt, 1e-300);
}

namespace {

template <int D>
SceneEstimate estimate_dim(const CaseSpec& spec) {
  const auto t0 = std::chrono::steady_clock::now();
  CaseSpec built = spec;
  built.initial_settling.reset();  // measured on the built state; the settling is counted below
  const Simulation<D> sim(built);
  SceneEstimate e;
  e.dimension = D;
  e.kernel = kernels::kernel_name(spec.kernel);
  e.fluid_particles = sim.fluid_count();
  e.wall_particles = sim.wall_count();
  e.smoothing_length = sim.smoothing_length();
  e.bounds = sim.time_step_bounds();
  const TimeStepSpec& ts = spec.time_step;
  if (!ts.adaptive) {
    e.dt = ts.fixed_dt;
    e.dt_limit = StepLimit::Fixed;
    // the explicit viscous term's limit, as the run's monitor (viscous_time_step) applies it
    const double nu = sim.monitors().max_kinematic_viscosity, h = sim.smoothing_length();
    const bool implicit = spec.viscosity_solver && spec.viscosity_solver->method == ViscositySolver::Implicit;
    if (!implicit && nu > 0 && spec.limits.max_viscous_dt_ratio > 0 &&
        ts.fixed_dt > spec.limits.max_viscous_dt_ratio * h * h / nu) {
      char b[320];
      std::snprintf(b, sizeof b,
                    "the fixed dt %.3g s is above the explicit viscous limit %.3g h^2 / nu_max = %.3g s (nu_max = %.3g "
                    "m^2/s at rest): the run stops at its first step (monitor viscous_time_step); take dt below it, an "
                    "adaptive step, or the implicit viscous solve",
                    ts.fixed_dt, spec.limits.max_viscous_dt_ratio, spec.limits.max_viscous_dt_ratio * h * h / nu, nu);
      e.caveats.push_back(b);
    }
  } else {
    e.dt = e.bounds.least(e.dt_limit);
    e.caveats.push_back("the adaptive step is the first one's: a flow that speeds up (CFL on c + |v|), "
                        "accelerates (force) or stiffens (viscous, a rheology) takes smaller steps later");
  }
  if (!spec.initial_settling) {
    e.settling = "none";
  } else if (!spec.initial_settling->automatic) {
    e.settling = "always";
    e.settling_time = spec.initial_settling->duration;
  } else if (const std::string why = sim.at_rest_reason(); why.empty()) {
    e.settling = "auto: settles (the scene starts at rest)";
    e.settling_time = spec.initial_settling->duration;
  } else {
    e.settling = "auto: skipped (" + why + ")";
  }
  e.steps = e.dt > 0 ? std::ceil((e.settling_time + spec.end_time) / e.dt) : 0.0;
  if (spec.max_steps > 0 && e.steps > static_cast<double>(spec.max_steps)) {
    e.steps = static_cast<double>(spec.max_steps);
    e.caveats.push_back("max_steps stops the run before end_time");
  }
  e.particle_steps = e.steps * static_cast<double>(e.fluid_particles);
  e.state_bytes = sim.state_bytes();
  e.modules = sim.module_names();
  e.cost_key = cost_key(D, e.kernel, e.modules, sim.uses_cluster_pair_loop());
  e.build_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return e;
}

}  // namespace

SceneEstimate estimate_scene(const CaseSpec& spec) {
  if (spec.dimension == 3) return estimate_dim<3>(spec);
  return estimate_dim<2>(spec);
}

}  // namespace liqsph::studies
