#pragma once
// A case's price before it runs (issue 10 §4) as JSON, and the cost model's calibration
// from the summaries of finished runs (api/status_json.hpp: summary_json). The same
// document answers POST /estimate, `liqsph estimate` and a job's status.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/case_spec.hpp"
#include "core/studies/cost_model.hpp"
#include "core/studies/scene_estimate.hpp"

namespace liqsph::api {

// The record of one finished run from its summary JSON; false when the summary lacks what
// the model needs (a run from before the summary carried its cost key, or no steps).
bool cost_record_from_summary(const nlohmann::json& summary, studies::CostRecord& out);

nlohmann::json estimate_json(const CaseSpec& spec, const studies::SceneEstimate& e, const studies::CostPrediction& p,
                             int threads);

// What `liqsph estimate` prints.
std::string estimate_text(const nlohmann::json& estimate);

}  // namespace liqsph::api
