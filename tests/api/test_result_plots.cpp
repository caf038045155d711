// The engineering views of a run (api/result_plots.hpp) from probes with known values: a
// horizontal line gives value against x, a vertical one value against height, at no more than
// six times; points outside the fluid (support under half) are left out; a particle probe
// gives one history per component.
#include <gtest/gtest.h>

#include <regex>

#include "api/result_plots.hpp"

namespace liqsph::api {
namespace {

std::size_t count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (auto at = s.find(what); at != std::string::npos; at = s.find(what, at + 1)) ++n;
  return n;
}

TEST(ResultPlots, LinesAlongTheirAxisAndHistoriesPerComponent) {
  ProbeLayout surface{"surface", "line", {{"displacement_x", "m", 3}, {"support", "1", 3}}, {0, 0.3, 0, 1, 0.3, 0, 2, 0.3, 0}};
  ProbeLayout section{"section", "line", {{"displacement_x", "m", 3}, {"support", "1", 3}}, {1.5, 0, 0, 1.5, 0.1, 0, 1.5, 0.2, 0}};
  ProbeLayout point{"p", "particle", {{"velocity", "m/s", 2}}, {1, 1, 0}};
  std::vector<ProbeSample> samples;
  for (int k = 0; k <= 10; ++k) {
    const double t = 0.1 * k;
    samples.push_back({0, t, {0.0, t, 2 * t, 1, 1, 0.2}});  // the third point outside the fluid
    samples.push_back({1, t, {0.0, 0.5 * t, t, 1, 1, 1}});
    samples.push_back({2, t, {t, -t}});
  }
  const auto plots = result_plots("demo", {surface, section, point}, samples);
  ASSERT_EQ(plots.size(), 3u);
  EXPECT_EQ(plots[0].name, "surface-displacement_x");
  EXPECT_EQ(plots[1].name, "section-displacement_x");
  EXPECT_EQ(plots[2].name, "p-velocity-history");
  // six curves (t = 0, 0.2, ... 1.0), each of the two points inside the fluid
  EXPECT_EQ(count(plots[0].svg, "<path d=\"M"), 6u);
  EXPECT_NE(plots[0].svg.find("t = 1 s"), std::string::npos);
  const std::regex two_points("<path d=\"M[0-9.]+,[0-9.]+ L[0-9.]+,[0-9.]+\"");
  EXPECT_EQ(std::distance(std::sregex_iterator(plots[0].svg.begin(), plots[0].svg.end(), two_points), std::sregex_iterator()), 6);
  // the vertical line puts height on the vertical axis
  EXPECT_NE(plots[1].svg.find(">y (m)</text>"), std::string::npos);
  EXPECT_NE(plots[1].svg.find(">displacement_x</text>"), std::string::npos);
  EXPECT_NE(plots[2].svg.find("velocity_x"), std::string::npos);
  EXPECT_NE(plots[2].svg.find("velocity_y"), std::string::npos);
  EXPECT_TRUE(result_plots("demo", {surface}, {}).empty());  // no samples, no plot
}

}  // namespace
}  // namespace liqsph::api
