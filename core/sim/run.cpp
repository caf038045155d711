#include "core/sim/run.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "core/error.hpp"
#include "core/fields.hpp"
#include "core/kernels/kernels.hpp"
#include "core/sim/cancel.hpp"
#include "core/sim/checkpoint.hpp"
#include "core/sim/eta.hpp"
#include "core/sim/finite_guard.hpp"
#include "core/sim/openmp_runtime.hpp"
#include "core/sim/output_schedule.hpp"
#include "core/sim/probes.hpp"
#include "core/sim/simulation.hpp"
#include "core/sim/snapshot_builder.hpp"
#include "core/sim/viscosity_accumulator.hpp"
#include "core/studies/scene_estimate.hpp"

namespace liqsph {

namespace {

// Everything the run loop carries across a checkpoint besides the Simulation's own state
// (Simulation::save_state) and the probes' particles, by key: the one list that
// write_checkpoint and the resume both walk. `optional` keys are absent from checkpoints
// written before they existed.
template <int D, class F>
void visit_run_state(OutputSchedule<D>& outputs, RunSummary& s, F&& f) {
  f("run.next_snapshot", outputs.next_snapshot, false);
  f("run.next_probe_time", outputs.next_probe, false);
  f("run.peak_density_deviation", s.peak_density_deviation, false);
  f("run.peak_speed", s.peak_speed, false);
  f("run.viscosity.min", s.viscosity.min, false);
  f("run.viscosity.max", s.viscosity.max, false);
  f("run.viscosity.max_capped", s.viscosity.max_capped, false);
  f("run.viscosity.viscous_dt_min", s.viscosity.viscous_dt_min, false);
  f("run.viscosity.other_dt_min", s.viscosity.other_dt_min, false);
  f("run.viscosity.viscous_limited_steps", s.viscosity.viscous_limited_steps, false);
  for (std::size_t k = 0; k < kStepLimits; ++k)
    f(std::string("run.time_step.") + step_limit_name(static_cast<StepLimit>(k)), s.time_steps.steps[k], true);
}

// The estimates of the case's site block beside the x displacement of its site probe's
// particle (along the slope, where physics.slope tilts gravity).
template <int D>
LateralSpreadReport lateral_spread_report(const CaseSpec& spec, const ProbeRecorder<D>& probes,
                                          const Simulation<D>& sim) {
  LateralSpreadReport r;
  r.estimates = estimators::estimate_lateral_spread(*spec.site);
  const auto ids = probes.tracked_ids();
  for (std::size_t k = 0; k < spec.probes.size() && k < ids.size(); ++k)
    if (spec.probes[k].name == spec.site_probe && ids[k] >= 0) {
      r.has_sph = true;
      r.probe = spec.site_probe;
      r.sph_displacement = sim.particles().disp[sim.slot_of(ids[k])][0];
    }
  return r;
}

template <int D>
RunSummary run_dim(const CaseSpec& spec, ResultSink& sink, const ProgressFn& progress, double period,
                   const RunControl& control) {
  using clock = std::chrono::steady_clock;
  const auto t_start = clock::now();
  if (spec.threads > 0) omp_set_num_threads(spec.threads);
  if (const std::string problem = team_size_problem(); !problem.empty()) throw std::invalid_argument(problem);
  const double cpu_start = team_cpu_seconds();
  const bool checkpoints = control.suspend_requested || control.checkpoint_every_s > 0 ||
                           control.checkpoint_every_steps > 0;
  if (checkpoints && control.checkpoint_path.empty())
    throw std::invalid_argument("RunControl: suspending or periodic checkpoints need a checkpoint_path");

  // A resumed run's state comes from its checkpoint, so it does not settle again.
  CaseSpec built_spec = spec;
  if (!control.resume_from.empty()) built_spec.initial_settling.reset();
  Simulation<D> sim(built_spec);
  // Building the particles and the settling before t = 0: wall time, but not the steps'
  // (the rate and the ETA count only the time spent stepping from t = 0)
  const double setup_s = std::chrono::duration<double>(clock::now() - t_start).count();
  // The probes pick their particles from the state at t = 0, so before any resume.
  ProbeRecorder<D> probes(spec, sim);
  SnapshotBuilder<D> snapshots(spec, sim);

  RunHeader header;
  header.case_name = spec.name;
  header.case_json = spec.source_json;
  header.dimension = D;
  header.fluid_particles = sim.fluid_count();
  header.wall_particles = sim.wall_count();
  header.spacing = spec.spacing;
  header.smoothing_length = sim.smoothing_length();
  header.modules = sim.module_names();
  header.probes = probes.layouts();

  // Time tolerances: 1e-12 s, or half the smallest step where steps are smaller than that
  // (the schema allows 1e-15 s), so a femtosecond run still takes its steps and outputs.
  const double step_dt = spec.time_step.adaptive ? spec.time_step.dt_min : spec.time_step.fixed_dt;
  const double min_dt = std::min(1e-12, step_dt);
  const double end_tol = std::min(1e-12 * std::max(1.0, spec.end_time), 0.5 * step_dt);
  OutputSchedule<D> outputs(spec, probes, snapshots, sink, header, min_dt, control.probe_flush_s);
  double earlier_wall_s = 0.0;  // wall time of the sessions before this one
  double earlier_cpu_s = 0.0;   // and their CPU time
  double earlier_setup_s = 0.0;  // and their set-up, the settling included
  RunSummary summary;
  summary.threads = omp_get_max_threads();
  summary.fluid_particles = sim.fluid_count();
  summary.cost_key = studies::cost_key(D, kernels::kernel_name(spec.kernel), header.modules, sim.uses_cluster_pair_loop());
  summary.settling = control.resume_from.empty() || !spec.initial_settling
                         ? sim.settling_summary()
                         : "resumed from a checkpoint: the settling ran before the first session";
  viscosity_report_start(summary.viscosity, sim);

  auto stop_unstable = [&](const StopReason& r) {
    summary.outcome = RunOutcome::Unstable;
    summary.reason = r.message;
    summary.monitor = r.monitor;
    summary.value = r.value;
    summary.limit = r.limit;
  };
  auto wall_so_far = [&] { return earlier_wall_s + std::chrono::duration<double>(clock::now() - t_start).count(); };
  // every session's set-up is left out, so that a run resumed after a long settling does not
  // count the settling as stepping
  auto stepping_so_far = [&] { return wall_so_far() - earlier_setup_s - setup_s; };
  auto cpu_so_far = [&] { return earlier_cpu_s + team_cpu_seconds() - cpu_start; };
  // Where the run ended and what it cost, for every way out of the loop.
  auto close_summary = [&] {
    summary.time = sim.time();
    summary.steps = sim.steps();
    summary.wall_seconds = wall_so_far();
    summary.cpu_seconds = cpu_so_far();
    const double stepping = stepping_so_far();
    summary.particle_steps_per_second = stepping > 0 ? double(sim.fluid_count()) * summary.steps / stepping : 0.0;
    summary.modules = sim.module_timings();
    viscosity_report_finish(summary.viscosity, sim);
  };

  // Everything the loop below reads from its earlier iterations, plus the sink's own
  // state; taken between two steps, after that step's outputs.
  auto write_checkpoint = [&] {
    const auto t0 = clock::now();
    outputs.flush();
    CheckpointWriter out(control.checkpoint_path, spec);
    sim.save_state(out);
    visit_run_state(outputs, summary, [&](const std::string& key, const auto& v, bool) {
      if constexpr (std::is_floating_point_v<std::decay_t<decltype(v)>>) out.put(key, v);
      else out.put(key, static_cast<std::int64_t>(v));
    });
    out.put("run.wall_seconds", wall_so_far());
    out.put("run.cpu_seconds", cpu_so_far());
    out.put("run.setup_seconds", earlier_setup_s + setup_s);
    out.put("run.threads", static_cast<std::int64_t>(summary.threads));  // for a resume's warning (CLI)
    out.put("run.resume_count", static_cast<std::int64_t>(summary.resume_count));
    out.put_array("run.probe_particle_ids", probes.tracked_ids());
    sink.checkpoint(out);
    out.commit();
    ++summary.checkpoints_written;
    summary.checkpoint_bytes = out.bytes_written();
    summary.checkpoint_seconds += std::chrono::duration<double>(clock::now() - t0).count();
  };

  if (!control.resume_from.empty()) {
    CheckpointReader in(control.resume_from);
    in.require_case(spec);
    sim.load_state(in);
    std::vector<std::int32_t> ids;
    in.get_array("run.probe_particle_ids", ids);
    if (ids.size() != probes.tracked_ids().size())
      throw CheckpointError("checkpoint '" + in.path().string() + "': probe state does not match the case");
    probes.set_tracked_ids(ids);
    visit_run_state(outputs, summary, [&](const std::string& key, auto& v, bool optional) {
      using T = std::decay_t<decltype(v)>;
      if (optional && !in.has(key)) return;
      if constexpr (std::is_floating_point_v<T>) v = in.get_f64(key);
      else v = static_cast<T>(in.get_i64(key));
    });
    earlier_wall_s = in.get_f64("run.wall_seconds");
    if (in.has("run.cpu_seconds")) earlier_cpu_s = in.get_f64("run.cpu_seconds");
    if (in.has("run.setup_seconds")) earlier_setup_s = in.get_f64("run.setup_seconds");  // absent before 2026-12-25
    summary.resume_count = static_cast<long>(in.get_i64("run.resume_count")) + 1;
    summary.resumed = true;
    summary.resumed_from_time = sim.time();
    summary.resumed_from_step = sim.steps();
    // The outputs at the checkpoint's time were taken before it was written.
    sink.resume(header, in);
  } else {
    sink.begin(header);
  }
  // From here on the sink is open: a cancellation ends the run with finish().
  try {
    if (control.resume_from.empty())
      if (auto bad = outputs.take(sim, false)) {
        stop_unstable(*bad);
        outputs.flush();
        close_summary();
        sink.finish(summary);
        return summary;
      }

    auto last_report = clock::now();
    auto last_checkpoint = clock::now();
    EtaEstimator eta;  // core/sim/eta.hpp: at the recent pace
    const long first_step = sim.steps();
    const double end = spec.end_time;
    while (sim.time() < end - end_tol && sim.steps() < spec.max_steps) {
      poll_cancel();
      if (checkpoints) {
        const bool suspend = control.suspend_requested && control.suspend_requested();
        const bool due_steps = control.checkpoint_every_steps > 0 && sim.steps() > first_step &&
                               sim.steps() % control.checkpoint_every_steps == 0;
        const bool due_wall = control.checkpoint_every_s > 0 &&
                              std::chrono::duration<double>(clock::now() - last_checkpoint).count() >=
                                  control.checkpoint_every_s;
        if (suspend || due_steps || due_wall) {
          write_checkpoint();
          last_checkpoint = clock::now();
        }
        if (suspend) {
          summary.outcome = RunOutcome::Suspended;
          summary.reason = "suspended at t = " + std::to_string(sim.time()) + " s (step " +
                           std::to_string(sim.steps()) + "), checkpoint " + control.checkpoint_path.string();
          close_summary();
          return summary;  // no finish(): the run goes on from the checkpoint
        }
      }
      if (spec.time_step.adaptive) {
        // Land on the next snapshot time (or the end): a step that would leave a sliver of
        // less than a step before it shares the way with the step before (two equal steps),
        // so that no snapshot is taken a fraction of a step early and then again at its time.
        const double remaining = outputs.next_target(end) - sim.time();
        const double dt = sim.next_dt();
        sim.clamp_next_dt(remaining > dt && remaining < 2.0 * dt ? 0.5 * remaining : remaining);
      }
      auto stop = sim.step();
      summary.peak_density_deviation = std::max(summary.peak_density_deviation, sim.monitors().max_density_deviation);
      summary.peak_speed = std::max(summary.peak_speed, sim.monitors().max_speed);
      viscosity_report_step(summary.viscosity, summary.time_steps, sim, spec.time_step.adaptive);
      if (stop) {
        stop_unstable(*stop);
        // Keep the state that failed for inspection, unless it holds NaNs: a result file
        // never carries non-finite numbers (OutputSchedule::take refuses them too).
        if (stop->monitor != "non_finite")
          if (auto bad = outputs.take(sim, true)) summary.reason += "; the last snapshot is not written: " + bad->message;
        break;
      }
      if (auto bad = outputs.take(sim, false)) {
        stop_unstable(*bad);
        break;
      }
      if (progress && std::chrono::duration<double>(clock::now() - last_report).count() >= period) {
        last_report = clock::now();
        Progress p;
        p.time = sim.time();
        p.end_time = end;
        p.dt = sim.last_dt();
        p.step = sim.steps();
        p.elapsed_s = wall_so_far();
        const double stepping = stepping_so_far();
        eta.add(stepping, p.time);
        p.eta_s = eta.eta(end);
        p.particle_steps_per_second = stepping > 0 ? double(sim.fluid_count()) * p.step / stepping : 0.0;
        p.monitors = sim.monitors();
        if (!progress(p)) {
          summary.outcome = RunOutcome::Cancelled;
          summary.reason = "cancelled at t = " + std::to_string(sim.time()) + " s";
          outputs.take(sim, true);  // a non-finite state is simply not written
          break;
        }
      }
    }
    // A run that ends always leaves its final state (issue 11 §2): a snapshot at end_time
    // (or at max_steps) unless snapshot_times already put one there. A shortened end_time
    // then still gives a last frame to look at, whatever snapshot_times was written for.
    if (summary.outcome == RunOutcome::Completed && !outputs.snapshot_at(sim.steps()))
      if (auto bad = outputs.take(sim, true)) stop_unstable(*bad);
  } catch (const RunCancelled&) {
    // Asked to stop in an output or before a step: nothing more is written.
    summary.outcome = RunOutcome::Cancelled;
    summary.reason = "cancelled at t = " + std::to_string(sim.time()) + " s";
  }
  outputs.flush();
  close_summary();
  if (spec.site) summary.lateral_spread = lateral_spread_report(spec, probes, sim);
  sink.finish(summary);
  return summary;
}

}  // namespace

RunSummary run_case(const CaseSpec& spec, ResultSink& sink, const ProgressFn& progress, double period,
                    const RunControl& control) {
  CancelScope scope(control.cancel_requested);
  try {
    if (spec.dimension == 2) return run_dim<2>(spec, sink, progress, period, control);
    if (spec.dimension == 3) return run_dim<3>(spec, sink, progress, period, control);
  } catch (const RunCancelled&) {
    // Cancelled in the set-up, before the sink heard of the run.
    RunSummary summary;
    summary.outcome = RunOutcome::Cancelled;
    summary.reason = "cancelled during set-up";
    return summary;
  }
  throw CaseError("/dimension", "dimension must be 2 or 3");
}

}  // namespace liqsph
