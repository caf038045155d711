#include "core/physics/base_shaking.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace liqsph {

namespace {

// Half-cosine taper (Tukey window): 0 -> 1 over the first `ramp` seconds, 1 -> 0 over the
// last; w = 1 in between.
double taper(double tp, double duration, double ramp) {
  if (!(ramp > 0)) return 1.0;
  const double edge = std::min(tp, duration - tp);
  if (edge >= ramp) return 1.0;
  return 0.5 * (1.0 - std::cos(std::numbers::pi * std::max(edge, 0.0) / ramp));
}

ShakePoint sinusoid_at(const SinusoidShaking& s, double tp) {
  if (tp < 0.0 || tp > s.duration) return {};
  const double f = taper(tp, s.duration, s.ramp) * std::sin(2.0 * std::numbers::pi * s.frequency * tp + s.phase);
  return {f * s.amplitude[0], f * s.amplitude[1], f * s.amplitude[2]};
}

ShakePoint record_at(const RecordShaking& r, double tp) {
  const auto& t = r.time;
  // the end is kept to round-off: start + t_last - start may land an ulp beyond t_last
  const double slack = 1e-12 * std::max(1.0, std::abs(t.empty() ? 0.0 : t.back()));
  if (t.empty() || tp < t.front() - slack || tp > t.back() + slack) return {};
  if (tp <= t.front()) return r.acceleration.front();
  auto hi = std::upper_bound(t.begin(), t.end(), tp);
  if (hi == t.end()) return r.acceleration.back();
  const std::size_t k = static_cast<std::size_t>(hi - t.begin());  // t[k-1] <= tp < t[k]
  const double w = (tp - t[k - 1]) / (t[k] - t[k - 1]);
  ShakePoint out{};
  for (int d = 0; d < 3; ++d) out[d] = (1.0 - w) * r.acceleration[k - 1][d] + w * r.acceleration[k][d];
  return out;
}

}  // namespace

ShakePoint base_acceleration(const BaseShakingSpec& s, double t) {
  const double tp = t - s.start;
  return s.form == BaseShakingSpec::Form::Sinusoid ? sinusoid_at(s.sinusoid, tp) : record_at(s.record, tp);
}

double shaking_end_time(const BaseShakingSpec& s) {
  if (s.form == BaseShakingSpec::Form::Sinusoid) return s.start + s.sinusoid.duration;
  return s.record.time.empty() ? s.start : s.start + s.record.time.back();
}

double shaking_time_scale(const BaseShakingSpec& s) {
  if (s.form == BaseShakingSpec::Form::Sinusoid) return 1.0 / s.sinusoid.frequency;
  double least = std::numeric_limits<double>::infinity();
  for (std::size_t k = 1; k < s.record.time.size(); ++k) least = std::min(least, s.record.time[k] - s.record.time[k - 1]);
  return least;
}

double shaking_step_cap(const BaseShakingSpec& s) {
  return shaking_time_scale(s) / (s.form == BaseShakingSpec::Form::Sinusoid ? 40.0 : 2.0);
}

std::string shaking_form_name(const BaseShakingSpec& s) {
  return s.form == BaseShakingSpec::Form::Sinusoid ? "sinusoid" : "record";
}

}  // namespace liqsph
