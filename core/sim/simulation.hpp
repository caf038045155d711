#pragma once
// Simulation<D>: a case compiled into particles and a pipeline of the modules it names.
//
// One step is velocity Verlet (kick-drift-kick), second order like the leapfrog of Liu &
// Liu's code that the thesis extended, with one force evaluation per step:
//   v^{n+1/2} = v^n + dt/2 a^n,  rho^{n+1/2} = rho^n + dt/2 drho^n          (kick)
//   x^{n+1}   = x^n + dt (v^{n+1/2} + xsph^n)                               (drift, eq. 4.1)
//   forces at x^{n+1} with the predicted v* = v^{n+1/2} + dt/2 a^n (and rho* likewise),
//   v^{n+1}   = v^{n+1/2} + dt/2 a^{n+1}, rho^{n+1} likewise                 (kick)
// Wall particles never move; they carry their prescribed velocity and rho0.
// With physics.xsph.form "velocity" (Liu & Liu 2003) the drift is x^n + dt v^{n+1/2} and the
// step ends with v^{n+1} += xsph^{n+1} (the pass xsph.velocity; core/physics/xsph.hpp gives
// the viscosity that adds).
//
// With numerics.viscosity_solver "implicit" the viscous term leaves the pair loop and a is
// every other force (pressure, body force, walls, ...). Each half kick is then followed by
// a backward-Euler step of the Morris viscous operator L_mu over dt/2 (a Strang-type split
// around the drift; second order in the non-viscous part, first in the viscous part):
//   v^{n+1/2} = S(v^n + dt/2 a^n) at x^n,  rho^{n+1/2} = rho^n + dt/2 drho^n
//   x^{n+1}   = x^n + dt (v^{n+1/2} + xsph^n)
//   forces at x^{n+1} with v* = 2 v^{n+1/2} - v^n and rho* = rho^{n+1/2} + dt/2 drho^n
//   v^{n+1}   = S(v^{n+1/2} + dt/2 a^{n+1}) at x^{n+1},  rho^{n+1} as above
// with S(v*) the solution of (M - dt/2 L_mu) v = M v* by Jacobi-preconditioned CG,
// warm-started from the velocity before the kick (core/physics/implicit_viscosity.hpp).
// mu_eff is lagged: the first solve uses the last force evaluation's, the second this
// step's (one Picard iterate each, not iterated to convergence). The drift uses a solved
// velocity, so an arrested body stays put (with the viscous force left out of the first
// half kick it would drift by dt^2/2 times the force its viscous stress balances), and the
// predictor v* extrapolates the solved half step, viscous part included (the explicit
// predictor v^{n+1/2} + dt/2 a^n would carry the unbalanced non-viscous force into the
// strain rate, which overstated gamma-dot next to walls: bench/RESULTS.md). The
// viscous dt bound and the fixed-dt viscous monitor do not apply: dt comes from the CFL
// and force conditions alone.
#include <chrono>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/boundary/wall_treatment.hpp"
#include "core/case_spec.hpp"
#include "core/neighbours/cell_grid.hpp"
#include "core/particles/particle_set.hpp"
#include "core/physics/implicit_viscosity.hpp"
#include "core/physics/pair_terms.hpp"
#include "core/physics/particle_shifting.hpp"
#include "core/physics/pre_pass.hpp"
#include "core/boundary/lennard_jones.hpp"
#include "core/rheology/rheology.hpp"
#include "core/rheology/rheology_pass.hpp"
#include "core/results.hpp"
#include "core/sim/monitors.hpp"

namespace liqsph {

class CheckpointWriter;
class CheckpointReader;

// Wall-clock seconds and call count of one pipeline module.
class ModuleClock {
 public:
  explicit ModuleClock(std::string name) : timing_{std::move(name), 0.0, 0} {}
  template <class F>
  void run(F&& f) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    timing_.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ++timing_.calls;
  }
  // One call of `seconds`, timed by the caller: a module that shares a parallel region with
  // another, timed on the region's master thread (Simulation::step, the kick and monitors)
  void add(double seconds) {
    timing_.seconds += seconds;
    ++timing_.calls;
  }
  const ModuleTiming& timing() const { return timing_; }
  void restore(const ModuleTiming& t) {  // a resumed run's clock goes on from its checkpoint
    timing_.seconds = t.seconds;
    timing_.calls = t.calls;
  }

