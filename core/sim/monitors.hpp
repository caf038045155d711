#pragma once
// Stability monitors, evaluated on the fluid after every step, and the stop they trigger.
#include <optional>
#include <string>

#include "core/case_spec.hpp"

namespace liqsph {

struct MonitorValues {
  double max_density_deviation = 0.0;  // max |rho/rho0 - 1|
  double max_speed = 0.0;              // m/s
  double max_acceleration = 0.0;       // m/s^2 (for the force time-step condition)
  double max_sound_speed = 0.0;        // m/s   (for the CFL condition)
  double max_kinematic_viscosity = 0.0;  // m^2/s (for the viscous condition)
  long non_finite = 0;                 // particles with NaN/Inf in x, v or rho
  long left_domain = 0;                // fluid particles outside the domain box
  long wall_crossings = 0;             // fluid particles found behind a wall
  double viscous_dt_ratio = 0.0;       // fixed dt only: dt nu_max / h^2 (0 when adaptive)
};

struct StopReason {
  std::string monitor;  // "non_finite", "density_deviation", "speed", "left_domain", "wall_crossing",
                        // "viscous_time_step", "time_step"
  double value = 0.0, limit = 0.0;
  double time = 0.0;
  long step = 0;
  std::string message;  // one sentence for a person
};

// The first limit crossed, in order of severity; empty when the state is acceptable.
inline std::optional<StopReason> check_limits(const MonitorValues& m, const StabilityLimits& lim,
                                              double time, long step) {
  auto stop = [&](const char* name, double value, double limit, std::string what) {
    StopReason r{name, value, limit, time, step, {}};
    r.message = what + " at t = " + std::to_string(time) + " s (step " + std::to_string(step) + ")";
    return std::optional<StopReason>(r);
  };
  if (m.non_finite > 0)
    return stop("non_finite", static_cast<double>(m.non_finite), 0.0,
                std::to_string(m.non_finite) + " particle(s) have a NaN or infinite state");
  if (m.left_domain > 0)
    return stop("left_domain", static_cast<double>(m.left_domain), 0.0,
                std::to_string(m.left_domain) + " fluid particle(s) left the domain box");
  if (lim.stop_on_wall_crossing && m.wall_crossings > 0)
    return stop("wall_crossing", static_cast<double>(m.wall_crossings), 0.0,
                std::to_string(m.wall_crossings) + " fluid particle(s) crossed a wall");
  if (lim.max_viscous_dt_ratio > 0 && m.viscous_dt_ratio > lim.max_viscous_dt_ratio)
    return stop("viscous_time_step", m.viscous_dt_ratio, lim.max_viscous_dt_ratio,
                "the fixed time step is " + std::to_string(m.viscous_dt_ratio) +
                    " h^2/nu_max (nu_max = " + std::to_string(m.max_kinematic_viscosity) +
                    " m^2/s), past the explicit viscous stability limit " +
                    std::to_string(lim.max_viscous_dt_ratio) +
                    " h^2/nu: lower the time step, lower the viscosity cap, or use an adaptive time step");
  if (m.max_density_deviation > lim.max_density_deviation)
    return stop("density_deviation", m.max_density_deviation, lim.max_density_deviation,
                "max |rho/rho0 - 1| = " + std::to_string(m.max_density_deviation) +
                    " exceeds the limit " + std::to_string(lim.max_density_deviation));
  if (m.max_speed > lim.max_speed)
    return stop("speed", m.max_speed, lim.max_speed,
                "max |v| = " + std::to_string(m.max_speed) + " m/s exceeds the limit " +
                    std::to_string(lim.max_speed) + " m/s");
  return std::nullopt;
}

}  // namespace liqsph
