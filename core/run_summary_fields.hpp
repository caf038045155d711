#pragma once
// The scalar fields of a RunSummary and its ViscosityReport, by name and unit (issue 13 §3):
// one list that the writers which store them all walk, so that a new field is one line
// here. core/io/hdf5_writer.cpp writes each as an attribute of /run (and /run/viscosity),
// api/status_json.cpp as a member of the job's summary. The human summary
// (clients/cli/progress_printer.cpp) chooses and words its own lines, and a checkpoint
// carries only what a resumed session needs (core/sim/run.cpp).
//
//   for_each_summary_field(s, [](const char* name, const auto& value, const char* unit) {...});
// value is a double, long, bool or std::string; unit is "" for none.
#include <string>

#include "core/results.hpp"

namespace liqsph {

template <class F>
void for_each_summary_field(const RunSummary& s, F&& f) {
  f("outcome", std::string(outcome_name(s.outcome)), "");
  f("reason", s.reason, "");
  f("monitor", s.monitor, "");
  f("value", s.value, "");
  f("limit", s.limit, "");
  f("time", s.time, "s");
  f("steps", s.steps, "");
  f("wall_seconds", s.wall_seconds, "s");
  f("cpu_seconds", s.cpu_seconds, "s");
  f("particle_steps_per_second", s.particle_steps_per_second, "1/s");
  f("threads", static_cast<long>(s.threads), "");
  f("fluid_particles", static_cast<long>(s.fluid_particles), "");
  f("cost_key", s.cost_key, "");
  f("peak_density_deviation", s.peak_density_deviation, "");
  f("peak_speed", s.peak_speed, "m/s");
  f("settling", s.settling, "");
  f("resumed", s.resumed, "");
  f("resumed_from_time", s.resumed_from_time, "s");
  f("resume_count", s.resume_count, "");
  f("checkpoints_written", s.checkpoints_written, "");
  f("checkpoint_seconds", s.checkpoint_seconds, "s");
}

template <class F>
void for_each_viscosity_field(const ViscosityReport& v, F&& f) {
  f("rheology", v.rheology, "");
  f("min", v.min, "Pa s");
  f("max", v.max, "Pa s");
  f("cap", v.cap, "Pa s");
  f("max_capped_particles", v.max_capped, "");
  f("viscous_dt_min", v.viscous_dt_min, "s");
  f("other_dt_min", v.other_dt_min, "s");
  f("viscous_limited_steps", v.viscous_limited_steps, "");
  f("solver", std::string(v.implicit_solver ? "implicit" : "explicit"), "");
  f("solver_solves", v.solves, "");
  f("solver_iterations", v.solver_iterations, "");
  f("solver_max_iterations", v.solver_max_iterations, "");
  f("solver_unconverged", v.solver_unconverged, "");
}

}  // namespace liqsph