 private:
  ModuleTiming timing_;
};

template <int D>
class Simulation {
 public:
  // Builds particles and the pipeline, and runs the case's initial_settling if it names one
  // (t = 0 is then the settled state); throws CaseError for a case the engine refuses, or
  // when the settling trips a monitor.
  explicit Simulation(const CaseSpec& spec);

  // Advances one step; returns the stop reason when a monitor tripped (the step is kept).
  std::optional<StopReason> step();
  double next_dt() const;  // the time step the next step() will take (before clamping)
  void clamp_next_dt(double dt_max_here) { dt_clamp_ = dt_max_here; }

  double time() const { return time_; }
  long steps() const { return steps_; }
  double last_dt() const { return last_dt_; }
  const MonitorValues& monitors() const { return monitors_; }

  // The force the fluid exerts on wall body `body` (an index into spec().bodies), in the
  // state of the last force evaluation: N per metre of depth in 2D, N in 3D
  // (core/sim/body_force.cpp).
  Vec<D> wall_body_force(std::int32_t body);

  const CaseSpec& spec() const { return spec_; }
  // The wall particles seen by the Lennard-Jones pass and the crossing monitor (null: no
  // walls). With physics.walls.sph_interaction false they are the only wall particles.
  const WallSet<D>* wall_set() const { return walls_ ? &*walls_ : nullptr; }
  const ParticleSet<D>& particles() const { return P_; }
  const CellGrid<D>& grid() const { return grid_; }
  const std::vector<std::uint32_t>& fluid_slots() const { return fluid_; }
  std::size_t fluid_count() const { return fluid_.size(); }
  std::size_t wall_count() const { return wall_count_; }
  double smoothing_length() const { return h_; }
  // Bytes of the particle arrays, the cell grid and the reorder scratch: the step's working
  // set (the implicit solver's vectors, probes and output buffers come on top).
  std::size_t state_bytes() const;
  // Whether the pair loop is the one in SIMD lanes over cluster pairs
  // (core/physics/pair_forces_clusters.hpp): the case's terms and kernel allow it and
  // numerics.pair_loop is 'auto'. It may still take the scalar loop on a step where the
  // clusters do not apply (a periodic x too short, materials of two gammas under Fourtakas).
  bool uses_cluster_pair_loop() const { return pair_ctx_.clusters && cluster_pair_loop_covers(spec_.kernel, pair_mask_); }
  // How many times the cluster pair loop has formed its clusters and lists (once per step
  // without a list skin; numerics.pair_list_skin)
  long pair_lists_formed() const { return pair_ctx_.clusters_scratch.pairs.formed; }
  // The step of the last memory reorder by cell (0: none since the start, or the settling)
  long last_reorder_step() const { return last_reorder_step_; }
  // Why the built state is not a scene at rest in equilibrium, "" when it is (what an
  // "auto" initial settling asks before it settles; core/sim/settling.cpp).
  std::string at_rest_reason() const;
  // What numerics.initial_settling did ("" when the case names none): settled for how
  // long, or (auto) why the scene was not settled or why the settling was given up.
  const std::string& settling_summary() const { return settling_summary_; }

  // Module names in execution order; pair_forces carries the terms its loop was built with.
  std::vector<std::string> module_names() const;
  std::vector<ModuleTiming> module_timings() const;
  // The term mask of the pair loop that actually ran last (set by the loop itself).
  unsigned executed_pair_mask() const { return pair_ctx_.executed_mask; }
  unsigned compiled_pair_mask() const { return pair_mask_; }

