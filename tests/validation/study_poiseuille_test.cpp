// The shipped Poiseuille study (studies/poiseuille-refine.json, issue 10 §5-§6) run as a user
// runs it, `liqsph study` on this machine: four levels, 20 to 40 particles across the
// channel, each member's error against the Morris et al. (1997) series and the centre-line
// velocity. The scheme is second order in space for this flow (bench/RESULTS.md, "Poiseuille:
// error against wall time"), so the observed order must lie in [1.7, 2.3].
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "api/study_spec.hpp"
#include "clients/cli/study_command.hpp"
#include "core/io/results_replay.hpp"
#include "core/studies/analytic_references.hpp"

namespace liqsph {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

TEST(PoiseuilleStudy, ObservesSecondOrderAndExtrapolatesTheCentreVelocity) {
  const fs::path out = fs::temp_directory_path() / ("liqsph-study-" + std::to_string(::getpid()));
  fs::remove_all(out);
  const std::string study = std::string(LIQSPH_SOURCE_DIR) + "/studies/poiseuille-refine.json";
  const std::string cases = std::string(LIQSPH_SOURCE_DIR) + "/cases";
  std::vector<std::string> args{"liqsph", "study", study, "--out", out.string(), "--cases-dir", cases, "--threads", "1"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  ASSERT_EQ(cli::run_study_command(static_cast<int>(argv.size()), argv.data()), 0);

  std::ifstream in(out / "study.json");
  ASSERT_TRUE(in);
  std::stringstream ss;
  ss << in.rdbuf();
  const json t = json::parse(ss.str());
  ASSERT_EQ(t["members"].size(), 4u);
  for (const json& m : t["members"]) {
    EXPECT_EQ(m["outcome"], "completed");
    EXPECT_GT(m["wall_seconds"].get<double>(), 0.0);
    EXPECT_EQ(m["dt_bound"], "fixed");
    // one thread: its CPU time is the member's own, at most its wall time
    EXPECT_GT(m["cpu_seconds"].get<double>(), 0.0);
    EXPECT_LE(m["cpu_seconds"].get<double>(), 1.02 * m["wall_seconds"].get<double>() + 0.02);
    // the particle state, ~250 bytes a particle, fluid and walls (bench/RESULTS.md, "Cost
    // estimates"), and the cluster pair loop's scratch, ~300 more (cluster_pairs.hpp): per
    // fluid particle, with this narrow channel's walls, 800 to 1000
    EXPECT_GT(m["state_memory_mb"].get<double>(), 200 * m["particles"].get<double>() / 1e6);
    EXPECT_LT(m["state_memory_mb"].get<double>(), 1200 * m["particles"].get<double>() / 1e6);
  }
  const json* linf = nullptr;
  const json* centre = nullptr;
  for (const json& a : t["analysis"]) (a["quantity"] == "linf_error" ? linf : centre) = &a;
  ASSERT_TRUE(linf && centre);
  // the error against the series falls at second order ...
  EXPECT_GE((*linf)["observed_order"].get<double>(), 1.7);
  EXPECT_LE((*linf)["observed_order"].get<double>(), 2.3);
  // ... at 40 across it is the 0.086 % of Table 3.1's resolution (bench_poiseuille_convergence)
  double finest = 1, h_min = 1;
  for (const json& l : (*linf)["levels"])
    if (l["spacing"].get<double>() < h_min) h_min = l["spacing"], finest = l["value"];
  EXPECT_NEAR(h_min, 2.5e-5, 1e-15);
  EXPECT_LT(finest, 1.0e-3);
  EXPECT_LT((*linf)["next_level"]["predicted_error"].get<double>(), finest);
  // the centre velocity converges at second order to the series' value at t = 1 s
  EXPECT_GE((*centre)["observed_order"].get<double>(), 1.7);
  EXPECT_LE((*centre)["observed_order"].get<double>(), 2.3);
  const double exact = reference::poiseuille_velocity(5e-4, 1.0, 2e-4, 1e-6, 1e-3);
  EXPECT_NEAR((*centre)["extrapolated"].get<double>(), exact, 2e-4 * exact);
  EXPECT_TRUE((*centre)["asymptotic"].get<bool>());
  // every member on the Pareto front: each finer level is dearer and more accurate
  EXPECT_EQ(t["pareto"]["linf_error"].size(), 4u);
  // the CSV beside it: a header and one row per member
  std::ifstream csv(out / "table.csv");
  int lines = 0;
  for (std::string line; std::getline(csv, line);) ++lines;
  EXPECT_EQ(lines, 5);

  // the service computes a member's quantities from its results.h5 afterwards: played back
  // into a recorder, the file gives the values the live run gave
  std::ifstream sf(study);
  std::stringstream st;
  st << sf.rdbuf();
  const api::Study parsed = api::parse_study(st.str(), [&](const std::string& n) { return cli::find_shipped_case(n, cases); });
  const api::StudyMember& finest_member = parsed.members[3];
  studies::QuantityRecorder replayed(finest_member.spec, parsed.quantities);
  ASSERT_EQ(io::replay_results(out / "member-003" / "results.h5", replayed), "");
  const auto values = replayed.values();
  const json& row = t["members"][3];
  ASSERT_EQ(row["member"], 3);
  ASSERT_TRUE(values[0] && values[1]);
  EXPECT_DOUBLE_EQ(*values[0], row["quantities"]["linf_error"].get<double>());
  EXPECT_DOUBLE_EQ(*values[1], row["quantities"]["centre_velocity"].get<double>());
  fs::remove_all(out);
}

}  // namespace
}  // namespace liqsph
