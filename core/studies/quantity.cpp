#include "core/studies/quantity.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/scene/hydrostatic.hpp"
#include "core/studies/analytic_references.hpp"

namespace liqsph::studies {

const char* reduction_name(Reduction r) {
  switch (r) {
    case Reduction::Final: return "final";
    case Reduction::Max: return "max";
    case Reduction::Min: return "min";
    case Reduction::TimeOfMax: return "time_of_max";
    case Reduction::AtTime: return "at_time";
  }
  return "final";
}

const char* reference_name(Reference r) {
  switch (r) {
    case Reference::None: return "";
    case Reference::Poiseuille: return "poiseuille";
    case Reference::Hydrostatic: return "hydrostatic";
    case Reference::MartinMoyce: return "martin_moyce";
  }
  return "";
}

std::string reference_description(Reference r) {
  switch (r) {
    case Reference::None: return "";
    case Reference::Poiseuille:
      return "L_inf of the x velocity against the Morris et al. (1997) start-up series, relative to the steady peak "
             "F L^2 / (8 nu)";
    case Reference::Hydrostatic:
      return "largest pressure error deeper than 3 h against the Tait hydrostatic profile, relative to rho0 g H";
    case Reference::MartinMoyce:
      return "RMS of the surge front X = x/H against Martin & Moyce (1952), the thesis's Tables 3.3-3.4, at the "
             "tabulated T = t sqrt(g/H) the run reaches (H the column height)";
  }
  return "";
}

QuantityRecorder::QuantityRecorder(const CaseSpec& spec, std::vector<QuantitySpec> quantities, ResultSink* inner)
    : spec_(spec), quantities_(std::move(quantities)), inner_(inner) {
  tracks_.resize(quantities_.size());
  reference_values_.resize(quantities_.size());
}

void QuantityRecorder::begin(const RunHeader& header) {
  if (inner_) inner_->begin(header);
  problems_.clear();
  fluid_particles_ = header.fluid_particles;
  front_probe_ = -1;
  front_.clear();
  for (std::size_t p = 0; p < header.probes.size() && front_probe_ < 0; ++p)
    if (header.probes[p].kind == "surge_front") front_probe_ = static_cast<long>(p);
  for (const QuantitySpec& s : quantities_)
    if (s.reference == Reference::MartinMoyce && front_probe_ < 0)
      problems_.push_back(s.name + ": Martin & Moyce needs a surge_front probe in the case");
  for (std::size_t q = 0; q < quantities_.size(); ++q) {
    const QuantitySpec& s = quantities_[q];
    tracks_[q] = Track{};
    if (s.reference != Reference::None) continue;
    for (std::size_t p = 0; p < header.probes.size(); ++p) {
      if (header.probes[p].name != s.probe) continue;
      long offset = 0;
      for (const ProbeQuantity& pq : header.probes[p].quantities) {
        if (s.field.empty() || pq.name == s.field) {
          tracks_[q].probe = static_cast<long>(p);
          tracks_[q].offset = offset;
          tracks_[q].width = pq.width;
          break;
        }
        offset += pq.width;
      }
    }
    Track& t = tracks_[q];
    if (t.probe < 0)
      problems_.push_back(s.name + ": the case has no probe '" + s.probe + "'" +
                          (s.field.empty() ? std::string() : " recording '" + s.field + "'"));
    else if (!s.norm && s.component >= t.width)
      problems_.push_back(s.name + ": component " + std::to_string(s.component) + " is beyond the " +
                          std::to_string(t.width) + " of probe '" + s.probe + "'");
  }
}

void QuantityRecorder::resume(const RunHeader& header, const CheckpointReader& in) {
  // a study member that resumes keeps what it recorded before the suspend
  if (inner_) inner_->resume(header, in);
  fluid_particles_ = header.fluid_particles;
}

void QuantityRecorder::checkpoint(CheckpointWriter& out) {
  if (inner_) inner_->checkpoint(out);
}

void QuantityRecorder::probe_samples(const std::vector<ProbeSample>& samples) {
  if (inner_) inner_->probe_samples(samples);
  if (front_probe_ >= 0)
    for (const ProbeSample& sample : samples)
      if (static_cast<long>(sample.probe) == front_probe_ && !sample.values.empty())
        front_.emplace_back(sample.time, sample.values[0]);
  for (std::size_t q = 0; q < quantities_.size(); ++q) {
    const QuantitySpec& s = quantities_[q];
    Track& t = tracks_[q];
    if (t.probe < 0 || (!s.norm && s.component >= t.width)) continue;
    for (const ProbeSample& sample : samples) {
      if (static_cast<long>(sample.probe) != t.probe) continue;
      double x;
      if (s.norm) {
        double n2 = 0;
        for (int c = 0; c < t.width; ++c) n2 += sample.values[t.offset + c] * sample.values[t.offset + c];
        x = std::sqrt(n2);
      } else {
        x = sample.values[t.offset + s.component];
      }
      if (!t.seen || x > t.max) t.max = x, t.t_max = sample.time;
      if (!t.seen || x < t.min) t.min = x;
      if (s.reduction == Reduction::AtTime && !t.at_time) {
        if (sample.time == s.time) t.at_time = x;
        else if (t.seen && t.prev_t < s.time && sample.time > s.time)
          t.at_time = t.prev_x + (x - t.prev_x) * (s.time - t.prev_t) / (sample.time - t.prev_t);
      }
      t.final = x;
      t.prev_t = sample.time, t.prev_x = x;
      t.seen = true;
    }
  }
}

void QuantityRecorder::snapshot(const SnapshotView& snap) {
  if (inner_) inner_->snapshot(snap);
  if (snap.time < last_snapshot_time_) return;
  last_snapshot_time_ = snap.time;
  for (std::size_t q = 0; q < quantities_.size(); ++q)
    if (quantities_[q].reference == Reference::Poiseuille || quantities_[q].reference == Reference::Hydrostatic) {
      const double e = reference_error(quantities_[q].reference, snap);
      reference_values_[q] = std::isfinite(e) ? std::optional<double>(e) : std::nullopt;
    }
}

void QuantityRecorder::finish(const RunSummary& summary) {
  if (inner_) inner_->finish(summary);
}

namespace {

const FieldView* field(const SnapshotView& snap, const std::string& name) {
  for (const FieldView& f : snap.fields)
    if (f.name == name) return &f;
  return nullptr;
}

// The fluid bodies' boxes: [lo, hi] along axis d over all of them.
std::pair<double, double> fluid_extent(const CaseSpec& spec, int d) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const BodySpec& b : spec.bodies)
    if (b.kind == BodyKind::Fluid)
      if (const auto* box = std::get_if<BoxShape>(&b.shape)) lo = std::min(lo, box->min[d]), hi = std::max(hi, box->max[d]);
  return {lo, hi};
}

}  // namespace

