#include "core/sim/finite_guard.hpp"

#include <cmath>
#include <string>

namespace liqsph {

namespace {

StopReason reason(long bad, double time, long step, const std::string& first) {
  StopReason r{"non_finite", static_cast<double>(bad), 0.0, time, step, {}};
  r.message = first + (bad > 1 ? " (" + std::to_string(bad) + " non-finite values in all)" : std::string()) +
              " at t = " + std::to_string(time) + " s (step " + std::to_string(step) +
              "); it is not written to the results";
  return r;
}

}  // namespace

std::optional<StopReason> non_finite_in(const SnapshotView& snap) {
  long bad = 0;
  std::string first;
  for (const auto& f : snap.fields) {
    const std::size_t n = f.count * static_cast<std::size_t>(f.components);
    for (std::size_t k = 0; k < n; ++k) {
      if (std::isfinite(f.data[k])) continue;
      if (bad++ == 0)  // rows are in original-id order: the row is the particle id
        first = "non-finite " + f.name + " (" + std::to_string(f.data[k]) + ") of particle " +
                std::to_string(k / static_cast<std::size_t>(f.components)) + " in the snapshot";
    }
  }
  if (bad == 0) return std::nullopt;
  return reason(bad, snap.time, snap.step, first);
}

std::optional<StopReason> non_finite_in(const std::vector<ProbeSample>& samples,
                                        const std::vector<ProbeLayout>& layouts, long step) {
  long bad = 0;
  std::string first;
  double time = samples.empty() ? 0.0 : samples.front().time;
  for (const auto& s : samples) {
    for (std::size_t k = 0; k < s.values.size(); ++k) {
      if (std::isfinite(s.values[k])) continue;
      if (bad++ == 0) {
        time = s.time;
        std::string quantity = "value " + std::to_string(k);
        if (s.probe < layouts.size()) {
          std::size_t at = 0;
          for (const auto& q : layouts[s.probe].quantities) {
            if (k < at + static_cast<std::size_t>(q.width)) {
              quantity = q.name;
              break;
            }
            at += static_cast<std::size_t>(q.width);
          }
        }
        first = "non-finite " + quantity + " (" + std::to_string(s.values[k]) + ") of probe '" +
                (s.probe < layouts.size() ? layouts[s.probe].name : std::to_string(s.probe)) + "'";
      }
    }
  }
  if (bad == 0) return std::nullopt;
  return reason(bad, time, step, first);
}

}  // namespace liqsph
