#include "api/estimate_json.hpp"

#include <cmath>
#include <cstdio>

namespace liqsph::api {

using nlohmann::json;

namespace {

json num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

std::string fmt(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

}  // namespace

bool cost_record_from_summary(const json& s, studies::CostRecord& out) {
  if (!s.is_object() || s.value("outcome", std::string()) != "completed") return false;
  const std::string key = s.value("cost_key", std::string());
  const long steps = s.value("steps", 0L);
  const double fluid = s.value("fluid_particles", 0.0);
  const double rate = s.contains("particle_steps_per_second") && s["particle_steps_per_second"].is_number()
                          ? s["particle_steps_per_second"].get<double>()
                          : 0.0;
  const int threads = s.value("threads", 0);
  // "<dimension>d/<kernel>/<modules>"
  const auto a = key.find("d/"), b = key.find('/', a == std::string::npos ? 0 : a + 2);
  if (key.empty() || a == std::string::npos || b == std::string::npos || steps <= 0 || !(fluid > 0) || !(rate > 0) ||
      threads <= 0)
    return false;
  out.key = key;
  out.dimension = std::atoi(key.substr(0, a).c_str());
  out.kernel = key.substr(a + 2, b - a - 2);
  out.threads = threads;
  out.particle_steps = fluid * static_cast<double>(steps);
  out.wall_seconds = out.particle_steps / rate;
  return true;
}

json estimate_json(const CaseSpec& spec, const studies::SceneEstimate& e, const studies::CostPrediction& p, int threads) {
  const double particles = static_cast<double>(e.fluid_particles + e.wall_particles);
  json caveats = e.caveats;
  if (p.basis == "built-in")
    caveats.push_back("no finished run to calibrate on (a daemon calibrates on the jobs it has finished): the rate is the built-in one, within a factor of 4");
  return {
      {"case", spec.name},
      {"dimension", e.dimension},
      {"kernel", e.kernel},
      {"particles", {{"fluid", e.fluid_particles}, {"wall", e.wall_particles}}},
      {"smoothing_length", e.smoothing_length},
      {"time_step",
       {{"mode", spec.time_step.adaptive ? "adaptive" : "fixed"},
        {"dt", num(e.dt)},
        {"limited_by", step_limit_name(e.dt_limit)},
        {"bounds", {{"CFL", num(e.bounds.cfl)}, {"force", num(e.bounds.force)}, {"viscous", num(e.bounds.viscous)},
                    {"dt_max", num(e.bounds.dt_max)}}},
        {"unit", "s"}}},
      {"settling", {{"what", e.settling}, {"time", e.settling_time}}},
      {"end_time", spec.end_time},
      {"steps", num(e.steps)},
      {"particle_steps", num(e.particle_steps)},
      {"memory",
       {{"state_bytes", e.state_bytes},
        {"bytes_per_particle", particles > 0 ? num(static_cast<double>(e.state_bytes) / particles) : json(nullptr)},
        {"what", "particle arrays, cell grid and reorder scratch; probes, snapshots in flight and the HDF5 library "
                 "come on top"}}},
      {"wall_seconds",
       {{"predicted", num(p.wall_seconds)},
        {"low", num(p.low)},
        {"high", num(p.high)},
        {"factor", num(p.factor)},
        {"particle_steps_per_second", num(p.rate)},
        {"basis", p.basis},
        {"calibrating_runs", p.samples},
        {"threads", threads}}},
      {"cost_key", e.cost_key},
      {"build_seconds", e.build_seconds},
      {"caveats", caveats},
      {"notes", spec.advisories},  // what `liqsph validate` says of the case
  };
}

std::string estimate_text(const json& j) {
  std::string out = "case " + j["case"].get<std::string>() + " (" + std::to_string(j["dimension"].get<int>()) + "D, " +
                    j["kernel"].get<std::string>() + " kernel)\n";
  out += "  particles: " + std::to_string(j["particles"]["fluid"].get<long>()) + " fluid, " +
         std::to_string(j["particles"]["wall"].get<long>()) + " wall\n";
  const json& ts = j["time_step"];
  out += "  time step: " + (ts["dt"].is_number() ? fmt("%.3g s", ts["dt"].get<double>()) : std::string("?")) + ", " +
         ts["mode"].get<std::string>() + (ts["mode"] == "adaptive" ? ", set by the " + ts["limited_by"].get<std::string>() + " bound" : "") +
         "\n";
  out += "  settling: " + j["settling"]["what"].get<std::string>() + "\n";
  if (j["steps"].is_number())
    out += "  steps: " + fmt("%.4g", j["steps"].get<double>()) + " to t = " + fmt("%g s", j["end_time"].get<double>()) +
           " (" + fmt("%.3g", j["particle_steps"].get<double>()) + " particle-steps)\n";
  out += "  memory: " + fmt("%.3g MB", j["memory"]["state_bytes"].get<double>() / 1e6) + " (" +
         (j["memory"]["bytes_per_particle"].is_number() ? fmt("%.0f", j["memory"]["bytes_per_particle"].get<double>()) : "?") +
         " bytes per particle) for the particle state\n";
  const json& w = j["wall_seconds"];
  if (w["predicted"].is_number())
    out += "  wall time: " + fmt("%.3g s", w["predicted"].get<double>()) + " (" + fmt("%.3g", w["low"].get<double>()) + " .. " +
           fmt("%.3g s", w["high"].get<double>()) + ") on " + std::to_string(w["threads"].get<int>()) + " thread(s), at " +
           fmt("%.3g", w["particle_steps_per_second"].get<double>()) + " particle-steps/s (" + w["basis"].get<std::string>() +
           ", " + std::to_string(w["calibrating_runs"].get<long>()) + " run(s))\n";
  for (const json& c : j["caveats"]) out += "  caveat: " + c.get<std::string>() + "\n";
  if (j.contains("notes"))
    for (const json& c : j["notes"]) out += "  note: " + c.get<std::string>() + "\n";
  return out;
}

}  // namespace liqsph::api
