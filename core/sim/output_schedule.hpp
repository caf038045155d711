#pragma once
// When a run writes what (issue 13 §3, out of run_dim): probe records every
// output.probe_interval, snapshots at output.snapshot_times, and the buffering that hands
// probe records to the sink in batches. take() writes what is due at the simulation's time;
// a record or snapshot holding a non-finite value is not written, and its reason comes back
// so that the run stops as unstable.
#include <algorithm>
#include <chrono>
#include <cstddef>
#include <optional>
#include <vector>

#include "core/results.hpp"
#include "core/sim/finite_guard.hpp"
#include "core/sim/probes.hpp"
#include "core/sim/simulation.hpp"
#include "core/sim/snapshot_builder.hpp"

namespace liqsph {

// The first probe time on the `interval` grid after `last` that lies beyond t - tol (the
// sample at t was just taken), or t itself where interval <= 0 (a probe every step).
// Computed in one jump, not by stepping interval at a time: an interval far below the step
// (1e-20, a denormal) would take ~t/interval additions, or never advance once
// last + interval == last. Where rounding makes no progress the answer is t: "every step".
double next_probe_after(double last, double interval, double t, double tol);

template <int D>
class OutputSchedule {
 public:
  using clock = std::chrono::steady_clock;

  // min_dt: the smallest step the run may take (the tolerance of "due" when steps are tiny);
  // flush_s: hand buffered probe records over after this much wall time (0: only by size).
  OutputSchedule(const CaseSpec& spec, ProbeRecorder<D>& probes, SnapshotBuilder<D>& snapshots, ResultSink& sink,
                 const RunHeader& header, double min_dt, double flush_s)
      : spec_(spec), probes_(probes), snapshots_(snapshots), sink_(sink), header_(header), min_dt_(min_dt),
        flush_s_(flush_s), snap_times_(spec.output.snapshot_times) {
    std::sort(snap_times_.begin(), snap_times_.end());
  }

  // Writes the outputs due at sim.time(), and a snapshot anyway when force_snapshot.
  std::optional<StopReason> take(Simulation<D>& sim, bool force_snapshot) {
    const double t = sim.time();
    const double tol = 0.5 * std::max(sim.last_dt(), min_dt_);
    if (t >= next_probe - tol) {
      std::vector<ProbeSample> fresh;  // whole records only reach `pending_`
      probes_.sample(sim, fresh);  // a force probe re-runs the pair loop
      if (auto bad = non_finite_in(fresh, header_.probes, sim.steps())) return bad;
      for (auto& f : fresh) {
        pending_values_ += f.values.size();
        pending_.push_back(std::move(f));
      }
      next_probe = next_probe_after(next_probe, spec_.output.probe_interval, t, tol);
      // 256 records or 1 Mi values (8 MiB), whichever comes first, so wide line probes do
      // not pile up in memory; and after flush_s of wall time, so a slow run's samples
      // still arrive live
      if (pending_.size() >= 256 || pending_values_ >= (std::size_t{1} << 20) || flush_due()) flush();
    }
    bool snapped = false;
    while (next_snapshot < snap_times_.size() && t >= snap_times_[next_snapshot] - tol) {
      ++next_snapshot;
      snapped = true;
    }
    if (snapped || force_snapshot) {
      flush();
      const SnapshotView snap = snapshots_.build(sim);
      if (auto bad = non_finite_in(snap)) return bad;
      sink_.snapshot(snap);
      last_snapshot_step_ = sim.steps();
    }
    return std::nullopt;
  }

  void flush() {
    if (!pending_.empty()) sink_.probe_samples(pending_);
    pending_.clear();
    pending_values_ = 0;
    last_flush_ = clock::now();
  }

  // The time the next step should not step over: the next snapshot time, or `end`.
  double next_target(double end) const {
    return next_snapshot < snap_times_.size() ? std::min(end, snap_times_[next_snapshot]) : end;
  }
  // A snapshot was written at this step of this session.
  bool snapshot_at(long step) const { return last_snapshot_step_ == step; }

  // Carried across a checkpoint (core/sim/run.cpp's run state).
  std::size_t next_snapshot = 0;
  double next_probe = 0.0;

 private:
  bool flush_due() const {
    return flush_s_ > 0 && std::chrono::duration<double>(clock::now() - last_flush_).count() >= flush_s_;
  }

  const CaseSpec& spec_;
  ProbeRecorder<D>& probes_;
  SnapshotBuilder<D>& snapshots_;
  ResultSink& sink_;
  const RunHeader& header_;
  double min_dt_, flush_s_;
  std::vector<double> snap_times_;
  std::vector<ProbeSample> pending_;
  std::size_t pending_values_ = 0;
  clock::time_point last_flush_ = clock::now();
  long last_snapshot_step_ = -1;  // the step of the newest snapshot written this session
};

}  // namespace liqsph
