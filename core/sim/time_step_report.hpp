#pragma once
// What set each step's size (issue 10 §2: "mean dt and what bounded it"). An adaptive step
// is the least of the Morris et al. (1997) bounds (eqs. 9-11: acoustic CFL, force, viscous
// diffusion) and numerics.time_step.dt_max; any step may be shortened to land on an output
// time. Counted over a run, the most frequent limit is the one that sets its cost.
#include <array>
#include <cstddef>

namespace liqsph {

enum class StepLimit { Fixed, Cfl, Force, Viscous, MaxDt, Output };
inline constexpr std::size_t kStepLimits = 6;

inline const char* step_limit_name(StepLimit l) {
  switch (l) {
    case StepLimit::Fixed: return "fixed";
    case StepLimit::Cfl: return "CFL";
    case StepLimit::Force: return "force";
    case StepLimit::Viscous: return "viscous";
    case StepLimit::MaxDt: return "dt_max";
    case StepLimit::Output: return "output";
  }
  return "fixed";
}

struct TimeStepBounds {
  double cfl = 0, force = 0, viscous = 0, dt_max = 0;  // s

  // The least of dt_max, CFL and force (the viscous bound too when `with_viscous`), and which
  // it is; ties go to the one listed first.
  double least(StepLimit& which, bool with_viscous = true) const {
    double dt = dt_max;
    which = StepLimit::MaxDt;
    if (cfl < dt) dt = cfl, which = StepLimit::Cfl;
    if (force < dt) dt = force, which = StepLimit::Force;
    if (with_viscous && viscous < dt) dt = viscous, which = StepLimit::Viscous;
    return dt;
  }
};

struct TimeStepReport {
  std::array<long, kStepLimits> steps{};  // indexed by StepLimit

  void count(StepLimit l) { ++steps[static_cast<std::size_t>(l)]; }
  long of(StepLimit l) const { return steps[static_cast<std::size_t>(l)]; }
  // The limit that set most steps; steps shortened for an output count only when nothing
  // else set any (they are a handful per output time).
  StepLimit dominant() const {
    StepLimit best = StepLimit::Fixed;
    long most = -1;
    for (std::size_t k = 0; k < kStepLimits; ++k)
      if (static_cast<StepLimit>(k) != StepLimit::Output && steps[k] > most) most = steps[k], best = static_cast<StepLimit>(k);
    return most > 0 ? best : (steps[static_cast<std::size_t>(StepLimit::Output)] > 0 ? StepLimit::Output : StepLimit::Fixed);
  }
};

}  // namespace liqsph