  // True when the compiled pipeline computes this field (a rheology field needs the
  // strain-rate or strain-history module); unknown names are false.
  bool computes_field(const std::string& name) const;
  // Fields a snapshot holds when the case lists none: every field this pipeline computes.
  std::vector<std::string> default_snapshot_fields() const;
  bool has_rheology() const { return rheology_.has_value(); }
  // Fluid viscosity range after the last force evaluation (mu_eff with a rheology).
  const rheology::ViscosityRange& viscosity_range() const { return visc_range_; }
  // The largest viscosity any material's law can return (infinity when unbounded).
  double viscosity_cap() const { return viscosity_cap_; }
  // Time-step bounds at the last step: the viscous one (viscous h^2 / nu_max, Morris et al.
  // 1997) and the smallest of the others (CFL, force, dt_max); with a fixed dt both are
  // what the adaptive scheme would have used.
  // (infinite with the implicit viscosity solver)
  double last_viscous_dt_bound() const { return dt_viscous_; }
  // The implicit viscosity solve: present only when the case asks for it.
  bool implicit_viscosity() const { return implicit_.has_value(); }
  ImplicitViscosityStats implicit_viscosity_stats() const { return implicit_ ? implicit_->stats() : ImplicitViscosityStats{}; }
  double last_other_dt_bound() const { return dt_other_; }
  // The adaptive step's bounds at the current state (Morris et al. 1997 eqs. 9-11), s;
  // infinite where a bound does not apply.
  TimeStepBounds time_step_bounds() const;
  // What set the last step's size (core/sim/time_step_report.hpp).
  StepLimit last_step_limit() const { return last_limit_; }

  // Current slot of the particle with original id `id`.
  std::uint32_t slot_of(std::int32_t id) const { return slot_of_id_[static_cast<std::size_t>(id)]; }

 private:
  void build_particles();
  void compile_pipeline();
  void evaluate_forces();  // neighbour search .. walls, at the current x, v_eval, rho_eval
  // The body force g - a(t) of base shaking at time t (core/physics/base_shaking.hpp);
  // plain g while shaking_active_ is false (the settling before t = 0). No-op without shaking.
  void apply_base_motion(double t);
  void settle(const SettlingSpec& s);  // damped settling before t = 0 (core/sim/settling.cpp)
  void reorder_by_cell();
  // the particle kinds as the grid's marks (ParticleKind is a byte, Wall = 1): the pair loop
  // skips the runs of the grid that hold no wall where it needs walls only
  const std::uint8_t* wall_marks() const {
    static_assert(sizeof(ParticleKind) == 1 && static_cast<int>(ParticleKind::Wall) == 1 &&
                  static_cast<int>(ParticleKind::Fluid) == 0);
    return reinterpret_cast<const std::uint8_t*>(P_.kind.data());
  }
  double stable_dt() const;
  void dt_bounds(double& viscous, double& other, StepLimit* other_limit = nullptr) const;
  void compile_rheology();
  void compile_wall_treatment();
  Vec<D> hydrostatic_gravity() const;
  Vec<D> balanced_gravity() const;  // hydrostatic_gravity() / M, core/scene/hydrostatic.hpp

  CaseSpec spec_;
  double dx_ = 0.0, h_ = 0.0, support_ = 3.0;
  ParticleSet<D> P_;
  CellGrid<D> grid_;
  std::vector<std::uint32_t> fluid_, strained_, wall_slots_, slot_of_id_;
  std::vector<std::int32_t> body_of_id_;  // the body (index into spec_.bodies) of each particle id
  std::size_t wall_count_ = 0;
  std::optional<WallSet<D>> walls_;
  std::optional<LennardJonesSpec> lj_;
  Vec<D> lo_, hi_;

  unsigned pair_mask_ = 0;
  unsigned implicit_mask_ = 0;  // the viscous terms the implicit solve took from the pair loop
  bool no_slip_extrapolation_ = false;  // Morris wall velocities (in whichever viscous term)
  PairForcesFn<D> pair_fn_ = nullptr;
  PairContext<D> pair_ctx_;
  PrePassContext<D> pre_ctx_;
  ShiftingContext<D> shift_ctx_;
  bool need_strain_ = false;    // strain-rate tensor pass (stress form, rheology, outputs)
  bool need_history_ = false;   // accumulated strain (recovery of rigidity, outputs)
  std::vector<std::unique_ptr<rheology::RheologyModel>> models_;
  rheology::RheologyPassContext<D> rheo_ctx_;
  rheology::ViscosityRange visc_range_;
  double viscosity_cap_ = 0.0;
  double dt_viscous_ = 0.0, dt_other_ = 0.0;
  StepLimit other_limit_ = StepLimit::MaxDt;  // which of CFL, force, dt_max set dt_other_
  StepLimit last_limit_ = StepLimit::Fixed;

