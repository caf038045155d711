#pragma once
// The run's ViscosityReport (core/results.hpp), kept up step by step (issue 13 §3, out of
// run_dim): the range of mu_eff a rheology gave, how often the viscous time-step bound set
// the step (adaptive) or was exceeded by it (fixed), and what set each step's size.
#include <algorithm>
#include <limits>

#include "core/results.hpp"
#include "core/sim/simulation.hpp"

namespace liqsph {

template <int D>
void viscosity_report_start(ViscosityReport& vr, const Simulation<D>& sim) {
  vr.rheology = sim.has_rheology();
  vr.cap = sim.viscosity_cap();
  vr.min = sim.viscosity_range().min;
  vr.max = sim.viscosity_range().max;
  vr.viscous_dt_min = vr.other_dt_min = std::numeric_limits<double>::infinity();
}

template <int D>
void viscosity_report_step(ViscosityReport& vr, TimeStepReport& steps, const Simulation<D>& sim, bool adaptive) {
  const auto& range = sim.viscosity_range();
  if (vr.rheology) {
    vr.min = std::min(vr.min, range.min);
    vr.max = std::max(vr.max, range.max);
    vr.max_capped = std::max(vr.max_capped, range.capped);
  }
  const double dv = sim.last_viscous_dt_bound(), other = sim.last_other_dt_bound();
  vr.viscous_dt_min = std::min(vr.viscous_dt_min, dv);
  vr.other_dt_min = std::min(vr.other_dt_min, other);
  if (adaptive ? dv < other : sim.last_dt() > dv) ++vr.viscous_limited_steps;
  steps.count(sim.last_step_limit());
}

// The implicit solve's CG work, at the end of a session.
template <int D>
void viscosity_report_finish(ViscosityReport& vr, const Simulation<D>& sim) {
  if (!sim.implicit_viscosity()) return;
  const ImplicitViscosityStats st = sim.implicit_viscosity_stats();
  vr.implicit_solver = true;
  vr.solves = st.solves;
  vr.solver_iterations = st.iterations;
  vr.solver_max_iterations = st.max_iterations;
  vr.solver_unconverged = st.unconverged;
}

}  // namespace liqsph
