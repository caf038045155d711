#pragma once
// The wall time of a run before it runs (issue 10 §4): particle-steps over a rate in
// particle-steps per second, calibrated on the runs this machine has finished. Runs with
// the same cost key (dimension, kernel and compiled pipeline: core/studies/scene_estimate.hpp)
// and the same thread count do the same work per particle-step; where there are too few of
// them the model widens to the same kernel and dimension, then the same dimension, then any
// run with those threads, and says which it used. The spread of the calibrating runs' rates
// (their geometric standard deviation) gives the uncertainty.
#include <cstddef>
#include <string>
#include <vector>

namespace liqsph::studies {

struct CostRecord {
  std::string key;     // cost_key() of the run
  int dimension = 2;
  std::string kernel;
  int threads = 1;
  double particle_steps = 0.0;  // fluid particles x steps from t = 0
  double wall_seconds = 0.0;    // the time those steps took (particle_steps / the run's reported rate)
};

struct CostPrediction {
  double wall_seconds = 0.0;  // the median prediction
  double low = 0.0, high = 0.0;  // wall_seconds / factor .. wall_seconds * factor
  double factor = 0.0;        // exp(2 sigma) of the calibrating rates, at least kMinFactor, times
                              // 1.5 / 2 / 3 when they ran another pipeline / kernel / dimension
  double rate = 0.0;          // particle-steps per second used
  std::size_t samples = 0;    // calibrating runs; 0: the built-in rate
  std::string basis;          // "same pipeline", "same kernel", "same dimension", "any", "built-in"
};

class CostModel {
 public:
  // Runs shorter than this are left out: their wall time is set-up and output, not steps.
  static constexpr double kMinWallSeconds = 0.1;
  // The least spread claimed: two runs of one case on a quiet machine differ by ~10 %.
  static constexpr double kMinFactor = 1.25;
  // With fewer calibrating runs than this at a level, the model widens to the next one.
  static constexpr std::size_t kMinSamples = 2;

  void add(const CostRecord& r);
  std::size_t size() const { return records_.size(); }

  CostPrediction predict(const std::string& key, int dimension, const std::string& kernel, int threads,
                         double particle_steps) const;

  // Measured on the 2-core machine of bench/RESULTS.md with one thread ("Cost estimates"): the
  // rate a server with no finished run of its own starts from, with a wide factor.
  static double builtin_rate(int dimension, int threads);

 private:
  std::vector<CostRecord> records_;
};

}  // namespace liqsph::studies
