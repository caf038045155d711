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
#include "core/case_spec.hpp"

namespace liqsph::api::detail {

// `spec` is map_case(doc); both describe the same case.
std::vector<Violation> semantic_checks(const nlohmann::json& doc, const CaseSpec& spec);

// Estimated number of particles of one body (box volume / dx^dim, disk area / dx^2, ring
// circumference / dx x layers, polyline length / dx x layers).
// Saturates: +inf when the count is beyond any double (never wraps around).
double estimate_particles(const BodySpec& body, int dimension, double spacing);

// Cells of the engine's neighbour grids (fluid, and walls when there are any): they are
// dense over the domain, so a vast domain at a fine spacing costs memory with few particles.
double estimate_grid_cells(const CaseSpec& spec);

// "about 1700", or "more than 1e18" for a count past that (or infinite, or NaN): the
// estimate is reported honestly, never as a wrapped-around integer.
std::string approx_count(double n);

}  // namespace liqsph::api::detail
