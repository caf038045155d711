#include "api/study_plots.hpp"

#include <algorithm>
#include <set>

#include "api/svg_plot.hpp"

namespace liqsph::api {

using nlohmann::json;

namespace {

const std::string kSuffix = "-vs-spacing";

double number(const json& j, const char* key) {
  return j.contains(key) && j[key].is_number() ? j[key].get<double>() : std::numeric_limits<double>::quiet_NaN();
}

std::string member_label(const json& m) { return "#" + std::to_string(m["member"].get<long>()); }

Plot error_vs_wall(const json& t) {
  Plot p{"Error against wall time: " + t.value("name", std::string()), "wall time (s)", "error", true, true, {}, {}, ""};
  for (const json& q : t["quantities"]) {
    const std::string name = q["name"];
    std::set<long> front;
    if (t["pareto"].contains(name))
      for (const json& k : t["pareto"][name]) front.insert(k.get<long>());
    PlotSeries s{name, {}, false};
    for (const json& m : t["members"]) {
      if (!m.contains("errors") || !m["errors"].contains(name) || !m["errors"][name].is_number()) continue;
      s.points.push_back({number(m, "wall_seconds"), m["errors"][name].get<double>(), front.count(m["member"].get<long>()) > 0,
                          member_label(m)});
    }
    // the front as a line, in order of cost
    std::sort(s.points.begin(), s.points.end(), [](const PlotPoint& a, const PlotPoint& b) { return a.x < b.x; });
    if (!s.points.empty()) p.series.push_back(s);
  }
  p.note = "filled: on the Pareto front (no member is both cheaper and more accurate); errors of a reference quantity "
           "are its own, of others |value - Richardson value|";
  return p;
}

Plot cost_vs_particles(const json& t) {
  Plot p{"Cost against particles: " + t.value("name", std::string()), "fluid particles", "wall time (s)", true, true, {}, {}, ""};
  PlotSeries s{"members", {}, false};
  for (const json& m : t["members"])
    if (m.value("outcome", std::string()) == "completed")
      s.points.push_back({number(m, "particles"), number(m, "wall_seconds"), true, member_label(m)});
  std::sort(s.points.begin(), s.points.end(), [](const PlotPoint& a, const PlotPoint& b) { return a.x < b.x; });
  s.line = true;
  p.series.push_back(s);
  return p;
}

std::optional<Plot> quantity_vs_spacing(const json& t, const std::string& quantity) {
  std::optional<Plot> out;
  for (const json& a : t["analysis"]) {
    if (a["quantity"] != quantity || !a.contains("levels")) continue;
    if (!out) out = Plot{quantity + " against spacing: " + t.value("name", std::string()), "spacing (m)", quantity,
                         true, false, {}, {}, ""};
    std::string group = a.contains("group") && !a["group"].empty() ? a["group"].dump() : std::string("levels");
    PlotSeries s{group, {}, true};
    for (const json& l : a["levels"]) {
      double h = std::numeric_limits<double>::quiet_NaN();
      for (const auto& [k, v] : l.items())
        if (k != "member" && k != "value" && k != "wall_seconds" && v.is_number()) h = v.get<double>();
      s.points.push_back({h, number(l, "value"), true, "#" + std::to_string(l.value("member", 0L))});
    }
    std::sort(s.points.begin(), s.points.end(), [](const PlotPoint& x, const PlotPoint& y) { return x.x < y.x; });
    out->series.push_back(s);
    if (a.contains("extrapolated") && a["extrapolated"].is_number())
      out->lines.push_back({group == "levels" ? std::string("Richardson value") : "Richardson " + group, a["extrapolated"].get<double>()});
    if (a.contains("observed_order") && a["observed_order"].is_number())
      out->note += (out->note.empty() ? "" : "; ") + std::string("observed order ") +
                   std::to_string(a["observed_order"].get<double>()).substr(0, 5);
  }
  return out;
}

}  // namespace

std::vector<std::string> study_plot_names(const json& table) {
  std::vector<std::string> names{"error-vs-wall", "cost-vs-particles"};
  std::set<std::string> seen;
  for (const json& a : table["analysis"])
    if (a.contains("levels") && seen.insert(a["quantity"].get<std::string>()).second)
      names.push_back(a["quantity"].get<std::string>() + kSuffix);
  return names;
}

std::optional<std::string> study_plot_svg(const json& table, const std::string& name) {
  if (name == "error-vs-wall") return render_svg(error_vs_wall(table));
  if (name == "cost-vs-particles") return render_svg(cost_vs_particles(table));
  if (name.size() > kSuffix.size() && name.ends_with(kSuffix))
    if (auto p = quantity_vs_spacing(table, name.substr(0, name.size() - kSuffix.size()))) return render_svg(*p);
  return std::nullopt;
}

}  // namespace liqsph::api
