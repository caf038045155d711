#pragma once
// The plots of a study (issue 10 §3), made from its table (api/study_table.hpp) as SVG:
//   "error-vs-wall"       each quantity's error against the member's wall time, log-log,
//                         the Pareto front's members filled, the others hollow;
//   "cost-vs-particles"   wall time against fluid particles, log-log;
//   "<quantity>-vs-spacing"  the quantity against the refine axis's spacing, with its
//                         Richardson value dashed (a refine study only).
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace liqsph::api {

// The plots this table can draw, by name.
std::vector<std::string> study_plot_names(const nlohmann::json& table);

// The SVG of plot `name`; nullopt when the table has no such plot.
std::optional<std::string> study_plot_svg(const nlohmann::json& table, const std::string& name);

}  // namespace liqsph::api
