#include "core/studies/quantity.hpp"

#include <algorithm>
#include <cmath>
#include <limits>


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

QuantityRecorder::QuantityRecorder(const CaseSpec& spec, std::vector<QuantitySpec> quantities, ResultSink* inner)
    : spec_(spec), quantities_(std::move(quantities)), inner_(inner) {
  tracks_.resize(quantities_.size());
  reference_values_.resize(quantities_.size());
  reference_gaps_.assign(quantities_.size(), std::numeric_limits<double>::infinity());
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
  const bool latest = snap.time >= last_snapshot_time_;
  if (latest) last_snapshot_time_ = snap.time;
  for (std::size_t q = 0; q < quantities_.size(); ++q) {
    const QuantitySpec& s = quantities_[q];
    if (!reference_uses_snapshot(s.reference)) continue;
    if (s.reduction == Reduction::AtTime) {
      // the snapshot nearest the quantity's time
      const double gap = std::abs(snap.time - s.time);
      if (gap >= reference_gaps_[q]) continue;
      reference_gaps_[q] = gap;
    } else if (!latest) {
      continue;
    }
    const double e = snapshot_reference_error(s.reference, spec_, snap);
    reference_values_[q] = std::isfinite(e) ? std::optional<double>(e) : std::nullopt;
  }
}

void QuantityRecorder::finish(const RunSummary& summary) {
  if (inner_) inner_->finish(summary);
}

std::vector<std::optional<double>> QuantityRecorder::values() const {
  std::vector<std::optional<double>> out(quantities_.size());
  for (std::size_t q = 0; q < quantities_.size(); ++q) {
    const QuantitySpec& s = quantities_[q];
    if (s.reference == Reference::MartinMoyce) {
      const double e = martin_moyce_rms(spec_, front_);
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