  // pipeline modules (std::optional: absent modules do not exist at all)
  ModuleClock kick_drift_{"integrator.kick_drift"};
  ModuleClock neighbours_{"neighbour_search"};
  std::optional<ModuleClock> summation_, strain_, rheology_, strain_history_;
  ModuleClock eos_{"eos.tait"};
  ModuleClock pair_{"pair_forces"};
  std::optional<ModuleClock> wall_clock_, wall_pressure_, wall_velocity_;
  // the wall treatment (core/boundary/) and the velocity its velocity pass gives the viscous
  // terms, by slot (empty without that pass)
  std::unique_ptr<WallTreatment<D>> wall_treatment_;
  WallFieldContext<D> wall_ctx_;
  std::vector<Vec<D>> viscous_velocity_;
  std::vector<std::uint8_t> near_wall_;  // by slot, from the pair loop, for the wall pass
  std::optional<ModuleClock> shaking_;  // base shaking: sets the pair loop's body force
  bool shaking_active_ = true;
  double shaking_dt_cap_ = std::numeric_limits<double>::infinity();  // s
  ModuleClock kick_{"integrator.kick"};
  std::optional<ModuleClock> implicit_clock_;
  std::optional<ImplicitViscosity<D>> implicit_;
  ImplicitViscosityContext<D> implicit_ctx_;
  std::optional<ModuleClock> shifting_;  // after the kick and strain history
  // XSPH in the velocity (Liu & Liu 2003; core/physics/xsph.hpp): present only for that form,
  // which then drifts with v alone (xsph_drift_ = 0; 1 for eq. 4.1's position form)
  std::optional<ModuleClock> xsph_velocity_;
  double xsph_drift_ = 1.0;
  ModuleClock monitor_clock_{"monitors"};

  // The cluster loops' pair-list epoch (core/physics/cluster_pairs.hpp, PairListEpoch): the
  // skin (m; 0: lists formed every step), whether an epoch runs (false after the slots are
  // permuted or the state replaced), and the epoch both contexts get. P_.x_list holds its
  // first positions.
  double list_skin_ = 0.0;
  bool list_epoch_running_ = false;
  PairListEpoch<D> list_epoch_;
  // The largest squared move of a particle since the epoch's first positions, found by the
  // step's drift loop (walls do not move); negative where no drift found it, and the
  // evaluation looks over x itself (the first one, after settling, after a resume).
  double epoch_moved2_ = -1.0;
  bool pair_list_epoch_ends() const;  // by epoch_moved2_, before the evaluation
  void advance_pair_list_epoch();     // at each evaluation, after the grid (simulation_step.cpp)
  // the epoch into both cluster loops' contexts (at each evaluation, and at a resume inside
  // an epoch, whose lists the loops form again from the saved first positions)
  void publish_pair_list_epoch();

  double time_ = 0.0, last_dt_ = 0.0, dt_clamp_ = 0.0;
  // The round-off the sum of the steps has not yet put into time_ (Kahan 1965's compensated
  // summation, advance_time): 10^4 fixed steps of 1e-4 s reach 1 s, not 0.9999999999999062,
  // so that the snapshots of a fixed-step run carry the times they were asked for. A step
  // clamped onto an output time (clamp_next_dt: dt = target - time()) is added plainly, which
  // lands on the target exactly, and the carry starts again from there.
  double time_carry_ = 0.0;
  void advance_time(double dt, bool clamped) {
    if (clamped) {
      time_ += dt, time_carry_ = 0.0;
      return;
    }
    const double y = dt - time_carry_, t = time_ + y;
    time_carry_ = (t - time_) - y;
    time_ = t;
  }
  std::string settling_summary_;
  long steps_ = 0;
  static constexpr int kReorderInterval = 16;  // the fewest steps between memory reorders by cell
  // The step whose memory reorder (reorder_by_cell) was the last: the next comes at least
  // kReorderInterval steps later, on a step where the pair lists' epoch ends anyway (the
  // reorder permutes the slots the lists name), so that it forms no list of its own.
  long last_reorder_step_ = 0;
  MonitorValues monitors_;
  WallCrossing last_crossing_;

 public:
  // Checkpoints (core/sim/CHECKPOINTS.md, defined in simulation_state.cpp): everything a
  // step reads from the steps before it, so that a resumed run is bit-identical to one
  // that never stopped. load_state() expects a Simulation just built from the same case.
  void save_state(CheckpointWriter& out) const;
  void load_state(const CheckpointReader& in);

 private:
  void index_slots();  // fluid_, strained_, wall_slots_, slot_of_id_ from the current slots
};

}  // namespace liqsph
