// Simulation<D>::settle: a damped settling before t = 0 (numerics.initial_settling).
//
// The balanced hydrostatic start (core/scene/hydrostatic.hpp) leaves the interior and the
// rows by the walls at round-off, but no profile balances the free-surface rows (half a
// kernel: 0.1 g in a tank) or the wall corners; released, they send a transient of about
// 2e-2 sqrt(g H) through still water (bench/RESULTS.md). Dynamic relaxation lets them find
// their equilibrium first: the ordinary steps, with every fluid velocity damped by
// exp(-dt / tau) after each (a drag -v/tau, as in Monaghan 1994's damped start of a tank at
// rest), then the run starts at rest from where the particles came to rest: time, steps,
// velocities, displacements and accumulated strains back to zero, forces evaluated again.
//
// "auto" (the JSON default) settles only a scene that starts at rest in equilibrium
// (at_rest_reason), and gives up as soon as a particle has moved give_up_move spacings:
// then the scene was not at rest after all (a dam-break column whose face the test let
// through, a slope that creeps), and the built state comes back exactly as it was.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/sim/cancel.hpp"
#include "core/sim/simulation.hpp"

namespace liqsph {

namespace {
std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", v);
  return b;
}
}  // namespace

// Why the built state is not a scene at rest in equilibrium ("" when it is), from the
// forces of the constructor's evaluation (gravity on, no body moving or with initial
// fields): the fluid's median net acceleration below 1e-3 g (the interior balanced: a
// slope of 0.1 % or a driven flow is not) and no particle above 0.5 g across gravity (a
// free face is not: a dam-break column's face feels 20-30 g, while the corners where a
// tank's free surface meets its walls feel about 0.06 g, in 2D and in 3D).
template <int D>
std::string Simulation<D>::at_rest_reason() const {
  const Vec<D> g = to_vec<D>(spec_.gravity);
  const double gn = g.norm();
  if (!(gn > 0)) return "no gravity";
  for (const auto& b : spec_.bodies) {  // a moving wall drives the fluid too
    if (b.initial) return "body '" + b.name + "' has initial fields";
    if (to_vec<D>(b.velocity).squaredNorm() > 0) return "body '" + b.name + "' moves";
  }
  if (fluid_.empty()) return "no fluid";
  const Vec<D> e = g / gn;
  std::vector<double> net;
  net.reserve(fluid_.size());
  double across = 0.0;
  for (auto i : fluid_) {
    const Vec<D> a = P_.a[i];
    net.push_back(a.norm() / gn);
    across = std::max(across, (a - a.dot(e) * e).norm() / gn);
  }
  const auto mid = net.begin() + static_cast<std::ptrdiff_t>(net.size() / 2);
  std::nth_element(net.begin(), mid, net.end());
  if (*mid > 1e-3) return "the median net force is " + fmt(*mid) + " g (a flow, not a scene at rest)";
  if (across > 0.5) return "a particle feels " + fmt(across) + " g across gravity (a free face)";
  return "";
}

template <int D>
void Simulation<D>::settle(const SettlingSpec& s) {
  // auto: the constructor's state to come back to, forces and wall fields included (the
  // walls' masses and pressures are those its evaluation left, so nothing is re-evaluated)
  std::optional<ParticleSet<D>> built;
  const MonitorValues built_monitors = monitors_;
  const rheology::ViscosityRange built_visc = visc_range_;
  const WallCrossing built_crossing = last_crossing_;
  const double built_dt_viscous = dt_viscous_, built_dt_other = dt_other_;
  if (s.automatic) {
    if (const std::string why = at_rest_reason(); !why.empty()) {
      settling_summary_ = "auto: not settled (" + why + ")";
      return;
    }
    built = P_;
  }
  // The settling is under gravity alone: base shaking starts at t = 0.
  shaking_active_ = false;
  apply_base_motion(0.0);
  const double tol = 1e-12 * std::max(1.0, s.duration);
  const double give_up = s.give_up_move * dx_;
  std::string gave_up;
  while (time_ < s.duration - tol) {
    if ((steps_ & 255) == 0) poll_cancel();
    if (const auto stop = step()) {
      if (!s.automatic)
        throw CaseError("/numerics/initial_settling",
                        "the settling before t = 0 stopped at " + std::to_string(time_) + " s: " + stop->message);
      gave_up = "it stopped at " + fmt(time_) + " s: " + stop->message;
      break;
    }
    const double f = std::exp(-last_dt_ / s.damping_time);
    double moved = 0.0;
    for (auto i : fluid_) {
      P_.v[i] *= f;
      P_.v_eval[i] = P_.v[i];
      moved = std::max(moved, P_.disp[i].norm());
    }
    if (s.automatic && moved > give_up) {
      gave_up = "a particle moved " + fmt(moved / dx_) + " spacings by " + fmt(time_) + " s";
      break;
    }
  }
  shaking_active_ = true;
  apply_base_motion(0.0);
  if (!gave_up.empty()) {
    P_ = std::move(*built);  // the built state, slots and all (as load_state restores one)
    index_slots();
    list_epoch_running_ = false;
    grid_.build(P_.x, wall_marks());
    time_ = 0.0, time_carry_ = 0.0;
    steps_ = 0, last_reorder_step_ = 0;
    last_dt_ = 0.0;
    monitors_ = built_monitors;
    visc_range_ = built_visc;
    last_crossing_ = built_crossing;
    dt_viscous_ = built_dt_viscous, dt_other_ = built_dt_other;
    // the module clocks keep the abandoned settling's seconds: it was work this run did
    settling_summary_ = "auto: given up (" + gave_up + "), the run starts from the built state";
    return;
  }
  double moved = 0.0;
  for (auto i : fluid_) {
    moved = std::max(moved, P_.disp[i].norm());
    P_.rho_eval[i] = P_.rho[i];  // as the constructor leaves them: the state, not a predictor
    P_.v[i] = P_.v_eval[i] = Vec<D>::Zero();
    P_.disp[i] = Vec<D>::Zero();
    if (!P_.strain.empty()) P_.strain[i].setZero();
  }
  settling_summary_ = std::string(s.automatic ? "auto: " : "") + "settled for " + fmt(time_) + " s in " +
                      std::to_string(steps_) + " steps (largest move " + fmt(moved / dx_) + " spacings)";
  time_ = 0.0, time_carry_ = 0.0;
  steps_ = 0, last_reorder_step_ = 0;
  evaluate_forces();  // a^0, drho^0 of the settled state at rest
}

template void Simulation<2>::settle(const SettlingSpec&);
template void Simulation<3>::settle(const SettlingSpec&);
template std::string Simulation<2>::at_rest_reason() const;
template std::string Simulation<3>::at_rest_reason() const;

}  // namespace liqsph
