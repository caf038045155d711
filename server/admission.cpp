#include "server/admission.hpp"

#include <cmath>
#include <sstream>

#include "api/semantic_checks.hpp"

namespace liqsphd {

double estimated_particles(const liqsph::CaseSpec& spec) {
  double n = 0;
  for (const auto& b : spec.bodies) n += liqsph::api::detail::estimate_particles(b, spec.dimension, spec.spacing);
  return n;
}

std::vector<liqsph::api::Violation> admission_violations(const liqsph::CaseSpec& spec, const Limits& L) {
  std::vector<liqsph::api::Violation> out;
  auto fmt = [](double v) {
    std::ostringstream o;
    o << v;
    return o.str();
  };
  const double particles = estimated_particles(spec);
  // An absurd spacing gives inf or NaN: refuse those too (!(x <= limit)).
  if (!(particles <= L.max_particles))
    out.push_back({"/bodies", "server_particle_limit",
                   "the bodies need about " + fmt(particles) + " particles; this server runs at most " +
                       fmt(L.max_particles)});
  if (!(spec.end_time <= L.max_end_time))
    out.push_back({"/numerics/end_time", "server_time_limit",
                   "end_time " + fmt(spec.end_time) + " s exceeds this server's limit of " + fmt(L.max_end_time) + " s"});
  if (!spec.time_step.adaptive) {
    const double steps = std::min(static_cast<double>(spec.max_steps), std::ceil(spec.end_time / spec.time_step.fixed_dt));
    if (!(steps <= static_cast<double>(L.max_steps)))
      out.push_back({"/numerics/time_step/dt", "server_step_limit",
                     "the run needs " + fmt(steps) + " steps; this server runs at most " +
                         fmt(static_cast<double>(L.max_steps)) + " (raise dt or lower end_time)"});
  }
  return out;
}

}  // namespace liqsphd
