#pragma once
// Checks that the schema cannot express (internal to liqsph_api): vector lengths against
// 'dimension', min < max, references, containment in the domain, known field names,
// unique names, snapshot times, and the particle-count estimate. Every problem is
// reported; a check whose inputs are already wrong (e.g. a vector of the wrong length) is
// skipped rather than reported twice.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "api/validation_error.hpp"
#include "api/scene_size.hpp"  // the size estimates the checks use, for their callers
#include "core/case_spec.hpp"

namespace liqsph::api::detail {

// `spec` is map_case(doc); both describe the same case.
std::vector<Violation> semantic_checks(const nlohmann::json& doc, const CaseSpec& spec);

}  // namespace liqsph::api::detail
