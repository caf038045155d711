// Simulation<D>: its state in and out of a checkpoint (core/sim/CHECKPOINTS.md).
//
// What a step reads from the steps before it, and so what is saved:
//   - every per-particle array, in the current slot order (ParticleSet::for_each_array,
//     so an array added there is saved without a change here), with x_list, the first
//     positions of the pair lists' epoch (simulation_step.cpp, advance_pair_list_epoch);
//   - time, step count and the step of the last memory reorder (the next comes 16 steps
//     later or more, where the lists' epoch ends), last dt, the pending dt clamp and the
//     monitors (the adaptive dt is computed from them);
//   - the last wall crossing, the module clocks and the implicit viscosity solve's CG
//     counts (reported, not read by the physics; the CG's warm start v^n = v* - dt/2 a
//     follows from the saved v and a).
// What is derived again on load, exactly as a step derives it: the slot index lists
// (index_slots(), the same code reorder_by_cell() runs) and the cell grid, which every
// step rebuilds from x by a deterministic counting sort before use, and which the probes
// read between steps as built from the same x.
// Everything else (kernel, walls and their grid, pair-loop contexts) is a function of the
// case alone and is rebuilt by the constructor.
#include <omp.h>

#include <algorithm>
#include <string>

#include "core/physics/lane_kernels.hpp"
#include "core/sim/checkpoint.hpp"
#include "core/sim/simulation.hpp"

