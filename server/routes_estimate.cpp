// POST /estimate (issue 10 §4): what a case will cost on this server, without running it.
// The scene is built (particles, the first step's bounds, memory) and the wall time comes
// from a cost model calibrated on the jobs this server has finished (core/studies/cost_model.hpp),
// at this server's threads per worker. Every submitted job carries the same estimate, made
// at submission, in its status beside the run's own ETA.
#include <cmath>

#include <nlohmann/json.hpp>

#include "api/case_parser.hpp"
#include "api/estimate_json.hpp"
#include "api/site_mapping.hpp"
#include "api/status_json.hpp"
#include "core/kernels/kernels.hpp"
#include "core/studies/scene_estimate.hpp"
#include "server/admission.hpp"
#include "server/problem.hpp"
#include "server/routes.hpp"

namespace liqsphd {

using nlohmann::json;

namespace {

// The newest completed jobs the model calibrates on.
constexpr int kCalibrationJobs = 500;

// Scenes past this many fluid particles (by the boxes' volume) are estimated at submission
// without being built: building takes about a second per 10^5 particles on the HTTP thread.
constexpr double kBuildAtSubmissionParticles = 1e5;

}  // namespace

liqsph::studies::CostModel calibrated_cost_model(Service& svc) {
  liqsph::studies::CostModel model;
  for (const std::string& text : svc.store.finished_summaries(kCalibrationJobs)) {
    liqsph::studies::CostRecord r;
    if (liqsph::api::cost_record_from_summary(json::parse(text, nullptr, false), r)) model.add(r);
  }
  return model;
}

json rough_cost(Service& svc, const liqsph::CaseSpec& spec, const liqsph::studies::CostModel& model) {
  const double particles = liqsph::studies::rough_fluid_particles(spec), steps = liqsph::studies::rough_particle_steps(spec);
  const int threads = svc.config.threads_per_worker;
  const auto p = model.predict("", spec.dimension, liqsph::kernels::kernel_name(spec.kernel), threads, steps);
  return {{"fluid_particles", std::round(particles)},
          {"particle_steps", steps},
          {"wall_seconds", {{"predicted", p.wall_seconds}, {"low", p.low}, {"high", p.high}, {"basis", p.basis},
                            {"threads", threads}}},
          {"what", "from the case's boxes and its first time-step bound, without building it (POST /estimate builds "
                   "the scene and counts exactly)"}};
}

json case_estimate(Service& svc, const liqsph::CaseSpec& spec) {
  const liqsph::studies::CostModel model = calibrated_cost_model(svc);
  const liqsph::studies::SceneEstimate e = liqsph::studies::estimate_scene(spec);
  const int threads = svc.config.threads_per_worker;
  const auto p = model.predict(e.cost_key, e.dimension, e.kernel, threads, e.particle_steps);
  return liqsph::api::estimate_json(spec, e, p, threads);
}

std::optional<json> submission_estimate(Service& svc, const liqsph::CaseSpec& spec) {
  try {
    // A scene too large to build on the HTTP thread gets the rough cost from its boxes: the
    // Slurm executor asks for its --time from this (server/slurm_submission.hpp).
    if (liqsph::studies::rough_fluid_particles(spec) > kBuildAtSubmissionParticles)
      return rough_cost(svc, spec, calibrated_cost_model(svc));
    return case_estimate(svc, spec);
  } catch (const std::exception&) {
    return std::nullopt;  // the worker will report what the scene cannot be
  }
}

Reply estimate_case(Ctx& c) {
  if (!json_content_type(c.req)) return not_json(c.req, "the case");
  auto text = case_text_of(c, c.req.body());  // the case, or a shipped one by name with a patch
  if (auto* refused = std::get_if<Reply>(&text)) return std::move(*refused);
  liqsph::CaseSpec spec;
  try {
    spec = liqsph::api::parse_case(std::get<std::string>(text));
  } catch (const liqsph::api::ValidationError& e) {
    return invalid_case(e);
  } catch (const nlohmann::json::exception& e) {
    return problem(http::status::bad_request, "malformed-json", "The body is not valid JSON", e.what());
  }
  // a case this server would refuse is not built either
  if (const auto limits = admission_violations(spec, c.svc.config.limits); !limits.empty())
    return problem(http::status::unprocessable_entity, "limit-exceeded", "The case exceeds this server's limits",
                   limits.front().message, {{"violations", liqsph::api::violations_json(limits)}});
  try {
    return json_reply(case_estimate(c.svc, spec));
  } catch (const std::exception& e) {
    return problem(http::status::unprocessable_entity, "invalid-case", "The scene cannot be built", e.what());
  }
}

// The site block alone: Hamada et al. 1986 and Youd, Hansen & Bartlett 2002 answer at once.
Reply estimate_lateral_spread(Ctx& c) {
  if (!json_content_type(c.req)) return not_json(c.req, "the site inputs");
  try {
    return json_reply(liqsph::api::lateral_spread_answer(c.req.body()));
  } catch (const liqsph::api::ValidationError& e) {
    const auto& v = e.violations();
    bool syntax = false;
    for (const auto& x : v) syntax |= x.rule == "syntax";
    const auto& first = v.front();
    return problem(syntax ? http::status::bad_request : http::status::unprocessable_entity,
                   syntax ? "malformed-json" : "invalid-site",
                   syntax ? "The body is not valid JSON" : "The site inputs are not valid",
                   std::to_string(v.size()) + " problem" + (v.size() == 1 ? "" : "s") + " found; the first: " +
                       (first.pointer.empty() ? std::string("the body") : first.pointer) + ": " + first.message,
                   {{"violations", liqsph::api::violations_json(v)}});
  }
}

}  // namespace liqsphd
