// Simulation<D>: one time step (see simulation.hpp for the scheme) and its time-step control.
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "core/parallel_loops.hpp"
#include "core/physics/tait.hpp"
#include "core/sim/simulation.hpp"

namespace liqsph {

// A new epoch of the pair lists where none runs (the first evaluation, or the slots
// permuted: reorder_by_cell), or where a particle has moved half the skin since the epoch's
// first positions: two particles then close by at most the skin, which the lists' reach
// covers. A wrap across a periodic side is a jump of a period, so it starts one too (the
// lists hold the image shifts). The largest displacement is a max: the same on any thread
// count, and the same whether the drift loop found it (epoch_moved2_: the fluid alone, as
// walls do not move) or the loop below (every particle), so a resumed run starts its
// epochs on the same steps (P_.x_list is saved).
template <int D>
bool Simulation<D>::pair_list_epoch_ends() const {
  if (list_skin_ <= 0 || !list_epoch_running_ || P_.x_list.size() != P_.x.size()) return true;
  double worst = epoch_moved2_;
  if (worst < 0) {
    const std::vector<Vec<D>>& x = P_.x;
    const std::vector<Vec<D>>& first = P_.x_list;
    const std::int64_t n = static_cast<std::int64_t>(x.size());
    worst = 0.0;
#pragma omp parallel for schedule(static) reduction(max : worst) if (n >= kLightLoopMinParallel)
    for (std::int64_t i = 0; i < n; ++i) worst = std::max(worst, (x[i] - first[i]).squaredNorm());
  }
  return worst > 0.25 * list_skin_ * list_skin_;
}

template <int D>
void Simulation<D>::advance_pair_list_epoch() {
  if (list_skin_ <= 0) return;
  const bool starts = pair_list_epoch_ends();
  epoch_moved2_ = -1.0;
  if (starts) {
    P_.x_list = P_.x;
    ++list_epoch_.epoch;
    list_epoch_running_ = true;
  }
  publish_pair_list_epoch();
}

template <int D>
void Simulation<D>::publish_pair_list_epoch() {
  list_epoch_.x = &P_.x_list;
  list_epoch_.skin = list_skin_;
  pair_ctx_.list_epoch = list_epoch_;
  pre_ctx_.list_epoch = list_epoch_;
}

template <int D>
void Simulation<D>::evaluate_forces() {
  neighbours_.run([&] {
    grid_.build(P_.x, wall_marks());
    advance_pair_list_epoch();
  });
  if (summation_) summation_->run([&] { summation_density<D>(pre_ctx_); });
  if (wall_velocity_) wall_velocity_->run([&] { wall_treatment_->velocity_pass(wall_ctx_); });
  if (strain_) strain_->run([&] { strain_rate<D>(pre_ctx_); });
  eos_.run([&] {
    const std::int64_t n = static_cast<std::int64_t>(fluid_.size());
#pragma omp parallel for schedule(static) if (n >= kLightLoopMinParallel)
    for (std::int64_t k = 0; k < n; ++k) {
      const auto i = fluid_[k];
      P_.p[i] = tait_pressure(P_.rho_eval[i], P_.rho0[i], P_.B[i], P_.gamma[i]);  // eq. 3.23
    }
  });
  if (rheology_) rheology_->run([&] { visc_range_ = rheology::update_viscosity<D>(rheo_ctx_); });
  if (wall_pressure_) {
    wall_pressure_->run([&] {
      wall_ctx_.gravity = pair_ctx_.gravity;  // g - a(t) with base shaking
      wall_treatment_->field_pass(wall_ctx_);
    });
  }
  pair_.run([&] { pair_fn_(pair_ctx_); });
  if (wall_clock_) {
    wall_clock_->run([&] {
      WallPassContext<D> wc{&P_, &fluid_, &*walls_, lj_, dx_, pair_ctx_.near_wall};
      last_crossing_ = wall_pass<D>(wc);
    });
  }
}

template <int D>
void Simulation<D>::apply_base_motion(double t) {
  if (!shaking_) return;
  shaking_->run([&] {
    Vec<D> g = to_vec<D>(spec_.gravity);
    if (shaking_active_) {
      const ShakePoint a = base_acceleration(*spec_.base_shaking, t);
      for (int d = 0; d < D; ++d) g[d] -= a[d];
    }
    pair_ctx_.gravity = g;
  });
}

template <int D>
TimeStepBounds Simulation<D>::time_step_bounds() const {
  const TimeStepSpec& ts = spec_.time_step;
  // Morris et al. 1997 (eqs. 9-11): CFL on c (+ the flow speed, for safety in fast
  // free-surface flows), the force condition and the viscous diffusion condition. With a
  // rheology nu_max is the largest mu_eff / rho: the regularisation cap sets it.
  const MonitorValues& m = monitors_;
  constexpr double inf = std::numeric_limits<double>::infinity();
  TimeStepBounds b;
  b.dt_max = std::min(ts.dt_max, shaking_dt_cap_);
  b.cfl = m.max_sound_speed + m.max_speed > 0 ? ts.cfl * h_ / (m.max_sound_speed + m.max_speed) : inf;
  b.force = m.max_acceleration > 0 ? ts.force * std::sqrt(h_ / m.max_acceleration) : inf;
  // the implicit solve is unconditionally stable in the viscous term: no viscous bound
  b.viscous = m.max_kinematic_viscosity > 0 && !implicit_ ? ts.viscous * h_ * h_ / m.max_kinematic_viscosity : inf;
  return b;
}

template <int D>
void Simulation<D>::dt_bounds(double& viscous, double& other, StepLimit* other_limit) const {
  const TimeStepBounds b = time_step_bounds();
  viscous = b.viscous;
  StepLimit limit;
  other = b.least(limit, false);
  if (other_limit) *other_limit = limit;
}

template <int D>
double Simulation<D>::stable_dt() const {
  if (!spec_.time_step.adaptive) return spec_.time_step.fixed_dt;
  double viscous = 0.0, other = 0.0;
  dt_bounds(viscous, other);
  return std::min(viscous, other);
}

template <int D>
double Simulation<D>::next_dt() const {
  return stable_dt();
}

template <int D>
std::optional<StopReason> Simulation<D>::step() {
  dt_bounds(dt_viscous_, dt_other_, &other_limit_);
  double dt = stable_dt();
  last_limit_ = !spec_.time_step.adaptive ? StepLimit::Fixed : dt_viscous_ < dt_other_ ? StepLimit::Viscous : other_limit_;
  if (dt_clamp_ > 0 && dt_clamp_ < dt) dt = dt_clamp_, last_limit_ = StepLimit::Output;
  dt_clamp_ = 0.0;
  if (spec_.time_step.adaptive && dt < spec_.time_step.dt_min) {
    StopReason r{"time_step", dt, spec_.time_step.dt_min, time_, steps_, {}};
    r.message = "the stable time step " + std::to_string(dt) + " s fell below dt_min at t = " +
                std::to_string(time_) + " s (step " + std::to_string(steps_) + ")";
    return r;
  }
  const bool continuity = (pair_mask_ & kContinuity) != 0;
  const std::int64_t n = static_cast<std::int64_t>(fluid_.size());
  const double half = 0.5 * dt;

  // x^{n+1} = x^n + dt (v + xsph) (eq. 4.1; dt v alone in the velocity form), with the
  // periodic wrap
  auto drift = [&](std::uint32_t i) {
    const Vec<D> move = dt * (P_.v[i] + xsph_drift_ * P_.xsph[i]);
    P_.x[i] += move;
    P_.disp[i] += move;
    for (int d = 0; d < D; ++d) {
      if (!spec_.periodic[d]) continue;
      const double L = hi_[d] - lo_[d];
      if (P_.x[i][d] < lo_[d]) P_.x[i][d] += L;
      else if (P_.x[i][d] >= hi_[d]) P_.x[i][d] -= L;
    }
  };

  // The pair lists' epoch check (pair_list_epoch_ends) from the drift loop, which has each
  // moved x at hand: one pass over the particles fewer
  const bool track_moves = list_skin_ > 0 && list_epoch_running_ && P_.x_list.size() == P_.x.size();
  // (into the loop's own copy m of the reduction: a lambda's capture would be the shared one)
  double moved2 = 0.0;
  auto moved = [&](double& m, std::uint32_t i) {
    if (track_moves) m = std::max(m, (P_.x[i] - P_.x_list[i]).squaredNorm());
  };

  if (!implicit_) {
    kick_drift_.run([&] {
#pragma omp parallel for schedule(static) reduction(max : moved2) if (n >= kLightLoopMinParallel)
      for (std::int64_t k = 0; k < n; ++k) {
        const auto i = fluid_[k];
        P_.v[i] += half * P_.a[i];
        drift(i);
        moved(moved2, i);
        P_.v_eval[i] = P_.v[i] + half * P_.a[i];
        if (continuity) {
          P_.rho[i] += half * P_.drho[i];
          P_.rho_eval[i] = P_.rho[i] + half * P_.drho[i];
        }
      }
    });
  } else {
    // half kick with the non-viscous a^n, then the viscous solve over dt/2 at x^n (its grid
    // and mu_eff are the last force evaluation's), then the drift with the solved velocity:
    // an arrested body does not drift by dt^2/2 times the force its viscous stress balances.
    // The forces are evaluated with the predicted v* = 2 v^{n+1/2} - v^n, not v^{n+1/2} +
    // dt/2 a^n (which would carry the dt/2 a^n that the viscosity cancels into the strain
    // rate) nor v^{n+1/2} (continuity half a step behind the pressure: unstable acoustics).
    implicit_clock_->run([&] {
#pragma omp parallel for schedule(static) if (n >= kLightLoopMinParallel)
      for (std::int64_t k = 0; k < n; ++k) {
        const auto i = fluid_[k];
        P_.v_eval[i] = P_.v[i];  // v^n, for the predictor below
        P_.v[i] += half * P_.a[i];
      }
      implicit_->solve(implicit_ctx_, half);
    });
    kick_drift_.run([&] {
#pragma omp parallel for schedule(static) reduction(max : moved2) if (n >= kLightLoopMinParallel)
      for (std::int64_t k = 0; k < n; ++k) {
        const auto i = fluid_[k];
        drift(i);
        moved(moved2, i);
        // v* = v^{n+1/2} + (v^{n+1/2} - v^n): the explicit predictor v^{n+1/2} + dt/2 a^n
        // with the viscous part of the half step included
        P_.v_eval[i] = 2.0 * P_.v[i] - P_.v_eval[i];
        if (continuity) {
          P_.rho[i] += half * P_.drho[i];
          P_.rho_eval[i] = P_.rho[i] + half * P_.drho[i];
        }
      }
    });
  }
  if (track_moves) epoch_moved2_ = moved2;
  // The memory reorder permutes the slots, which ends the lists' epoch: it waits for a step
  // where the epoch ends anyway (every kReorderInterval steps without a skin). Within an
  // epoch no particle moves more than half the skin, so the order by cell stays as good.
  if (steps_ + 1 - last_reorder_step_ >= kReorderInterval && pair_list_epoch_ends()) {
    neighbours_.run([&] { reorder_by_cell(); });
    last_reorder_step_ = steps_ + 1;
  }

  apply_base_motion(time_ + dt);  // the forces below are those at t^{n+1}
  evaluate_forces();

  // v^{n+1} = v^{n+1/2} + dt/2 a^{n+1}, and the density likewise (continuity)
  auto kick = [&](std::uint32_t i) {
    P_.v[i] += half * P_.a[i];
    if (continuity)
      P_.rho[i] += half * P_.drho[i];
    else
      P_.rho[i] = P_.rho_eval[i];
    P_.v_eval[i] = P_.v[i];
    P_.rho_eval[i] = P_.rho[i];
  };
  // The stability monitors' parts of particle i, into the loop's own copies of the
  // reductions (passed in: a lambda's capture would be the shared ones)
  auto watch = [&](std::uint32_t i, double& dev, double& speed2, double& acc2, double& cmax, double& numax, long& bad,
                   long& outside) {
    const double r = P_.rho[i];
    if (!std::isfinite(r) || !P_.x[i].allFinite() || !P_.v[i].allFinite()) {
      ++bad;
      return;
    }
    dev = std::max(dev, std::abs(r / P_.rho0[i] - 1.0));
    speed2 = std::max(speed2, P_.v[i].squaredNorm());
    acc2 = std::max(acc2, P_.a[i].squaredNorm());
    cmax = std::max(cmax, P_.c0[i]);
    numax = std::max(numax, P_.mu[i] / r);
    for (int d = 0; d < D; ++d)
      if (!spec_.periodic[d] && (P_.x[i][d] < lo_[d] || P_.x[i][d] > hi_[d])) {
        ++outside;
        break;
      }
  };
  double dev = 0, speed2 = 0, acc2 = 0, cmax = 0, numax = 0;
  long bad = 0, outside = 0;
  // Where nothing between the kick and the monitors moves the particles (no implicit solve,
  // XSPH velocity, strain history or shifting) and the loops are worth a team, both share
  // one parallel region: each thread watches the particles it has just kicked (the same
  // static schedule), so they need no barrier between them, and the team is woken once
  // fewer per step, which costs tens of microseconds with OMP_WAIT_POLICY=passive
  // (issue 15). Both clocks are read on the master thread: the monitors' then includes the
  // wait at the region's end for the other threads.
  const bool kick_and_watch = !implicit_ && !xsph_velocity_ && !strain_history_ && !shifting_ &&
                              n >= kLightLoopMinParallel && omp_get_max_threads() > 1;
  if (kick_and_watch) {
    using Clock = std::chrono::steady_clock;
    const auto t0 = Clock::now();
    auto t1 = t0;
#pragma omp parallel
    {
#pragma omp for schedule(static) nowait
      for (std::int64_t k = 0; k < n; ++k) kick(fluid_[k]);
#pragma omp master
      t1 = Clock::now();
      // (nowait: the region's end is the barrier after which the reductions hold)
#pragma omp for schedule(static) nowait reduction(max : dev, speed2, acc2, cmax, numax) reduction(+ : bad, outside)
      for (std::int64_t k = 0; k < n; ++k) watch(fluid_[k], dev, speed2, acc2, cmax, numax, bad, outside);
    }
    kick_.add(std::chrono::duration<double>(t1 - t0).count());
    monitor_clock_.add(std::chrono::duration<double>(Clock::now() - t1).count());
  } else {
    kick_.run([&] {
#pragma omp parallel for schedule(static) if (n >= kLightLoopMinParallel)
      for (std::int64_t k = 0; k < n; ++k) kick(fluid_[k]);
    });
  }
  if (implicit_) {  // the second viscous half step, at x^{n+1} with mu_eff of this step
    implicit_clock_->run([&] {
      implicit_->solve(implicit_ctx_, half);
#pragma omp parallel for schedule(static) if (n >= kLightLoopMinParallel)
      for (std::int64_t k = 0; k < n; ++k) P_.v_eval[fluid_[k]] = P_.v[fluid_[k]];
    });
  }

  // The velocity form (Liu & Liu 2003): v^{n+1} += xsph, from the velocities this step's
  // forces were evaluated with.
  if (xsph_velocity_) {
    xsph_velocity_->run([&] {
#pragma omp parallel for schedule(static) if (n >= kLightLoopMinParallel)
      for (std::int64_t k = 0; k < n; ++k) {
        const auto i = fluid_[k];
        P_.v[i] += P_.xsph[i];
        P_.v_eval[i] = P_.v[i];
      }
    });
  }
  if (strain_history_) strain_history_->run([&] { rheology::accumulate_strain<D>(rheo_ctx_, dt); });
  // Particle shifting (Lind et al. 2012) moves x^{n+1} only; a^{n+1}, drho^{n+1} stay those
  // evaluated before the shift, as in DualSPHysics, and the next step's search sees it.
  if (shifting_) shifting_->run([&] { shift_particles<D>(shift_ctx_, dt, lo_, hi_, spec_.periodic); });

  advance_time(dt, last_limit_ == StepLimit::Output);
  ++steps_;
  last_dt_ = dt;

  auto publish = [&] {
    monitors_ = {dev, std::sqrt(speed2), std::sqrt(acc2), cmax, numax, bad, outside, last_crossing_.count};
    // A fixed dt against the explicit viscous limit h^2 / nu_max (adaptive steps obey it).
    // (not with the implicit solve, which has no such limit)
    if (!spec_.time_step.adaptive && !implicit_) monitors_.viscous_dt_ratio = dt * numax / (h_ * h_);
  };
  if (kick_and_watch) {
    publish();
  } else {
    monitor_clock_.run([&] {
#pragma omp parallel for schedule(static) if (n >= kLightLoopMinParallel) reduction(max : dev, speed2, acc2, cmax, numax) reduction(+ : bad, outside)
      for (std::int64_t k = 0; k < n; ++k) watch(fluid_[k], dev, speed2, acc2, cmax, numax, bad, outside);
      publish();
    });
  }
  return check_limits(monitors_, spec_.limits, time_, steps_);
}

// The class is instantiated in simulation_setup.cpp; these are the members defined here.
#define LIQSPH_STEP_MEMBERS(D)                                     \
  template void Simulation<D>::evaluate_forces();                  \
  template void Simulation<D>::apply_base_motion(double);          \
  template double Simulation<D>::stable_dt() const;                \
  template TimeStepBounds Simulation<D>::time_step_bounds() const; \
  template double Simulation<D>::next_dt() const;                  \
  template std::optional<StopReason> Simulation<D>::step();        \
  template void Simulation<D>::publish_pair_list_epoch();          \
  template bool Simulation<D>::pair_list_epoch_ends() const;
LIQSPH_STEP_MEMBERS(2)
LIQSPH_STEP_MEMBERS(3)
#undef LIQSPH_STEP_MEMBERS

}  // namespace liqsph