double QuantityRecorder::reference_error(Reference r, const SnapshotView& snap) const {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const FieldView* pos = field(snap, "position");
  const FieldView* kind = field(snap, "kind");
  if (!pos || !kind || spec_.materials.empty()) return nan;
  const MaterialSpec& mat = spec_.materials[0];
  const int D = spec_.dimension;
  if (r == Reference::Poiseuille) {
    const FieldView* vel = field(snap, "velocity");
    const auto [y0, y1] = fluid_extent(spec_, 1);
    const double F = spec_.gravity[0], nu = mat.dynamic_viscosity / mat.density, L = y1 - y0;
    if (!vel || !(nu > 0) || !(L > 0) || F == 0) return nan;
    double linf = 0;
    for (std::size_t i = 0; i < pos->count; ++i) {
      if (kind->data[i] != 0) continue;
      const double y = pos->data[3 * i + 1] - y0;
      const double ref = reference::poiseuille_velocity(y, snap.time, F, nu, L);
      linf = std::max(linf, std::abs(vel->data[vel->components * i] - ref));
    }
    return linf / std::abs(F * L * L / (8 * nu));
  }
  if (r == Reference::Hydrostatic) {
    const FieldView* p = field(snap, "pressure");
    double g2 = 0;
    for (int d = 0; d < D; ++d) g2 += spec_.gravity[d] * spec_.gravity[d];
    const double g = std::sqrt(g2);
    if (!p || !(g > 0)) return nan;
    // height along -g, and the fluid's initial top along it
    double top = -std::numeric_limits<double>::infinity();
    for (const BodySpec& b : spec_.bodies)
      if (b.kind == BodyKind::Fluid)
        if (const auto* box = std::get_if<BoxShape>(&b.shape))
          for (int corner = 0; corner < (1 << D); ++corner) {
            double s = 0;
            for (int d = 0; d < D; ++d) s -= spec_.gravity[d] / g * ((corner >> d & 1) ? box->max[d] : box->min[d]);
            top = std::max(top, s);
          }
    double bottom = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < pos->count; ++i) {
      if (kind->data[i] != 0) continue;
      double s = 0;
      for (int d = 0; d < D; ++d) s -= spec_.gravity[d] / g * pos->data[3 * i + d];
      bottom = std::min(bottom, s);
    }
    const double H = top - bottom, B = mat.density * mat.sound_speed * mat.sound_speed / mat.gamma;
    const double deep = 3 * spec_.spacing * spec_.smoothing_ratio;
    double worst = 0;
    for (std::size_t i = 0; i < pos->count; ++i) {
      if (kind->data[i] != 0) continue;
      double s = 0;
      for (int d = 0; d < D; ++d) s -= spec_.gravity[d] / g * pos->data[3 * i + d];
      const double depth = top - s;
      if (depth < deep) continue;
      worst = std::max(worst, std::abs(p->data[i] - tait_hydrostatic_pressure(mat.density, B, mat.gamma, g, depth)));
    }
    return H > 0 ? worst / (mat.density * g * H) : nan;
  }
  return nan;
}

