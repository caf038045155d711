#pragma once
// Schema-valid case document -> CaseSpec with every default filled in (internal to
// liqsph_api). Assumes the document passed the schema: types and required members are
// not checked again here.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/case_spec.hpp"

namespace liqsph::api::detail {

// The most snapshots a case may ask for (the schema's limit on a list; an {"every": T}
// grid finer than this is refused by semantic_checks and not expanded).
inline constexpr double kMaxSnapshots = 100000;

// `material_order`: material names in file order (may be empty: object iteration order).
CaseSpec map_case(const nlohmann::json& doc, const std::vector<std::string>& material_order);

// Point from a JSON array of up to 3 numbers (missing components are 0).
Point to_point(const nlohmann::json& array);

}  // namespace liqsph::api::detail
