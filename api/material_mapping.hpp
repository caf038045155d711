#pragma once
// Schema-valid materials and bodies -> their specs, every default filled in (internal to
// liqsph_api; api/case_mapping.cpp maps the rest of a case).
#include <cstddef>
#include <string>

#include <nlohmann/json.hpp>

#include "core/case_spec.hpp"

namespace liqsph::api::detail {

// tau_min = constant + ratio * max(p, 0); eqs. 4.1-4.2 from the slope when asked.
YieldStressSpec map_yield_stress(const nlohmann::json& y);
// `pointer`: where the block is, for the errors it reports.
RheologySpec map_rheology(const nlohmann::json& r, const std::string& pointer);
MaterialSpec map_material(const std::string& name, const nlohmann::json& m);
BodySpec map_body(const nlohmann::json& b, std::size_t index);

}  // namespace liqsph::api::detail
