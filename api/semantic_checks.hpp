#pragma once
// Checks that the schema cannot express (internal to liqsph_api): vector lengths against
// 'dimension', min < max, references, containment in the domain, known field names,
// unique names, snapshot times, and the particle-count estimate. Every problem is
// reported; a check whose inputs are already wrong (e.g. a vector of the wrong length) is
// skipped rather than reported twice.
#include <vector>

#include <nlohmann/json.hpp>

#include "api/validation_error.hpp"
#include "core/case_spec.hpp"

namespace liqsph::api::detail {

// `spec` is map_case(doc); both describe the same case.
std::vector<Violation> semantic_checks(const nlohmann::json& doc, const CaseSpec& spec);

// Estimated number of particles of one body (box volume / dx^dim, disk area / dx^2, ring
// circumference / dx x layers, polyline length / dx x layers).
double estimate_particles(const BodySpec& body, int dimension, double spacing);

}  // namespace liqsph::api::detail
