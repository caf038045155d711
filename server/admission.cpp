#include "server/admission.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <nlohmann/json.hpp>

#include "api/semantic_checks.hpp"
#include "core/fields.hpp"

namespace liqsphd {

namespace {

// A violation's pointer must name a location the case has (api/validation_error.hpp), yet
// a limit is often hit through a default (no time_step, no snapshot_times): such a pointer
// moves up to the nearest member that exists, so a client still finds where to look.
void anchor_to_case(std::vector<liqsph::api::Violation>& violations, const std::string& case_text) {
  const auto doc = nlohmann::json::parse(case_text, nullptr, false);
  if (doc.is_discarded()) return;
  for (auto& v : violations) {
    while (!v.pointer.empty()) {
      try {
        if (doc.contains(nlohmann::json::json_pointer(v.pointer))) break;
      } catch (const nlohmann::json::exception&) {
      }
      v.pointer.erase(v.pointer.rfind('/'));
    }
  }
}

std::string fmt(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

std::string bytes(double b) {
  if (!(b <= 1e18)) return "more than 1e18 bytes";
  const char* unit[] = {"B", "KiB", "MiB", "GiB", "TiB", "PiB"};
  int k = 0;
  while (b >= 1024 && k < 5) {
    b /= 1024;
    ++k;
  }
  std::ostringstream o;
  o.precision(3);
  o << b << ' ' << unit[k];
  return o.str();
}

// Values a field adds per particle (snapshots: vectors always 3 wide) or per probe point.
double width(const std::string& field, int vector_width) {
  const auto* info = liqsph::find_field(field);
  return info && info->vector ? vector_width : 1;
}

}  // namespace

double estimated_particles(const liqsph::CaseSpec& spec) {
  double n = 0;
  for (const auto& b : spec.bodies) n += liqsph::api::detail::estimate_particles(b, spec.dimension, spec.spacing);
  return n;
}

ResultEstimate estimate_results(const liqsph::CaseSpec& spec, long max_steps) {
  ResultEstimate e;
  e.particles = estimated_particles(spec);
  // Snapshots: position always, then the chosen fields (none chosen: every field, an upper
  // bound on the engine's defaults); one more snapshot than asked, the one a stopped run writes.
  double per_particle = 3;
  if (spec.output.snapshot_fields.empty()) {
    per_particle = 0;
    for (const auto& f : liqsph::available_fields()) per_particle += f.vector ? 3 : 1;
  } else {
    for (const auto& f : spec.output.snapshot_fields)
      if (f != "position") per_particle += width(f, 3);
  }
  e.snapshots = static_cast<double>(spec.output.snapshot_times.size()) + 1;
  e.snapshot_values = per_particle * e.particles * e.snapshots;

  // Probe records: one every probe_interval, or every step. Steps of an adaptive run are
  // estimated from its largest possible step (CFL at rest, dt_max): a lower bound.
  const double h = spec.smoothing_ratio * spec.spacing;
  double c_max = 0;
  for (const auto& m : spec.materials) c_max = std::max(c_max, m.sound_speed);
  const double dt = spec.time_step.adaptive
                        ? std::min(spec.time_step.dt_max, c_max > 0 ? spec.time_step.cfl * h / c_max : spec.time_step.dt_max)
                        : spec.time_step.fixed_dt;
  const double steps = std::min(static_cast<double>(std::min(spec.max_steps, max_steps)), std::ceil(spec.end_time / dt));
  const double records =
      spec.output.probe_interval > 0 ? std::min(steps, std::floor(spec.end_time / spec.output.probe_interval)) + 1 : steps + 1;
  double per_record = 0;
  for (const auto& p : spec.probes) {
    double values = 1;
    if (p.kind == liqsph::ProbeKind::Particle) {
      values = 0;
      for (const auto& f : p.fields) values += width(f, spec.dimension);
    } else if (p.kind == liqsph::ProbeKind::Line) {
      double w = 1;  // the "support" profile
      for (const auto& f : p.fields) w += width(f, spec.dimension);
      values = w * p.parameters["samples"];  // resolved by the case mapping (core/sim/probe_types.cpp)
    }
    per_record += 1 + values;  // its time stamp, then its values
  }
  e.probe_records = records;
  e.probe_values = per_record * records;
  e.bytes = 8 * (e.snapshot_values + e.probe_values);
  return e;
}

std::vector<liqsph::api::Violation> admission_violations(const liqsph::CaseSpec& spec, const Limits& L) {
  std::vector<liqsph::api::Violation> out;
  const ResultEstimate est = estimate_results(spec, L.max_steps);
  // An absurd spacing gives inf or NaN: refuse those too (!(x <= limit)).
  if (!(est.particles <= L.max_particles))
    out.push_back({"/bodies", "server_particle_limit",
                   "the bodies need " + liqsph::api::detail::approx_count(est.particles) +
                       " particles; this server runs at most " + fmt(L.max_particles)});
  if (const double cells = liqsph::api::detail::estimate_grid_cells(spec); !(cells <= L.max_grid_cells))
    out.push_back({"/domain", "server_grid_limit",
                   "the neighbour grids over this domain need " + liqsph::api::detail::approx_count(cells) +
                       " cells (8 bytes each); this server allows " + fmt(L.max_grid_cells) +
                       " (shrink the domain or raise spacing)"});
  // The settling before t = 0 (numerics.initial_settling) is simulated time and steps too;
  // an automatic one counts at its full length, since only the run knows if it settles.
  const double settle = spec.initial_settling ? spec.initial_settling->duration : 0.0;
  if (!(spec.end_time <= L.max_end_time))
    out.push_back({"/numerics/end_time", "server_time_limit",
                   "end_time " + fmt(spec.end_time) + " s exceeds this server's limit of " + fmt(L.max_end_time) + " s"});
  else if (!(spec.end_time + settle <= L.max_end_time))
    out.push_back({"/numerics/initial_settling/duration", "server_time_limit",
                   "end_time " + fmt(spec.end_time) + " s plus the settling's " + fmt(settle) +
                       " s exceeds this server's limit of " + fmt(L.max_end_time) + " s of simulated time" +
                       (spec.initial_settling->automatic
                            ? " (the automatic settling of a scene at rest counts at its full length; "
                              "numerics.initial_settling 'off' leaves it out)"
                            : "")});
  if (!spec.time_step.adaptive) {
    const double dt = spec.time_step.fixed_dt;
    const double steps = std::min(static_cast<double>(spec.max_steps), std::ceil(spec.end_time / dt)) + std::ceil(settle / dt);
    if (!(steps <= static_cast<double>(L.max_steps)))
      out.push_back({"/numerics/time_step/dt", "server_step_limit",
                     "the run needs " + fmt(steps) + " steps" +
                         (settle > 0 ? (spec.initial_settling->automatic
                                            ? " (an automatic settling counted at its full length; "
                                              "numerics.initial_settling 'off' leaves it out)"
                                            : " (settling included)")
                                     : "") +
                         "; this server runs at most " + fmt(static_cast<double>(L.max_steps)) +
                         " (raise dt or lower end_time)"});
  }

  if (static_cast<long>(spec.probes.size()) > L.max_probes)
    out.push_back({"/probes", "server_probe_limit",
                   "the case has " + std::to_string(spec.probes.size()) + " probes; this server records at most " +
                       std::to_string(L.max_probes)});
  // Line-probe samples, all line probes together; the pointer names the biggest one.
  long samples = 0, biggest = -1;
  for (std::size_t i = 0; i < spec.probes.size(); ++i) {
    const auto& p = spec.probes[i];
    if (p.kind != liqsph::ProbeKind::Line) continue;
    const long n = static_cast<long>(p.parameters["samples"]);  // resolved by the case mapping
    samples += n;  // each <= 1e6 (its block), at most 1e5 probes: no overflow
    if (biggest < 0 || n > spec.probes[static_cast<std::size_t>(biggest)].parameters["samples"]) biggest = static_cast<long>(i);
  }
  if (samples > L.max_probe_samples) {
    const auto& p = spec.probes[static_cast<std::size_t>(biggest)];
    out.push_back({p.json_pointer + "/samples", "server_sample_limit",
                   "the line probes sample " + std::to_string(samples) + " points (probe '" + p.name + "': " +
                       std::to_string(static_cast<long>(p.parameters["samples"])) + "); this server samples at most " +
                       std::to_string(L.max_probe_samples) + " in all"});
  }
  if (!(est.snapshot_values <= L.max_snapshot_values))
    out.push_back({"/output/snapshot_times", "server_snapshot_limit",
                   "the snapshots hold " + fmt(est.snapshot_values) + " values (" + fmt(est.snapshots) +
                       " snapshots incl. the final one x " + liqsph::api::detail::approx_count(est.particles) +
                       " particles x their fields); this server stores at most " + fmt(L.max_snapshot_values) +
                       " (fewer snapshot_times or snapshot_fields)"});
  if (!(est.bytes <= L.max_result_bytes)) {
    const bool probes = est.probe_values > est.snapshot_values;
    out.push_back({probes ? "/output/probe_interval" : "/output/snapshot_times", "server_result_size_limit",
                   "the results would take about " + bytes(est.bytes) + " (snapshots " + bytes(8 * est.snapshot_values) +
                       ", probe histories " + bytes(8 * est.probe_values) + " in " + fmt(est.probe_records) +
                       " records); this server stores at most " + bytes(L.max_result_bytes) + " per job" +
                       (probes ? " (raise probe_interval or record fewer probes)" : " (fewer snapshots or fields)")});
  }
  if (!spec.source_json.empty()) anchor_to_case(out, spec.source_json);
  return out;
}

}  // namespace liqsphd
