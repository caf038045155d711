#pragma once
// How big a case is before it is built (internal to liqsph_api): its particles and its
// neighbour-grid cells, for the particle cap (semantic_checks) and the service's admission.
#include <string>

#include "core/case_spec.hpp"

namespace liqsph::api::detail {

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