namespace liqsph {

namespace {
// A new monitor must be saved and loaded below: this fails to compile until it is.
static_assert(sizeof(MonitorValues) == 6 * sizeof(double) + 3 * sizeof(long),
              "MonitorValues changed: update save_state/load_state in simulation_state.cpp");

template <int D>
std::string array_names(ParticleSet<D>& P) {
  std::string names;
  P.for_each_array([&](const char* name, auto&) {
    if (!names.empty()) names += ',';
    names += name;
  });
  return names;
}
}  // namespace

template <int D>
void Simulation<D>::save_state(CheckpointWriter& out) const {
  out.put("sim.time", time_);
  out.put("sim.time_carry", time_carry_);
  out.put("sim.steps", static_cast<std::int64_t>(steps_));
  out.put("sim.last_reorder_step", static_cast<std::int64_t>(last_reorder_step_));
  out.put("sim.last_dt", last_dt_);
  out.put("sim.dt_clamp", dt_clamp_);

  const MonitorValues& m = monitors_;
  out.put("sim.monitors.max_density_deviation", m.max_density_deviation);
  out.put("sim.monitors.max_speed", m.max_speed);
  out.put("sim.monitors.max_acceleration", m.max_acceleration);
  out.put("sim.monitors.max_sound_speed", m.max_sound_speed);
  out.put("sim.monitors.max_kinematic_viscosity", m.max_kinematic_viscosity);
  out.put("sim.monitors.non_finite", static_cast<std::int64_t>(m.non_finite));
  out.put("sim.monitors.left_domain", static_cast<std::int64_t>(m.left_domain));
  out.put("sim.monitors.wall_crossings", static_cast<std::int64_t>(m.wall_crossings));
  out.put("sim.monitors.viscous_dt_ratio", m.viscous_dt_ratio);
  out.put("sim.wall_crossing.particle_id", static_cast<std::int64_t>(last_crossing_.particle_id));
  out.put("sim.wall_crossing.count", static_cast<std::int64_t>(last_crossing_.count));

  // for_each_array is a non-const visitor (reorder() needs it so); this one only reads.
  auto& P = const_cast<ParticleSet<D>&>(P_);
  out.put("sim.particles.count", static_cast<std::int64_t>(P.size()));
  out.put("sim.particles.arrays", array_names(P));
  P.for_each_array([&](const char* name, const auto& a) { out.put_array(std::string("sim.particles.") + name, a); });

  if (implicit_) {  // CG work, reported with the run (the solve itself keeps no state)
    const ImplicitViscosityStats& st = implicit_->stats();
    out.put("sim.implicit_viscosity.solves", static_cast<std::int64_t>(st.solves));
    out.put("sim.implicit_viscosity.iterations", static_cast<std::int64_t>(st.iterations));
    out.put("sim.implicit_viscosity.max_iterations", static_cast<std::int64_t>(st.max_iterations));
    out.put("sim.implicit_viscosity.last_iterations", static_cast<std::int64_t>(st.last_iterations));
    out.put("sim.implicit_viscosity.unconverged", static_cast<std::int64_t>(st.unconverged));
    out.put("sim.implicit_viscosity.last_residual", st.last_residual);
  }
  for (const auto& t : module_timings()) {
    // pair_forces carries its terms in brackets; the clock itself is "pair_forces"
    const std::string name = t.name.substr(0, t.name.find('['));
    out.put("sim.clock." + name + ".seconds", t.seconds);
    out.put("sim.clock." + name + ".calls", static_cast<std::int64_t>(t.calls));
  }
}

template <int D>
void Simulation<D>::load_state(const CheckpointReader& in) {
  const std::uint64_t n = P_.size();
  if (static_cast<std::uint64_t>(in.get_i64("sim.particles.count")) != n)
    throw CheckpointError("checkpoint '" + in.path().string() + "': it holds " +
                          std::to_string(in.get_i64("sim.particles.count")) +
                          " particles, this case builds " + std::to_string(n));
  const std::string saved = in.get_string("sim.particles.arrays"), mine = array_names(P_);
  if (saved != mine)
    throw CheckpointError("checkpoint '" + in.path().string() + "': its particle arrays (" + saved +
                          ") are not this engine's (" + mine + "); it was written by another version");
  // Each array comes back with the slot order it had, so the floating-point order of every
  // later sum is the uninterrupted run's. An array a case does not use stays empty.
  P_.for_each_array([&](const char* name, auto& a) { in.get_array(std::string("sim.particles.") + name, a, {n}); });

  time_ = in.get_f64("sim.time");
  time_carry_ = in.has("sim.time_carry") ? in.get_f64("sim.time_carry") : 0.0;  // absent before 2026-12-25
  steps_ = static_cast<long>(in.get_i64("sim.steps"));
  // absent before 2026-12-25, when the reorder came on every kReorderInterval-th step
  last_reorder_step_ = in.has("sim.last_reorder_step") ? static_cast<long>(in.get_i64("sim.last_reorder_step"))
                                                       : steps_ - steps_ % kReorderInterval;
  last_dt_ = in.get_f64("sim.last_dt");
  dt_clamp_ = in.get_f64("sim.dt_clamp");
  MonitorValues& m = monitors_;
  m.max_density_deviation = in.get_f64("sim.monitors.max_density_deviation");
  m.max_speed = in.get_f64("sim.monitors.max_speed");
  m.max_acceleration = in.get_f64("sim.monitors.max_acceleration");
  m.max_sound_speed = in.get_f64("sim.monitors.max_sound_speed");
  m.max_kinematic_viscosity = in.get_f64("sim.monitors.max_kinematic_viscosity");
  m.non_finite = static_cast<long>(in.get_i64("sim.monitors.non_finite"));
  m.left_domain = static_cast<long>(in.get_i64("sim.monitors.left_domain"));
  m.wall_crossings = static_cast<long>(in.get_i64("sim.monitors.wall_crossings"));
  m.viscous_dt_ratio = in.has("sim.monitors.viscous_dt_ratio") ? in.get_f64("sim.monitors.viscous_dt_ratio") : 0.0;
  last_crossing_.particle_id = static_cast<std::int32_t>(in.get_i64("sim.wall_crossing.particle_id"));
  last_crossing_.count = static_cast<long>(in.get_i64("sim.wall_crossing.count"));

  if (implicit_ && in.has("sim.implicit_viscosity.solves")) {
    ImplicitViscosityStats st;
    st.solves = static_cast<long>(in.get_i64("sim.implicit_viscosity.solves"));
    st.iterations = static_cast<long>(in.get_i64("sim.implicit_viscosity.iterations"));
    st.max_iterations = static_cast<long>(in.get_i64("sim.implicit_viscosity.max_iterations"));
    st.last_iterations = static_cast<long>(in.get_i64("sim.implicit_viscosity.last_iterations"));
    st.unconverged = static_cast<long>(in.get_i64("sim.implicit_viscosity.unconverged"));
    st.last_residual = in.get_f64("sim.implicit_viscosity.last_residual");
    implicit_->restore(st);
  }

  index_slots();
  grid_.build(P_.x, wall_marks());
  // The epoch of the pair lists goes on from the saved first positions (P_.x_list): the
  // lists formed at construction are another epoch's, and the next evaluation forms them
  // again from x_list, to the lists the run had.
  list_epoch_running_ = list_skin_ > 0;
  ++list_epoch_.epoch;
  // The contexts carry it at once: a loop run before the next step (a force probe's pass;
  // run_case takes no outputs there today) forms the lists from x_list too, not keeping the
  // constructor's.
  if (list_epoch_running_) publish_pair_list_epoch();
  apply_base_motion(time_);  // the body force of the saved state's last evaluation

  ModuleClock* clocks[] = {&kick_drift_, &neighbours_, summation_ ? &*summation_ : nullptr,
                           strain_ ? &*strain_ : nullptr, &eos_, rheology_ ? &*rheology_ : nullptr,
                           strain_history_ ? &*strain_history_ : nullptr, &pair_,
                           wall_clock_ ? &*wall_clock_ : nullptr,
                           wall_pressure_ ? &*wall_pressure_ : nullptr, wall_velocity_ ? &*wall_velocity_ : nullptr,
                           &kick_, &monitor_clock_,
                           implicit_clock_ ? &*implicit_clock_ : nullptr, shifting_ ? &*shifting_ : nullptr,
                           xsph_velocity_ ? &*xsph_velocity_ : nullptr, shaking_ ? &*shaking_ : nullptr};
  for (ModuleClock* c : clocks) {
    if (!c) continue;
    const std::string& full = c->timing().name;  // saved without any "[...]" suffix
    const std::string key = "sim.clock." + full.substr(0, full.find('['));
    // A clock the checkpoint does not know (a module added since) starts from zero.
    if (in.has(key + ".seconds"))
      c->restore({c->timing().name, in.get_f64(key + ".seconds"), static_cast<long>(in.get_i64(key + ".calls"))});
  }
}

template <int D>
std::size_t Simulation<D>::state_bytes() const {
  std::size_t bytes = 0;
  // for_each_array only reads here; it is non-const because reorder and restore write
  const_cast<ParticleSet<D>&>(P_).for_each_array(
      [&](const char*, const auto& f) { bytes += f.capacity() * sizeof(f[0]); });
  // the cell grid: an offset per cell, and a cell index, a slot, a rank and a wall count per
  // particle
  const std::size_t grid_bytes =
      (grid_.cell_count() + 1) * sizeof(std::uint32_t) + 4 * P_.size() * sizeof(std::uint32_t);
  bytes += grid_bytes;
  // the pair loop's scratch, as it will be once it has run: the cluster loop's
  // (core/physics/cluster_pairs.hpp), or the scalar loop's (core/physics/pair_terms.hpp):
  // three doubles per particle and one partial sum per thread and particle
  const std::size_t threads = static_cast<std::size_t>(omp_get_max_threads());
  if (uses_cluster_pair_loop())
    bytes += ClusterScratch<D>::estimated_bytes(P_.size(), threads, (pair_mask_ & kViscMorris) != 0, (pair_mask_ & kXsph) != 0);
  else bytes += P_.size() * (3 * sizeof(double) + threads * sizeof(PairPartial<D>));
  // the strain-rate pass's: in lanes (core/physics/strain_cluster_scratch.hpp), as
  // strain_clusters_apply takes them, or one velocity gradient per thread and particle
  if (strain_ && pre_ctx_.clusters && kernel_has_lanes(spec_.kernel) && ClusterPairs<D>::fits(grid_))
    bytes += StrainClusterScratch<D>::estimated_bytes(P_.size(), threads, pre_ctx_.wall_extrapolation);
  else if (strain_)
    bytes += P_.size() * threads * sizeof(Mat<D>);
  // the reorder's scratch: one buffer of the widest element type
  bytes += P_.size() * sizeof(Mat<D>);
  return bytes;
}

template std::size_t Simulation<2>::state_bytes() const;
template std::size_t Simulation<3>::state_bytes() const;
template void Simulation<2>::save_state(CheckpointWriter&) const;
template void Simulation<3>::save_state(CheckpointWriter&) const;
template void Simulation<2>::load_state(const CheckpointReader&);
template void Simulation<3>::load_state(const CheckpointReader&);

}  // namespace liqsph
