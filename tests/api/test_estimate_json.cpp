// The cost model (core/studies/cost_model.hpp) and its calibration from run summaries
// (api/estimate_json.hpp), on records with known rates.
#include <gtest/gtest.h>

#include <cmath>

#include <nlohmann/json.hpp>

#include "api/estimate_json.hpp"

namespace liqsph::api {
namespace {

using nlohmann::json;
using studies::CostModel;
using studies::CostRecord;

json summary(double rate, long steps, int threads, const std::string& key = "2d/quintic/a,b") {
  return {{"outcome", "completed"}, {"steps", steps}, {"fluid_particles", 1000}, {"threads", threads},
          {"particle_steps_per_second", rate}, {"cost_key", key}};
}

TEST(CostModel, CalibratesOnTheRunsWithTheSamePipelineAndThreads) {
  CostModel model;
  for (double rate : {1.0e6, 1.2e6, 0.8e6}) {
    CostRecord r;
    ASSERT_TRUE(cost_record_from_summary(summary(rate, 10000, 1), r));
    EXPECT_EQ(r.dimension, 2);
    EXPECT_EQ(r.kernel, "quintic");
    model.add(r);
  }
  CostRecord other;
  ASSERT_TRUE(cost_record_from_summary(summary(5.0e6, 10000, 2), other));  // 2 threads: not used for 1
  model.add(other);
  const auto p = model.predict("2d/quintic/a,b", 2, "quintic", 1, 2e7);
  EXPECT_EQ(p.basis, "same pipeline");
  EXPECT_EQ(p.samples, 3u);
  const double geo = std::cbrt(1.0e6 * 1.2e6 * 0.8e6);
  EXPECT_NEAR(p.rate, geo, 1e-6 * geo);
  EXPECT_NEAR(p.wall_seconds, 2e7 / geo, 1e-9);
  // exp(2 sigma) of the log rates
  const double l[] = {std::log(1.0e6), std::log(1.2e6), std::log(0.8e6)};
  const double mean = (l[0] + l[1] + l[2]) / 3;
  double var = 0;
  for (double x : l) var += (x - mean) * (x - mean);
  EXPECT_NEAR(p.factor, std::exp(2 * std::sqrt(var / 2)), 1e-9);
  EXPECT_NEAR(p.low * p.high, p.wall_seconds * p.wall_seconds, 1e-9 * p.wall_seconds * p.wall_seconds);
  // another pipeline of the same kernel widens to "same kernel"; 3D has none: built-in
  EXPECT_EQ(model.predict("2d/quintic/c", 2, "quintic", 1, 1e6).basis, "same kernel");
  const auto b = model.predict("3d/wendland_c2/a", 3, "wendland_c2", 1, 1e6);
  EXPECT_EQ(b.basis, "any");  // the 1-thread 2D runs still say what this machine does
  EXPECT_EQ(CostModel().predict("3d/x/a", 3, "x", 1, 1e6).basis, "built-in");
}

TEST(CostModel, LeavesOutRunsTooShortOrIncompleteToSayWhatAStepCosts) {
  CostRecord r;
  EXPECT_FALSE(cost_record_from_summary(json::object(), r));
  json failed = summary(1e6, 1000, 1);
  failed["outcome"] = "unstable";
  EXPECT_FALSE(cost_record_from_summary(failed, r));
  json old = summary(1e6, 1000, 1);
  old.erase("cost_key");  // a summary from before the cost key
  EXPECT_FALSE(cost_record_from_summary(old, r));
  CostModel model;
  ASSERT_TRUE(cost_record_from_summary(summary(1e6, 50, 1), r));  // 5e4 particle-steps: 0.05 s
  model.add(r);
  EXPECT_EQ(model.size(), 0u);
}

}  // namespace
}  // namespace liqsph::api
