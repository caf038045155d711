// The study plots (api/study_plots.hpp) from a table with known numbers: every member is a
// marker where its numbers put it, the Pareto front's filled and the rest hollow, and the
// Richardson value is a dashed line at its height.
#include <gtest/gtest.h>

#include <regex>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "api/study_plots.hpp"

namespace liqsph::api {
namespace {

using nlohmann::json;

json table() {
  // three levels; member 1 costs more than member 2 and is less accurate: off the front
  return json::parse(R"({
    "name": "t", "axes": ["spacing"],
    "quantities": [{"name": "u"}],
    "analysis": [{"quantity": "u", "group": {}, "extrapolated": 1.0, "observed_order": 2.0,
                  "levels": [{"member": 0, "spacing": 0.04, "value": 1.16, "wall_seconds": 1},
                             {"member": 1, "spacing": 0.02, "value": 1.04, "wall_seconds": 9},
                             {"member": 2, "spacing": 0.01, "value": 1.01, "wall_seconds": 5}]}],
    "pareto": {"u": [0, 2]},
    "members": [
      {"member": 0, "outcome": "completed", "particles": 100, "wall_seconds": 1, "errors": {"u": 0.16}},
      {"member": 1, "outcome": "completed", "particles": 400, "wall_seconds": 9, "errors": {"u": 0.04}},
      {"member": 2, "outcome": "completed", "particles": 1600, "wall_seconds": 5, "errors": {"u": 0.01}}]})");
}

struct Marker {
  double x, y;
  bool filled;
};
std::vector<Marker> markers(const std::string& svg) {
  std::vector<Marker> out;
  const std::regex re("<circle cx=\"([0-9.]+)\" cy=\"([0-9.]+)\" r=\"4.5\" stroke=\"(#[0-9a-f]+)\" stroke-width=\"1.5\" fill=\"([^\"]+)\"");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), re); it != std::sregex_iterator(); ++it)
    out.push_back({std::stod((*it)[1]), std::stod((*it)[2]), (*it)[4] != "white"});
  return out;
}

TEST(StudyPlots, ErrorAgainstWallTimeMarksTheParetoFront) {
  const json t = table();
  const auto names = study_plot_names(t);
  EXPECT_EQ(names, (std::vector<std::string>{"error-vs-wall", "cost-vs-particles", "u-vs-spacing"}));
  const auto svg = study_plot_svg(t, "error-vs-wall");
  ASSERT_TRUE(svg);
  EXPECT_EQ(svg->rfind("<svg xmlns=\"http://www.w3.org/2000/svg\"", 0), 0u);
  const auto m = markers(*svg);  // sorted by wall time: members 0 (1 s), 2 (5 s), 1 (9 s)
  ASSERT_EQ(m.size(), 3u);
  EXPECT_TRUE(m[0].filled);
  EXPECT_TRUE(m[1].filled);
  EXPECT_FALSE(m[2].filled);
  // log-log: equal ratios are equal distances; error 0.16 -> 0.04 -> 0.01 is two factors of 4
  EXPECT_LT(m[0].x, m[1].x);
  EXPECT_LT(m[1].x, m[2].x);
  EXPECT_LT(m[0].y, m[2].y);  // larger error, higher on the page (smaller y)
  EXPECT_LT(m[2].y, m[1].y);
  EXPECT_NEAR((m[2].y - m[0].y), (m[1].y - m[2].y), 0.2);
}

TEST(StudyPlots, QuantityAgainstSpacingDrawsTheRichardsonValue) {
  const auto svg = study_plot_svg(table(), "u-vs-spacing");
  ASSERT_TRUE(svg);
  EXPECT_NE(svg->find("stroke-dasharray"), std::string::npos);
  EXPECT_NE(svg->find("Richardson value"), std::string::npos);
  EXPECT_NE(svg->find("observed order 2.000"), std::string::npos);
  EXPECT_EQ(markers(*svg).size(), 3u);
  EXPECT_FALSE(study_plot_svg(table(), "v-vs-spacing"));
  EXPECT_FALSE(study_plot_svg(table(), "nonsense"));
  // a name in the title is escaped
  json t = table();
  t["name"] = "a<b>&\"c\"";
  EXPECT_NE(study_plot_svg(t, "cost-vs-particles")->find("a&lt;b&gt;&amp;&quot;c&quot;"), std::string::npos);
}

}  // namespace
}  // namespace liqsph::api