double QuantityRecorder::martin_moyce_error() const {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (front_.size() < 2) return nan;
  const int up = spec_.dimension - 1;  // the column stands along the last axis, gravity -y (2D) or -z (3D)
  const auto [x0, x1] = fluid_extent(spec_, 0);
  const auto [y0, y1] = fluid_extent(spec_, up);
  (void)x1;
  const double H = y1 - y0, g = std::abs(spec_.gravity[up]);
  if (!(H > 0) || !(g > 0)) return nan;
  double sum = 0;
  int n = 0;
  for (const auto& row : reference::kMartinMoyce) {
    const double t = row.T / std::sqrt(g / H);
    if (t > front_.back().first + 1e-12 || t < front_.front().first) continue;
    std::size_t k = 1;
    while (k + 1 < front_.size() && front_[k].first < t) ++k;
    const auto [ta, xa] = front_[k - 1];
    const auto [tb, xb] = front_[k];
    const double x = tb > ta ? xa + (xb - xa) * (t - ta) / (tb - ta) : xb;
    const double X = (x - x0) / H;
    sum += (X - row.X_exp) * (X - row.X_exp);
    ++n;
  }
  return n ? std::sqrt(sum / n) : nan;
}

std::vector<std::optional<double>> QuantityRecorder::values() const {
  std::vector<std::optional<double>> out(quantities_.size());
  for (std::size_t q = 0; q < quantities_.size(); ++q) {
    const QuantitySpec& s = quantities_[q];
    if (s.reference == Reference::MartinMoyce) {
      const double e = martin_moyce_error();
      if (std::isfinite(e)) out[q] = e;
      continue;
    }
    if (s.reference != Reference::None) {
      out[q] = reference_values_[q];
      continue;
    }
    const Track& t = tracks_[q];
    if (!t.seen) continue;
    switch (s.reduction) {
      case Reduction::Final: out[q] = t.final; break;
      case Reduction::Max: out[q] = t.max; break;
      case Reduction::Min: out[q] = t.min; break;
      case Reduction::TimeOfMax: out[q] = t.t_max; break;
      case Reduction::AtTime: out[q] = t.at_time; break;
    }
  }
  return out;
}

}  // namespace liqsph::studies
